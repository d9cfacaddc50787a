// The built-in default hand: the MIT-licensed WebXR generic hand, mapped onto MANO's
// parameterization, with a geometric 10-dimensional shape space.
//
// Joint mapping: the four finger metacarpals move with the wrist; the thumb's metacarpal,
// proximal and distal joints are MANO's CMC, MCP and IP; each WebXR tip joint's skin weights
// go to its distal joint. Fingertip keypoints are the vertex of the distal segment farthest
// along the distal bone (MANO also uses a surface vertex).
//
// Shape space: beta_k = +1 makes quantity k 5 % larger (linear blend shapes, so beta = 2 is
// 10 %). These are designed directions, not MANO's PCA of scanned hands:
//   0 overall size (scale about the wrist)      5 middle finger length
//   1 palm width (across the knuckles)          6 ring finger length
//   2 palm length (wrist to knuckles; fingers   7 pinky finger length
//     ride along)                                8 palm thickness (palmar-dorsal)
//   3 thumb length                               9 finger thickness (about the bone axes)
//   4 index finger length
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <map>
#include <stdexcept>

#include "systems/hand/hand_model.hpp"

namespace freehoi {

namespace {

// WebXR joint name -> MANO joint (16 + k = tip of finger k, thumb..pinky).
const std::map<std::string, int>& joint_map() {
  static const std::map<std::string, int> m = {
      {"wrist", 0},
      {"index-finger-metacarpal", 0}, {"middle-finger-metacarpal", 0},
      {"ring-finger-metacarpal", 0},  {"pinky-finger-metacarpal", 0},
      {"index-finger-phalanx-proximal", 1}, {"index-finger-phalanx-intermediate", 2},
      {"index-finger-phalanx-distal", 3},   {"middle-finger-phalanx-proximal", 4},
      {"middle-finger-phalanx-intermediate", 5}, {"middle-finger-phalanx-distal", 6},
      {"pinky-finger-phalanx-proximal", 7}, {"pinky-finger-phalanx-intermediate", 8},
      {"pinky-finger-phalanx-distal", 9},   {"ring-finger-phalanx-proximal", 10},
      {"ring-finger-phalanx-intermediate", 11}, {"ring-finger-phalanx-distal", 12},
      {"thumb-metacarpal", 13}, {"thumb-phalanx-proximal", 14}, {"thumb-phalanx-distal", 15},
      {"thumb-tip", 16}, {"index-finger-tip", 17}, {"middle-finger-tip", 18},
      {"ring-finger-tip", 19}, {"pinky-finger-tip", 20}};
  return m;
}
// Per finger (thumb, index, middle, ring, pinky): its MANO joints base to distal.
constexpr std::array<std::array<int, 3>, 5> kFingerJoints = {
    {{13, 14, 15}, {1, 2, 3}, {4, 5, 6}, {10, 11, 12}, {7, 8, 9}}};
constexpr double kStep = 0.05;  // 5 % per unit beta

using Vec3 = Eigen::Vector3d;

// Closest point to x on segment [a, b].
Vec3 closest_on_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((x - a).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
  return a + t * d;
}

}  // namespace

HandModel load_webxr_hand(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || scene->mNumMeshes == 0)
    throw std::runtime_error("hand model " + path + ": " + importer.GetErrorString());
  const aiMesh* mesh = scene->mMeshes[0];
  if (mesh->mNumBones == 0) throw std::runtime_error("hand model " + path + " has no skin");
  HandModel h;
  const bool left = path.find("left") != std::string::npos;
  h.side = left ? HandSide::kLeft : HandSide::kRight;
  h.name = std::string("builtin-webxr-") + (left ? "left" : "right");
  const Eigen::Index nv = mesh->mNumVertices;
  h.v_template.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v)
    h.v_template.row(v) << mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z;
  h.faces.resize(mesh->mNumFaces, 3);
  for (unsigned f = 0; f < mesh->mNumFaces; ++f)
    for (int k = 0; k < 3; ++k) h.faces(f, k) = static_cast<std::int32_t>(mesh->mFaces[f].mIndices[k]);
  h.weights.setZero(nv, 16);
  std::array<bool, 21> found{};
  std::array<Vec3, 5> tip_joints;
  constexpr std::array<int, 5> kTipParent = {15, 3, 6, 12, 9};
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const auto it = joint_map().find(bone->mName.C_Str());
    if (it == joint_map().end()) continue;
    // A joint's bind pose is the inverse of its offset (inverse bind) matrix; its
    // translation is the joint's rest position.
    aiMatrix4x4 bind = bone->mOffsetMatrix;
    bind.Inverse();
    const Vec3 position(bind.a4, bind.b4, bind.c4);
    const int j = it->second;
    const bool is_joint = j < 16 && (j != 0 || std::string(bone->mName.C_Str()) == "wrist");
    if (is_joint) h.joint_template.row(j) = position.transpose();
    if (j >= 16) tip_joints[static_cast<std::size_t>(j - 16)] = position;
    if (is_joint || j >= 16) found[static_cast<std::size_t>(j)] = true;
    const int target = j < 16 ? j : kTipParent[static_cast<std::size_t>(j - 16)];
    for (unsigned w = 0; w < bone->mNumWeights; ++w)
      h.weights(bone->mWeights[w].mVertexId, target) += bone->mWeights[w].mWeight;
  }
  for (std::size_t j = 0; j < found.size(); ++j)
    if (!found[j]) throw std::runtime_error("hand model " + path + " lacks joint " + std::to_string(j));
  for (Eigen::Index v = 0; v < nv; ++v) {
    const double s = h.weights.row(v).sum();
    if (s <= 0) throw std::runtime_error("hand model " + path + ": vertex " + std::to_string(v) + " has no weights");
    h.weights.row(v) /= s;
  }
  auto joint = [&](int j) -> Vec3 { return h.joint_template.row(j).transpose(); };
  auto dominant = [&](Eigen::Index v) {
    Eigen::Index j;
    h.weights.row(v).maxCoeff(&j);
    return static_cast<int>(j);
  };

  // Fingertip vertices: farthest along the distal bone among the distal segment's vertices.
  for (int f = 0; f < 5; ++f) {
    const int d = kFingerJoints[static_cast<std::size_t>(f)][2];
    const Vec3 axis = (tip_joints[static_cast<std::size_t>(f)] - joint(d)).normalized();
    double best = -1e9;
    for (Eigen::Index v = 0; v < nv; ++v) {
      if (dominant(v) != d) continue;
      const double s = (h.v_template.row(v).transpose() - joint(d)).dot(axis);
      if (s > best) best = s, h.tip_vertices[static_cast<std::size_t>(f)] = static_cast<int>(v);
    }
    if (best == -1e9) throw std::runtime_error("hand model " + path + ": finger " + std::to_string(f) + " has no distal vertices");
  }

  // The geometric shape space (header comment). Each direction is a fixed displacement field
  // times kStep, applied alike to vertices and joints so the skeleton stays inside the skin.
  const Vec3 wrist = joint(0), index_mcp = joint(1), middle_mcp = joint(4), pinky_mcp = joint(7);
  const Vec3 length_axis = (middle_mcp - wrist).normalized();
  Vec3 palmar = (index_mcp - wrist).cross(pinky_mcp - wrist).normalized();
  if (left) palmar = -palmar;
  const Vec3 width_axis = length_axis.cross(palmar).normalized();
  const double palm_length = (middle_mcp - wrist).dot(length_axis);
  const Vec3 palm_centre = (wrist + index_mcp + middle_mcp + pinky_mcp + joint(10)) / 5.0;
  std::array<Vec3, 5> finger_base, finger_axis;
  std::array<double, 5> finger_length;
  for (int f = 0; f < 5; ++f) {
    // The thumb's length runs from its MCP (the CMC sits in the palm).
    finger_base[f] = joint(kFingerJoints[f][f == 0 ? 1 : 0]);
    const Vec3 d = h.v_template.row(h.tip_vertices[f]).transpose() - finger_base[f];
    finger_length[f] = d.norm();
    finger_axis[f] = d / finger_length[f];
  }
  auto finger_weight = [&](const Eigen::Index v, int f) {
    double w = 0;
    for (int j : kFingerJoints[static_cast<std::size_t>(f)])
      if (f != 0 || j != 13) w += h.weights(v, j);
    return w;
  };
  // Displacement of a point x (vertex v, or joint j when v < 0) along direction k.
  auto displacement = [&](int k, const Vec3& x, Eigen::Index v, int j) -> Vec3 {
    const Vec3 r = x - wrist;
    switch (k) {
      case 0: return r;
      case 1: return r.dot(width_axis) * width_axis;
      case 2: return std::clamp(r.dot(length_axis), 0.0, palm_length) * length_axis;
      case 3: case 4: case 5: case 6: case 7: {
        const int f = k - 3;
        double w;
        if (v >= 0) {
          w = finger_weight(v, f);
        } else {
          const auto& fj = kFingerJoints[static_cast<std::size_t>(f)];
          w = std::find(fj.begin(), fj.end(), j) != fj.end() && (f != 0 || j != 13) ? 1.0 : 0.0;
        }
        return w * std::max(0.0, (x - finger_base[f]).dot(finger_axis[f])) * finger_axis[f];
      }
      case 8: {
        if (v < 0) return Vec3::Zero();
        return h.weights(v, 0) * (x - palm_centre).dot(palmar) * palmar;
      }
      case 9: {
        if (v < 0) return Vec3::Zero();
        const int d = dominant(v);
        if (d == 0) return Vec3::Zero();
        // The bone of joint d runs to its child joint, or to the fingertip.
        Vec3 end = Vec3::Zero();
        bool has_child = false;
        for (int c = 1; c < 16; ++c)
          if (HandModel::kParents[c] == d) end = joint(c), has_child = true;
        if (!has_child)
          for (int f = 0; f < 5; ++f)
            if (kFingerJoints[f][2] == d) end = h.v_template.row(h.tip_vertices[f]).transpose();
        return (1.0 - h.weights(v, 0)) * (x - closest_on_segment(x, joint(d), end));
      }
    }
    return Vec3::Zero();
  };
  h.shape_dirs.setZero(3 * nv, 10);
  for (int k = 0; k < 10; ++k) {
    for (Eigen::Index v = 0; v < nv; ++v) {
      const Vec3 d = kStep * displacement(k, h.v_template.row(v).transpose(), v, -1);
      for (int c = 0; c < 3; ++c) h.shape_dirs(3 * v + c, k) = d[c];
    }
    for (int j = 0; j < 16; ++j) {
      const Vec3 d = kStep * displacement(k, joint(j), -1, j);
      for (int c = 0; c < 3; ++c) h.joint_shape_dirs(3 * j + c, k) = d[c];
    }
  }
  h.pose_dirs.resize(0, 0);  // the WebXR hand has no pose blend shapes
  h.pca_components.setIdentity();
  h.pca_mean.setZero();
  h.validate();
  return h;
}

}  // namespace freehoi
