// A hand model with MANO's parameterization and MANO's equations, whichever hand is loaded:
//
//   v_shaped = v_template + shape_dirs beta                     (shape blend shapes)
//   J        = joint_template + joint_shape_dirs beta           (joints of the shaped hand)
//   v_posed  = v_shaped + pose_dirs vec(R_1 - I, ..., R_15 - I) (pose blend shapes)
//   G_0 = [R_0 | J_0],  G_j = G_parent(j) [R_j | J_j - J_parent(j)]
//   v = sum_j w_j G_j [I | -J_j] v_posed + transl
//
// R_0 is the global rotation, R_1..R_15 the hand pose (axis-angle, radians, in the rest frame,
// which is world-aligned as in MANO). MANO regresses J from v_shaped with J_regressor; that is
// linear, so joint_template = J_regressor v_template and joint_shape_dirs = J_regressor
// shape_dirs give the same joints. 21 keypoints = the 16 joints + 5 fingertip vertices, in
// the common order (wrist; thumb, index, middle, ring, pinky, each base to tip).
//
// Two sources fill this struct:
//   - load_hand_model_file(): an HDF5 model file, written by scripts/convert-mano from the
//     user's own licensed MANO_RIGHT.pkl / MANO_LEFT.pkl (freehoi never ships MANO), or by
//     save_hand_model().
//   - load_webxr_hand(): the built-in default, the MIT-licensed WebXR generic hand
//     (@webxr-input-profiles/assets generic-hand/{right,left}.glb, installed by
//     scripts/fetch-data). Its 25 skin joints map onto MANO's 16; it has no learned shape or
//     pose space: the 10 shape directions are geometric (see webxr_hand.cpp), there are no
//     pose blend shapes, and its "PCA" basis is the identity. Not MANO, and its numbers are
//     not comparable with MANO's.
// No code may assume MANO's 778 vertices: sizes come from the loaded model.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "components/mano_params.hpp"
#include "engine/field.hpp"

namespace freehoi {

struct HandModel {
  static constexpr int kJoints = 16;
  static constexpr int kShape = 10;
  static constexpr int kPoseFeatures = 135;  // 15 joints x 9 entries of (R - I), row-major
  // MANO's kinematic tree: parent of joint j (-1 for the wrist). Joint order: 0 wrist, 1-3
  // index, 4-6 middle, 7-9 pinky, 10-12 ring, 13-15 thumb (MCP/CMC to distal).
  static constexpr std::array<int, 16> kParents = {-1, 0, 1, 2,  0,  4, 5,  0,
                                                   7,  8, 0, 10, 11, 0, 13, 14};
  // 21-keypoint order: entry k is joint k' (< 16) or fingertip k' - 16 (thumb..pinky).
  static constexpr std::array<int, 21> kKeypointOrder = {0, 13, 14, 15, 16, 1,  2, 3, 17, 4, 5,
                                                         6, 18, 10, 11, 12, 19, 7, 8, 9,  20};

  std::string name;  // "builtin-webxr-right", "mano-right", ...
  HandSide side = HandSide::kRight;
  PointsXd v_template;  // (V, 3) rest vertices, metres
  FacesXi faces;        // (F, 3)
  using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrixXd shape_dirs;  // (3V, 10): row 3v+c = offset of vertex v, axis c, per unit beta, m
  RowMatrixXd pose_dirs;   // (3V, 135) or empty (no pose blend shapes), m
  Eigen::Matrix<double, 16, 3, Eigen::RowMajor> joint_template;        // rest joints, metres
  Eigen::Matrix<double, 48, 10> joint_shape_dirs;                      // row 3j+c per unit beta, m
  Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor> weights;  // (V, 16), rows sum to 1
  std::array<int, 5> tip_vertices{};  // fingertip vertex of thumb, index, middle, ring, pinky
  // Pose PCA: hand_pose = pca_mean + coeffs * pca_components.topRows(n) (rows are components).
  Eigen::Matrix<double, 45, 45, Eigen::RowMajor> pca_components;
  Eigen::Matrix<double, 45, 1> pca_mean;

  Eigen::Index num_vertices() const { return v_template.rows(); }
  // Throws std::invalid_argument naming what is inconsistent (sizes, weights, tips).
  void validate() const;
};

// Loads a WebXR hand .glb (built-in default). Throws std::runtime_error naming the file and
// what is missing.
HandModel load_webxr_hand(const std::string& path);

// HDF5 model file (layout in docs/hand-model.md; h5py can read it). Throws std::runtime_error
// naming the file and the dataset that is missing or malformed.
HandModel load_hand_model_file(const std::string& path);
void save_hand_model(const HandModel& model, const std::string& path);

// Resolves a model by name or path: "builtin-right" / "builtin-left" (or the full
// "builtin-webxr-*" names) load the WebXR hand from open/hand/ of the data directory
// (systems/data/data_dir.hpp);
// "mano-right" / "mano-left" load $FREEHOI_MANO_DIR/mano_{right,left}.h5; a path ending in
// .h5 or .glb loads that file.
HandModel load_hand_model(const std::string& name_or_path);

// Absolute axis-angle hand pose (45) from PCA coefficients (first n components, n <= 45).
std::array<float, 45> hand_pose_from_pca(const HandModel& model, const std::vector<double>& coeffs);

struct HandPose {
  PointsXf vertices;  // (V, 3) metres
  Joints21f joints;   // 21 keypoints, common order
};

HandPose pose_hand(const HandModel& model, const ManoParams& params);

// Batched forward: one HandPose per parameter set, in parallel over hands (oneTBB).
std::vector<HandPose> pose_hands(const HandModel& model, const std::vector<ManoParams>& params);

// Double-precision forward into caller-owned buffers (the fast path; reuses no state).
// vertices: 3V values (x, y, z per vertex); keypoints: 63 values.
void pose_hand_d(const HandModel& model, const double* beta10, const double* pose45,
                 const double* global_rot3, const double* transl3, double* vertices,
                 double* keypoints);

// Batched double-precision forward of n hands: params holds 61 values per hand (beta 10, hand
// pose 45, global rotation 3, translation 3); vertices 3V and keypoints 63 (or null) per hand.
void pose_hands_d(const HandModel& model, std::size_t n, const double* params, double* vertices,
                  double* keypoints);

}  // namespace freehoi
