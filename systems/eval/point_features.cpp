#include "systems/eval/point_features.hpp"

#include <hdf5.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <stdexcept>

#include "engine/store/hdf5.hpp"

namespace freehoi {

Eigen::VectorXd GeometricFeatureExtractor::features(EntityId, CloudRole, const PointsXd& cloud) const {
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
    f[32 + std::min(15, static_cast<int>(p.row(i).norm() * 16))] += 1.0 / static_cast<double>(p.rows());
  const Eigen::Matrix3d cov = p.transpose() * p / static_cast<double>(p.rows());
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  f.tail<3>() = ev;
  return f;
}

namespace {

std::unordered_map<EntityId, Eigen::VectorXd> read_features(hid_t file, const std::string& path, const std::string& group) {
  auto open = [&](const std::string& name) {
    const std::string full = group + "/" + name;
    if (!h5::exists(file, full)) throw std::runtime_error("features file " + path + ": no dataset '" + full + "'");
    return h5::Handle(H5Dopen2(file, full.c_str(), H5P_DEFAULT));
  };
  h5::Handle ids_d = open("ids"), feat_d = open("features");
  h5::Handle ids_s(H5Dget_space(ids_d)), feat_s(H5Dget_space(feat_d));
  hsize_t n = 0, dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(ids_s) != 1 || H5Sget_simple_extent_ndims(feat_s) != 2)
    throw std::runtime_error("features file " + path + ": " + group + "/ids must be (N,) and features (N, D)");
  H5Sget_simple_extent_dims(ids_s, &n, nullptr);
  H5Sget_simple_extent_dims(feat_s, dims, nullptr);
  if (dims[0] != n) throw std::runtime_error("features file " + path + ": " + group + " has " + std::to_string(n) + " ids and " + std::to_string(dims[0]) + " feature rows");
  std::vector<std::uint64_t> ids(n);
  std::vector<double> values(n * dims[1]);
  h5::check_status(H5Dread(ids_d, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()), path + " " + group + "/ids");
  h5::check_status(H5Dread(feat_d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path + " " + group + "/features");
  std::unordered_map<EntityId, Eigen::VectorXd> out;
  for (hsize_t i = 0; i < n; ++i)
    out[static_cast<EntityId>(ids[i])] = Eigen::Map<const Eigen::VectorXd>(values.data() + i * dims[1], static_cast<Eigen::Index>(dims[1]));
  return out;
}

}  // namespace

FeatureFileExtractor::FeatureFileExtractor(const std::string& path) : path_(path) {
  h5::quiet();
  h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) throw std::runtime_error("features file " + path + ": cannot open as HDF5");
  pred_ = read_features(file, path, "pred");
  gt_ = read_features(file, path, "gt");
}

Eigen::VectorXd FeatureFileExtractor::features(EntityId id, CloudRole role, const PointsXd&) const {
  const auto& m = role == CloudRole::kPrediction ? pred_ : gt_;
  const auto it = m.find(id);
  if (it == m.end())
    throw std::runtime_error("features file " + path_ + ": no " + (role == CloudRole::kPrediction ? "pred" : "gt") +
                             " features for entity " + std::to_string(id));
  return it->second;
}

std::unique_ptr<PointFeatureExtractor> make_feature_extractor(const std::string& spec) {
  if (spec == "geometric" || spec == "geometric-d2-v1") return std::make_unique<GeometricFeatureExtractor>();
  return std::make_unique<FeatureFileExtractor>(spec);
}

}  // namespace freehoi
