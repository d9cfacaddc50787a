#include "systems/touch/tta_system.hpp"

#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/predicted_contacts.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

RefineHandSettings tta_settings(int iterations) {
  RefineHandSettings s;
  s.iterations = iterations;
  s.step_rad = 1e-2;
  s.step_m = 0;
  s.move_global = false;
  s.stop_when_free = false;
  s.never_deeper = true;
  s.weights = PhysicsWeights{};  // the refiner's weights
  return s;
}

System make_tta_system(std::shared_ptr<const HandModel> model, const RefineHandSettings& settings) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  System s = make_system("tta", [model, physics, settings](
                                    const ObjectMesh& mesh, const ObjectPoints& pts,
                                    const PredictedContacts& predicted, ManoParams& params) {
    if (pts.points.rows() == 0) throw ComponentError("ObjectPoints", "no points");
    if (mesh.faces.rows() == 0) throw ComponentError("ObjectMesh", "no faces");
    const PointsXd o = (pts.points.cast<double>() * static_cast<double>(pts.scale_m)).rowwise() +
                       pts.centre_m.cast<double>().transpose();
    ContactMaps targets;
    targets.object = predicted.object;
    targets.hand = predicted.hand;
    try {
      refine_hand(*model, *physics, seal_mesh(mesh), o, params, settings, &targets);
    } catch (const std::invalid_argument& e) {
      throw ComponentError("PredictedContacts", e.what());
    }
  });
  s.settings = settings.to_json();
  s.settings["model"] = model->name;
  return s;
}

}  // namespace freehoi
