// The hand model's forward equations (hand_model.hpp) as one template over the scalar type,
// so the same code runs in double and with ceres::Jet for automatic Jacobians. Included only
// by the translation units that instantiate it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "systems/hand/hand_model.hpp"

namespace freehoi::hand_detail {

// Rodrigues' formula; below 1e-12 rad^2 the first-order form R = I + [w]x keeps Jet
// derivatives finite at zero (sqrt has no derivative there), as Ceres' AngleAxisToRotationMatrix
// does.
template <class T>
Eigen::Matrix<T, 3, 3> rodrigues(const T* w) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  Eigen::Matrix<T, 3, 3> R;
  if (theta2 > T(1e-12)) {
    const T theta = sqrt(theta2);
    const T x = w[0] / theta, y = w[1] / theta, z = w[2] / theta;
    const T c = cos(theta), s = sin(theta), k = T(1) - c;
    R << c + x * x * k, x * y * k - z * s, x * z * k + y * s,  //
        y * x * k + z * s, c + y * y * k, y * z * k - x * s,   //
        z * x * k - y * s, z * y * k + x * s, c + z * z * k;
  } else {
    R << T(1), -w[2], w[1], w[2], T(1), -w[0], -w[1], w[0], T(1);
  }
  return R;
}

// The skeleton part of the forward pass: per joint the skinning transform x -> GR x + At
// (translation included), the posed joints, and the pose-blend-shape features.
template <class T>
struct Kinematics {
  std::array<Eigen::Matrix<T, 3, 3>, 16> GR;
  std::array<Eigen::Matrix<T, 3, 1>, 16> At;
  std::array<Eigen::Matrix<T, 3, 1>, 16> joints;  // posed, translation included
  std::array<T, 135> features;                    // vec(R_j - I), j = 1..15
};

template <class T>
void kinematics(const HandModel& m, const T* beta, const T* pose45, const T* global_rot,
                const T* transl, Kinematics<T>& k) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using Mat3 = Eigen::Matrix<T, 3, 3>;
  std::array<Mat3, 16> R;
  std::array<Vec3, 16> J, Gt;
  R[0] = rodrigues(global_rot);
  for (int j = 1; j < 16; ++j) R[j] = rodrigues(pose45 + 3 * (j - 1));
  for (int j = 0; j < 16; ++j)
    for (int c = 0; c < 3; ++c) {
      T x = T(m.joint_template(j, c));
      for (int i = 0; i < 10; ++i) x += m.joint_shape_dirs(3 * j + c, i) * beta[i];
      J[j][c] = x;
    }
  k.GR[0] = R[0];
  Gt[0] = J[0];
  for (int j = 1; j < 16; ++j) {
    const int p = HandModel::kParents[static_cast<std::size_t>(j)];
    k.GR[j] = k.GR[p] * R[j];
    Gt[j] = k.GR[p] * (J[j] - J[p]) + Gt[p];
  }
  const Vec3 t(transl[0], transl[1], transl[2]);
  // Skinning transforms A_j = G_j [I | -J_j], then the translation.
  for (int j = 0; j < 16; ++j) {
    k.At[j] = Gt[j] - k.GR[j] * J[j] + t;
    k.joints[j] = Gt[j] + t;
  }
  for (int j = 1; j < 16; ++j)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        k.features[static_cast<std::size_t>(9 * (j - 1) + 3 * r + c)] =
            R[j](r, c) - T(r == c ? 1 : 0);
}

// Skins one vertex whose unposed position (blend shapes applied) is x.
template <class T>
void skin_vertex(const HandModel& m, const Kinematics<T>& k, Eigen::Index v,
                 const Eigen::Matrix<T, 3, 1>& x, T* out) {
  Eigen::Matrix<T, 3, 1> y = Eigen::Matrix<T, 3, 1>::Zero();
  for (int j = 0; j < 16; ++j) {
    const double w = m.weights(v, j);
    if (w != 0) y += w * (k.GR[j] * x + k.At[j]);
  }
  out[0] = y[0];
  out[1] = y[1];
  out[2] = y[2];
}

// Keypoints from the joints and the already skinned vertices (3V values).
template <class T>
void keypoints_from(const HandModel& m, const Kinematics<T>& k, const T* vertices, T* keypoints) {
  for (int i = 0; i < 21; ++i) {
    const int j = HandModel::kKeypointOrder[static_cast<std::size_t>(i)];
    T* out = keypoints + 3 * i;
    for (int c = 0; c < 3; ++c)
      out[c] = j < 16 ? k.joints[static_cast<std::size_t>(j)][c]
                      : vertices[3 * m.tip_vertices[static_cast<std::size_t>(j - 16)] + c];
  }
}

// Vertex v before skinning: v_template + shape_dirs beta (+ pose_dirs features).
template <class T>
Eigen::Matrix<T, 3, 1> blended_vertex(const HandModel& m, const Kinematics<T>& k, const T* beta,
                                      Eigen::Index v) {
  const bool pose_blend = m.pose_dirs.rows() > 0;
  Eigen::Matrix<T, 3, 1> x;
  for (int c = 0; c < 3; ++c) {
    const Eigen::Index row = 3 * v + c;
    T s = T(m.v_template(v, c));
    const double* sd = m.shape_dirs.data() + row * 10;
    for (int i = 0; i < 10; ++i) s += sd[i] * beta[i];
    if (pose_blend) {
      const double* pd = m.pose_dirs.data() + row * 135;
      for (int i = 0; i < 135; ++i) s += pd[i] * k.features[static_cast<std::size_t>(i)];
    }
    x[c] = s;
  }
  return x;
}

// The whole forward pass for one hand. vertices: 3V outputs; keypoints: 63 outputs (or null).
template <class T>
void hand_forward(const HandModel& m, const T* beta, const T* pose45, const T* global_rot,
                  const T* transl, T* vertices, T* keypoints) {
  Kinematics<T> k;
  kinematics(m, beta, pose45, global_rot, transl, k);
  for (Eigen::Index v = 0; v < m.num_vertices(); ++v)
    skin_vertex(m, k, v, blended_vertex(m, k, beta, v), vertices + 3 * v);
  if (keypoints) keypoints_from(m, k, vertices, keypoints);
}

// The 21 keypoints alone (63 outputs): the kinematics and the 5 fingertip vertices, without
// skinning the rest of the mesh. The same values as hand_forward's keypoints.
template <class T>
void hand_keypoints(const HandModel& m, const T* beta, const T* pose45, const T* global_rot,
                    const T* transl, T* keypoints) {
  Kinematics<T> k;
  kinematics(m, beta, pose45, global_rot, transl, k);
  std::array<T, 15> tips;
  for (int f = 0; f < 5; ++f) {
    const Eigen::Index v = m.tip_vertices[static_cast<std::size_t>(f)];
    skin_vertex(m, k, v, blended_vertex(m, k, beta, v), &tips[static_cast<std::size_t>(3 * f)]);
  }
  for (int i = 0; i < 21; ++i) {
    const int j = HandModel::kKeypointOrder[static_cast<std::size_t>(i)];
    for (int c = 0; c < 3; ++c)
      keypoints[3 * i + c] = j < 16 ? k.joints[static_cast<std::size_t>(j)][c]
                                    : tips[static_cast<std::size_t>(3 * (j - 16) + c)];
  }
}

}  // namespace freehoi::hand_detail
