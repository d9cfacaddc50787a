#include "systems/eval/sample_metrics.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "components/object_mesh.hpp"
#include "components/part_contacts.hpp"
#include "components/quality.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {

namespace {

std::shared_ptr<const LabelledHand> labelled_model(const std::string& name) {
  try {
    return labelled_hand(name);
  } catch (const std::exception& e) {
    throw ComponentError("HandVertices", "hand model '" + name + "': " + e.what());
  }
}

// Part contacts of one side: its PartContacts, else derived from its ContactMaps.
bool part_contacts_of(const ComponentAccess& e, const LabelledHand& m, int min_vertices,
                      PartContacts& out, const char* side) {
  if (const auto* p = e.find<PartContacts>()) {
    out = *p;
    return true;
  }
  if (const auto* c = e.find<ContactMaps>()) {
    if (c->hand.size() != m.labels.size())
      throw ComponentError("ContactMaps", std::string(side) + " hand map has " +
                                              std::to_string(c->hand.size()) +
                                              " values, the hand model " + m.model.name + " " +
                                              std::to_string(m.labels.size()));
    out = part_contacts_from_map(m.labels, c->hand, min_vertices);
    return true;
  }
  return false;
}

}  // namespace

System make_sample_metrics_system(const SampleMetricsSettings& settings) {
  System s;
  s.name = "sample_metrics";
  s.settings = settings_to_json(settings);
  s.reads = {&component_info<HandVertices>()};
  s.optional_reads = {&component_info<GroundTruth>(), &component_info<PartContacts>(),
                      &component_info<ContactMaps>(), &component_info<ObjectMesh>()};
  s.writes = {&component_info<Quality>()};
  s.run = [settings](ComponentAccess& e) {
    const GroundTruth* truth = e.find<GroundTruth>();
    if (!truth || !truth->record)
      throw ComponentError("HandVertices", "the ground-truth store has no entity with this id");
    const EntityRecord* gt = truth->record.get();
    const auto& pred_hand = *e.find<HandVertices>();
    const auto* gt_hand = gt->find<HandVertices>();
    if (!gt_hand)
      throw ComponentError("HandVertices", "the ground-truth entity has no HandVertices");
    if (pred_hand.vertices.rows() != gt_hand->vertices.rows())
      throw ComponentError("HandVertices", "prediction has " +
                                               std::to_string(pred_hand.vertices.rows()) +
                                               " vertices, ground truth " +
                                               std::to_string(gt_hand->vertices.rows()));
    if (!pred_hand.vertices.allFinite())
      throw ComponentError("HandVertices", "prediction has non-finite vertices");
    Quality& q = e.emplace<Quality>();
    q.set("mpvpe_mm", mpvpe_mm(pred_hand.vertices, gt_hand->vertices));
    const auto model = labelled_model(pred_hand.model);
    if (model->model.num_vertices() != pred_hand.vertices.rows())
      throw ComponentError("HandVertices", "has " + std::to_string(pred_hand.vertices.rows()) +
                                               " vertices, its model " + pred_hand.model + " " +
                                               std::to_string(model->model.num_vertices()));
    PartContacts pp, gp;
    if (part_contacts_of(e, *model, settings.part_min_vertices, pp, "predicted") &&
        part_contacts_of(*gt, *model, settings.part_min_vertices, gp, "ground-truth")) {
      const std::vector<std::uint8_t> a(pp.parts.begin(), pp.parts.end()),
          b(gp.parts.begin(), gp.parts.end());
      const PartScores ps = part_scores(a, b);
      q.set("p_iou", ps.iou);
      q.set("p_f1", ps.f1);
    }
    const ObjectMesh* object = gt->find<ObjectMesh>();
    if (!object) object = e.find<ObjectMesh>();
    if (object && object->faces.rows() > 0) {
      const ObjectMesh sealed_object = seal_mesh(*object);
      ObjectMesh hand;
      hand.vertices = pred_hand.vertices;
      hand.faces = model->model.faces;
      const ObjectMesh sealed_hand = seal_mesh(hand);
      q.set("pd_cm", penetration_depth_cm(pred_hand.vertices, sealed_object));
      q.set("pv_cm3", settings.pv_convention == PvConvention::kHalo
                          ? penetration_volume_cm3(sealed_hand, sealed_object, settings.pitch())
                          : penetration_volume_surface_voxels_cm3(sealed_hand, sealed_object,
                                                                  settings.pitch()));
      q.set("contact", in_contact(pred_hand.vertices, sealed_object, settings.contact_threshold_m)
                           ? 1.0
                           : 0.0);
    }
  };
  return s;
}

}  // namespace freehoi
