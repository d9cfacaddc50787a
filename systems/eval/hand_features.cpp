#include "systems/eval/hand_features.hpp"

#include "components/hand_vertices.hpp"

namespace freehoi {

System make_hand_features_system(std::shared_ptr<const PointFeatureExtractor> extractor) {
  System s = make_system("hand_features", [extractor](EntityId id, const HandVertices& hand,
                                                      const GroundTruth* truth, HandFeatures& out) {
    const HandVertices* gt_hand =
        truth && truth->record ? truth->record->find<HandVertices>() : nullptr;
    if (!gt_hand) {
      out.error = "no ground-truth HandVertices";
      return;
    }
    try {
      out.pred = extractor->features(id, CloudRole::kPrediction, hand.vertices.cast<double>());
      out.gt = extractor->features(id, CloudRole::kGroundTruth, gt_hand->vertices.cast<double>());
    } catch (const std::exception& e) {
      out = HandFeatures{{}, {}, e.what()};
    }
  });
  s.settings = {{"extractor", extractor->name()}};
  return s;
}

}  // namespace freehoi
