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

struct SampleMetricsSettings {
  PvConvention pv_convention = PvConvention::kHalo;
  double pv_pitch_m = 0;              // 0: the convention's default
  double contact_threshold_m = 5e-3;  // GraspTTA's contact distance
  int part_min_vertices = 1;          // vertices in contact for a part to count
  double pitch() const {
    return pv_pitch_m > 0 ? pv_pitch_m : pv_convention == PvConvention::kHalo ? 1e-3 : 5e-3;
  }
  nlohmann::json to_json() const;
};

// Returns the ground-truth entity of `id`, or null when the ground-truth store lacks it.
using GroundTruthLookup = std::function<std::shared_ptr<const EntityRecord>(EntityId)>;

System make_sample_metrics_system(GroundTruthLookup ground_truth,
                                  const SampleMetricsSettings& settings = {});

}  // namespace freehoi
