#include "systems/hand/hand_model.hpp"

#include <tbb/parallel_for.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "systems/data/data_dir.hpp"
#include "systems/hand/hand_forward.hpp"

namespace freehoi {

void HandModel::validate() const {
  const Eigen::Index nv = num_vertices();
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("hand model " + name + ": " + what);
  };
  if (nv == 0) fail("no vertices");
  if (faces.rows() == 0) fail("no faces");
  if (faces.size() && (faces.minCoeff() < 0 || faces.maxCoeff() >= nv))
    fail("face index out of range");
  if (weights.rows() != nv)
    fail("weights have " + std::to_string(weights.rows()) + " rows for " + std::to_string(nv) +
         " vertices");
  if (shape_dirs.rows() != 3 * nv || shape_dirs.cols() != kShape)
    fail("shape_dirs must be (3V, 10)");
  if (pose_dirs.size() && (pose_dirs.rows() != 3 * nv || pose_dirs.cols() != kPoseFeatures))
    fail("pose_dirs must be (3V, 135) or empty");
  if (((weights.rowwise().sum().array() - 1.0).abs() > 1e-4).any())
    fail("skinning weights do not sum to 1");
  for (int t : tip_vertices)
    if (t < 0 || t >= nv) fail("fingertip vertex " + std::to_string(t) + " out of range");
  if (!v_template.allFinite() || !shape_dirs.allFinite() || !weights.allFinite())
    fail("non-finite values");
}

void pose_hand_d(const HandModel& model, const double* beta10, const double* pose45,
                 const double* global_rot3, const double* transl3, double* vertices,
                 double* keypoints) {
  double params[61];
  std::copy(beta10, beta10 + 10, params);
  std::copy(pose45, pose45 + 45, params + 10);
  std::copy(global_rot3, global_rot3 + 3, params + 55);
  std::copy(transl3, transl3 + 3, params + 58);
  pose_hands_d(model, 1, params, vertices, keypoints);
}

void pose_hands_d(const HandModel& m, std::size_t n, const double* params, double* vertices,
                  double* keypoints) {
  // Blend shapes for a block of hands at once, as one matrix product per block: the
  // (3V x 135) pose directions are the largest array and are read once per block, not once
  // per hand (per hand they would make the forward pass memory-bound).
  constexpr std::size_t kBlock = 32;
  const Eigen::Index nv = m.num_vertices();
  const bool pose_blend = m.pose_dirs.rows() > 0;
  std::vector<hand_detail::Kinematics<double>> k(std::min(n, kBlock));
  Eigen::MatrixXd betas, features, blend;
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t b = std::min(kBlock, n - start);
    betas.resize(10, static_cast<Eigen::Index>(b));
    features.resize(135, static_cast<Eigen::Index>(b));
    for (std::size_t i = 0; i < b; ++i) {
      const double* p = params + 61 * (start + i);
      hand_detail::kinematics<double>(m, p, p + 10, p + 55, p + 58, k[i]);
      for (int j = 0; j < 10; ++j) betas(j, static_cast<Eigen::Index>(i)) = p[j];
      for (int j = 0; j < 135; ++j)
        features(j, static_cast<Eigen::Index>(i)) = k[i].features[static_cast<std::size_t>(j)];
    }
    blend.noalias() = m.shape_dirs * betas;
    if (pose_blend) blend.noalias() += m.pose_dirs * features;
    for (std::size_t i = 0; i < b; ++i) {
      double* out = vertices + 3 * nv * static_cast<Eigen::Index>(start + i);
      const double* offset = blend.col(static_cast<Eigen::Index>(i)).data();
      for (Eigen::Index v = 0; v < nv; ++v) {
        const Eigen::Vector3d x =
            m.v_template.row(v).transpose() +
            Eigen::Vector3d(offset[3 * v], offset[3 * v + 1], offset[3 * v + 2]);
        hand_detail::skin_vertex(m, k[i], v, x, out + 3 * v);
      }
      if (keypoints) hand_detail::keypoints_from(m, k[i], out, keypoints + 63 * (start + i));
    }
  }
}

HandPose pose_hand(const HandModel& model, const ManoParams& p) {
  std::array<double, 10> beta;
  std::array<double, 45> pose;
  std::array<double, 3> rot, transl;
  std::copy(p.beta.begin(), p.beta.end(), beta.begin());
  std::copy(p.hand_pose.begin(), p.hand_pose.end(), pose.begin());
  std::copy(p.global_rot.begin(), p.global_rot.end(), rot.begin());
  std::copy(p.transl.begin(), p.transl.end(), transl.begin());
  PointsXd vertices(model.num_vertices(), 3);
  Eigen::Matrix<double, 21, 3, Eigen::RowMajor> joints;
  pose_hand_d(model, beta.data(), pose.data(), rot.data(), transl.data(), vertices.data(),
              joints.data());
  return HandPose{vertices.cast<float>(), joints.cast<float>()};
}

std::vector<HandPose> pose_hands(const HandModel& model, const std::vector<ManoParams>& params) {
  std::vector<HandPose> out(params.size());
  tbb::parallel_for(std::size_t{0}, params.size(),
                    [&](std::size_t i) { out[i] = pose_hand(model, params[i]); });
  return out;
}

std::array<float, 45> hand_pose_from_pca(const HandModel& model,
                                         const std::vector<double>& coeffs) {
  if (coeffs.size() > 45)
    throw std::invalid_argument("hand model " + model.name + ": " + std::to_string(coeffs.size()) +
                                " PCA coefficients, at most 45");
  Eigen::Matrix<double, 45, 1> pose = model.pca_mean;
  for (std::size_t i = 0; i < coeffs.size(); ++i)
    pose += coeffs[i] * model.pca_components.row(static_cast<Eigen::Index>(i)).transpose();
  std::array<float, 45> out;
  for (int i = 0; i < 45; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(pose[i]);
  return out;
}

HandModel load_hand_model(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  const std::string& s = name_or_path;
  auto ends_with = [&](const char* suffix) {
    const std::string x(suffix);
    return s.size() >= x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
  };
  if (ends_with(".h5") || ends_with(".hdf5")) return load_hand_model_file(s);
  if (ends_with(".glb")) return load_webxr_hand(s);
  if (s == "builtin-right" || s == "builtin-webxr-right")
    return load_webxr_hand(data_path("open/hand/right.glb"));
  if (s == "builtin-left" || s == "builtin-webxr-left")
    return load_webxr_hand(data_path("open/hand/left.glb"));
  if (s == "mano-right" || s == "mano-left") {
    const char* dir = std::getenv("FREEHOI_MANO_DIR");
    if (!dir)
      throw std::runtime_error("hand model " + s +
                               ": set FREEHOI_MANO_DIR to the folder of the files "
                               "scripts/convert-mano wrote from your MANO_*.pkl");
    return load_hand_model_file(
        (fs::path(dir) / (s == "mano-right" ? "mano_right.h5" : "mano_left.h5")).string());
  }
  throw std::runtime_error("unknown hand model '" + s +
                           "' (builtin-right, builtin-left, mano-right, "
                           "mano-left, or a .h5/.glb path)");
}

}  // namespace freehoi
