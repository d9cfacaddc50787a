#include "systems/eval/penetration_quality.hpp"

#include <algorithm>

#include "components/catalog.hpp"
#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "components/quality.hpp"
#include "engine/failure.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

System make_penetration_quality_system(std::shared_ptr<const HandModel> model,
                                       const std::string& prefix) {
  constexpr double kPitchM = 1e-3, kContactM = 5e-3;
  System s = make_system(prefix + "penetration", [model, prefix](const ObjectMesh& object,
                                                                 const ManoParams& params,
                                                                 Quality& q) {
    if (object.faces.rows() == 0) throw ComponentError("ObjectMesh", "has no faces");
    const HandPose hand = pose_hand(*model, params);
    if (!hand.vertices.allFinite())
      throw ComponentError("ManoParams", "the posed hand has non-finite vertices");
    const ObjectMesh sealed_object = seal_mesh(object);
    ObjectMesh hand_mesh;
    hand_mesh.vertices = hand.vertices;
    hand_mesh.faces = model->faces;
    q.set(prefix + "pd_cm", penetration_depth_cm(hand.vertices, sealed_object));
    q.set(prefix + "pv_cm3", penetration_volume_cm3(seal_mesh(hand_mesh), sealed_object, kPitchM));
    q.set(prefix + "contact", in_contact(hand.vertices, sealed_object, kContactM) ? 1.0 : 0.0);
  });
  s.settings = {{"model", model->name},
                {"prefix", prefix},
                {"pv_pitch_m", kPitchM},
                {"contact_threshold_m", kContactM}};
  return s;
}

PenetrationSummary summarize_penetration(const std::string& store_dir, const std::string& prefix) {
  PenetrationSummary s;
  StoreReader store(store_dir, component_catalog());
  const std::vector<std::string> only = {"Quality", "Failure"};
  for (EntityId id : store.ids()) {
    EntityRecord e(id);
    store.read(id, e, &only);
    const Quality* q = e.find<Quality>();
    if (e.find<Failure>() || !q) continue;
    const double pd = q->get(prefix + "pd_cm");
    s.samples += 1;
    s.pd_cm += pd;
    s.pv_cm3 += q->get(prefix + "pv_cm3");
    s.contact += q->get(prefix + "contact");
    s.max_pd_cm = std::max(s.max_pd_cm, pd);
  }
  if (s.samples == 0) return s;
  const double n = static_cast<double>(s.samples);
  s.pd_cm /= n;
  s.pv_cm3 /= n;
  s.contact /= n;
  return s;
}

}  // namespace freehoi
