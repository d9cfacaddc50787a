#include "systems/touch/tta_system.hpp"

#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/predicted_contacts.hpp"

namespace freehoi {

RefineHandSettings tta_settings(int iterations) {
  RefineHandSettings s;
  s.iterations = iterations;
  s.step_rad = 1e-2;
  s.step_m = 1e-3;
  s.move_global = true;
  s.stop_when_free = false;
  s.never_deeper = true;
  s.weights = PhysicsWeights{};  // the refiner's weights
  return s;
}

RefineHandSettings contactgen_settings(int iterations) {
  RefineHandSettings s = tta_settings(iterations);
  s.never_deeper = false;
  return s;
}

System make_tta_system(std::shared_ptr<const HandModel> model, const RefineHandSettings& settings) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  System s = make_system(
      "tta", [model, physics, settings](const ObjectMesh& mesh, const ObjectPoints& pts,
                                        const PredictedContacts& predicted, ManoParams& params) {
        ContactMaps targets;
        targets.object = predicted.object;
        targets.hand = predicted.hand;
        refine_sample_hand(*model, *physics, mesh, pts, params, settings, &targets);
      });
  s.settings = settings_to_json(settings);
  s.settings["model"] = model->name;
  return s;
}

}  // namespace freehoi
