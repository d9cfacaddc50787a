#include "systems/touch/settle_contact_system.hpp"

#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

ContactClosingSettings generation_contact_closing() {
  ContactClosingSettings s;
  s.reach_m = 0.03;
  s.refine.iterations = 100;
  return s;
}

System make_settle_contact_system(std::shared_ptr<const HandModel> model,
                                  const PushOutSettings& push_out,
                                  const ContactClosingSettings& closing) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  System s = make_system(
      "settle_contact", [model, physics, push_out, closing](
                            const ObjectMesh& mesh, const ObjectPoints& pts, ManoParams& params) {
        if (pts.points.rows() == 0) throw ComponentError("ObjectPoints", "no points");
        if (mesh.faces.rows() == 0) throw ComponentError("ObjectMesh", "no faces");
        const ObjectMesh sealed = seal_mesh(mesh);
        const PointsXd points = pts.points_m();
        if (push_out.enabled && penetration_depth_cm(pose_hand(*model, params).vertices, sealed) >
                                    100 * push_out.depth_m)
          refine_hand(*model, *physics, sealed, points, params, push_out.refine);
        close_contact(*model, *physics, sealed, points, params, closing);
      });
  s.settings["push_out"] = settings_to_json(push_out);
  s.settings["contact_closing"] = settings_to_json(closing);
  s.settings["model"] = model->name;
  return s;
}

}  // namespace freehoi
