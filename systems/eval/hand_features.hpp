// P-FID features of one sample as a system: the predicted and the ground-truth hand clouds
// (HandVertices) through a PointFeatureExtractor, kept in the transient HandFeatures component
// for the whole-set Fréchet distance. An extractor that cannot give features for the sample
// (an adapter without its id) leaves `error` set instead of failing the sample: its other
// metrics still count.
#pragma once

#include <memory>
#include <string>

#include "engine/system.hpp"
#include "systems/eval/point_features.hpp"
#include "systems/eval/sample_metrics.hpp"

namespace freehoi {

// Transient: lives in records and registries, never in a store.
struct HandFeatures {
  Eigen::VectorXd pred, gt;  // empty when `error` is set
  std::string error;
};

// HandVertices (+ GroundTruth) -> HandFeatures; the extractor is shared by the workers
// (read-only).
System make_hand_features_system(std::shared_ptr<const PointFeatureExtractor> extractor);

}  // namespace freehoi
