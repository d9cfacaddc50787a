// A hand model with MANO's parameterization (ManoParams: 15 joints x axis-angle, global
// rotation about the wrist, translation) evaluated by linear blend skinning, MANO-style:
// rest frames are world-aligned, G_0 = [R_0 | J_0], G_j = G_parent(j) [R_j | J_j - J_parent(j)],
// and each vertex moves by sum_j w_j G_j [I | -J_j].
//
// Built-in default (this file): the MIT-licensed WebXR generic hand (@webxr-input-profiles/
// assets, generic-hand/{right,left}.glb), loaded with assimp. Its 25 skin joints map onto MANO's
// 16: the four finger metacarpals move with the wrist, each tip with its distal joint; the
// thumb's metacarpal, proximal and distal joints are MANO's CMC, MCP and IP. Vertex and joint
// counts come from the file (1360 vertices here), never from MANO's 778. Not yet: the shape
// space (beta is ignored), pose blend shapes, PCA poses, Jacobians, the MANO file converter.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "components/mano_params.hpp"
#include "engine/field.hpp"

namespace freehoi {

struct HandModel {
  std::string name;      // "builtin-webxr-right"
  PointsXf rest_vertices;  // (V, 3) metres
  FacesXi faces;
  // Skinning weights over MANO's 16 joints, (V, 16), rows sum to 1.
  Eigen::Matrix<float, Eigen::Dynamic, 16, Eigen::RowMajor> weights;
  std::array<Eigen::Vector3d, 16> rest_joints;  // MANO order, metres
  std::array<Eigen::Vector3d, 5> rest_tips;     // thumb, index, middle, ring, pinky
  // MANO's kinematic tree: parent of joint j (-1 for the wrist).
  static constexpr std::array<int, 16> kParents = {-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14};
};

// Loads a WebXR hand .glb. Throws std::runtime_error naming the file and what is missing.
HandModel load_webxr_hand(const std::string& path);

struct HandPose {
  PointsXf vertices;  // (V, 3) metres
  Joints21f joints;   // 21 keypoints, common order (wrist; thumb, index, middle, ring, pinky)
};

HandPose pose_hand(const HandModel& model, const ManoParams& params);

}  // namespace freehoi
