// The per-sample metrics of the paper's Table 1 as a system: a predicted sample (HandVertices,
// and PartContacts or ContactMaps) against its ground truth (same entity id, looked up in the
// ground-truth store) and the object mesh. Writes Quality with
//   p_iou, p_f1     17-part contact agreement (when both sides have part contacts)
//   mpvpe_mm        predicted vs ground-truth hand vertices
//   pd_cm, pv_cm3   penetration depth and volume (when an ObjectMesh is present)
//   contact         1 when the hand touches the object (GraspTTA: inside or within 5 mm)
// Part contacts missing on a side are derived from its ContactMaps with the hand model's
// 17-part labels. The hand model is the one HandVertices names (load_hand_model).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/entity_record.hpp"
#include "engine/system.hpp"

namespace freehoi {

enum class PvConvention {
  kHalo,      // grid points over the boxes' intersection inside both meshes (default pitch 1 mm)
  kGraspTta,  // object surface voxels inside the hand (default pitch 5 mm)
};
// Its names in settings files and on the command line (evaluate --pv).
inline const std::vector<std::string>& setting_names(PvConvention) {
  static const std::vector<std::string> names = {"halo", "grasptta"};
  return names;
}

struct SampleMetricsSettings {
  PvConvention pv_convention = PvConvention::kHalo;
  double pv_pitch_m = 0;              // 0: the convention's default
  double contact_threshold_m = 5e-3;  // GraspTTA's contact distance
  int part_min_vertices = 1;          // vertices in contact for a part to count
  double pitch() const {
    return pv_pitch_m > 0 ? pv_pitch_m : pv_convention == PvConvention::kHalo ? 1e-3 : 5e-3;
  }

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("pv_convention", s.pv_convention, "penetration volume: halo (1 mm grid) or grasptta");
    v("pv_pitch_m", s.pv_pitch_m, "0: the convention's default");
    v("contact_threshold_m", s.contact_threshold_m, "GraspTTA's contact distance");
    v("part_min_vertices", s.part_min_vertices, "vertices in contact for a part to count");
  }
};

// Transient: the ground-truth store's record of the entity a prediction is evaluated against,
// attached to the prediction by evaluate's source (absent when the ground truth lacks it), so
// that the metric systems read it as a declared input.
struct GroundTruth {
  std::shared_ptr<const EntityRecord> record;
};

// HandVertices + GroundTruth (+ the prediction's PartContacts or ContactMaps, and ObjectMesh
// when the ground truth has none) -> Quality: mpvpe_mm, p_iou, p_f1, pd_cm, pv_cm3, contact.
// A prediction without its GroundTruth fails, saying so.
System make_sample_metrics_system(const SampleMetricsSettings& settings = {});

}  // namespace freehoi
