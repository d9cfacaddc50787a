// Feature extractors for P-FID (Point-E's point-cloud FID): clouds are centred and divided by
// their largest radius, then mapped to a feature vector; P-FID is the Frechet distance between
// the feature sets of predicted and ground-truth clouds (metrics.hpp frechet_distance).
//
// The paper's features come from Point-E's PointNet++ classifier (512-D). That network is not
// here, so the built-in extractor is an honest stand-in and says so:
//   "geometric-d2-v1": the D2 shape distribution (histogram of distances between 4096 random
//   point pairs, fixed seed, 32 bins over [0, 2]) + the radial histogram (16 bins over [0, 1])
//   + the covariance eigenvalues (3) = 51 values. Its P-FID is not comparable to the paper's.
// An adapter reads features computed outside (for example Point-E's PointNet++): an HDF5 file
// with datasets pred/ids (uint64), pred/features (N, D), gt/ids, gt/features.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>

#include "engine/entity.hpp"
#include "engine/field.hpp"

namespace freehoi {

enum class CloudRole { kPrediction, kGroundTruth };

class PointFeatureExtractor {
 public:
  virtual ~PointFeatureExtractor() = default;
  virtual std::string name() const = 0;
  // Features of the cloud (metres) of entity `id` in `role`. Throws std::runtime_error when
  // they cannot be had (an adapter without that id).
  virtual Eigen::VectorXd features(EntityId id, CloudRole role, const PointsXd& cloud) const = 0;
};

class GeometricFeatureExtractor final : public PointFeatureExtractor {
 public:
  std::string name() const override { return "geometric-d2-v1"; }
  Eigen::VectorXd features(EntityId id, CloudRole role, const PointsXd& cloud) const override;
};

class FeatureFileExtractor final : public PointFeatureExtractor {
 public:
  explicit FeatureFileExtractor(const std::string& path);
  std::string name() const override { return "file:" + path_; }
  Eigen::VectorXd features(EntityId id, CloudRole role, const PointsXd& cloud) const override;

 private:
  std::string path_;
  std::unordered_map<EntityId, Eigen::VectorXd> pred_, gt_;
};

// "geometric" or a path to a features file.
std::unique_ptr<PointFeatureExtractor> make_feature_extractor(const std::string& spec);

}  // namespace freehoi
