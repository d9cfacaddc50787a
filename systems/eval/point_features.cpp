#include "systems/eval/point_features.hpp"

#include <Eigen/Eigenvalues>
#include <random>
#include <stdexcept>

#include "systems/data/feature_file.hpp"

namespace freehoi {

Eigen::VectorXd GeometricFeatureExtractor::features(EntityId, CloudRole,
                                                    const PointsXd& cloud) const {
  if (cloud.rows() < 2) throw std::runtime_error("P-FID features: a cloud needs at least 2 points");
  // Point-E's normalization: centre, divide by the largest radius.
  const Eigen::RowVector3d centre = cloud.colwise().mean();
  PointsXd p = cloud.rowwise() - centre;
  const double radius = std::max(p.rowwise().norm().maxCoeff(), 1e-12);
  p /= radius;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(51);
  std::mt19937 rng(12345);
  std::uniform_int_distribution<Eigen::Index> pick(0, p.rows() - 1);
  constexpr int kPairs = 4096;
  for (int i = 0; i < kPairs; ++i) {
    const double d = (p.row(pick(rng)) - p.row(pick(rng))).norm();
    f[std::min(31, static_cast<int>(d / 2.0 * 32))] += 1.0 / kPairs;
  }
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    f[32 + std::min(15, static_cast<int>(p.row(i).norm() * 16))] +=
        1.0 / static_cast<double>(p.rows());
  const Eigen::Matrix3d cov = p.transpose() * p / static_cast<double>(p.rows());
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  f.tail<3>() = ev;
  return f;
}

FeatureFileExtractor::FeatureFileExtractor(const std::string& path) : path_(path) {
  pred_ = read_feature_group(path, "pred");
  gt_ = read_feature_group(path, "gt");
}

Eigen::VectorXd FeatureFileExtractor::features(EntityId id, CloudRole role, const PointsXd&) const {
  const auto& m = role == CloudRole::kPrediction ? pred_ : gt_;
  const auto it = m.find(id);
  if (it == m.end())
    throw std::runtime_error("features file " + path_ + ": no " +
                             (role == CloudRole::kPrediction ? "pred" : "gt") +
                             " features for entity " + std::to_string(id));
  return it->second;
}

std::unique_ptr<PointFeatureExtractor> make_feature_extractor(const std::string& spec) {
  if (spec == "geometric" || spec == "geometric-d2-v1")
    return std::make_unique<GeometricFeatureExtractor>();
  return std::make_unique<FeatureFileExtractor>(spec);
}

}  // namespace freehoi
