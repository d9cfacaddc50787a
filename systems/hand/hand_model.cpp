#include "systems/hand/hand_model.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <map>
#include <stdexcept>

namespace freehoi {

namespace {

// WebXR joint name -> MANO joint (16 = tip of finger k is 16 + k).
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
// The distal joint each tip follows.
constexpr std::array<int, 5> kTipParent = {15, 3, 6, 12, 9};

Eigen::Matrix3d rodrigues(const float* aa) {
  const Eigen::Vector3d v(aa[0], aa[1], aa[2]);
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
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
  h.name = std::string("builtin-webxr-") + (path.find("left") != std::string::npos ? "left" : "right");
  const Eigen::Index nv = mesh->mNumVertices;
  h.rest_vertices.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v)
    h.rest_vertices.row(v) << mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z;
  h.faces.resize(mesh->mNumFaces, 3);
  for (unsigned f = 0; f < mesh->mNumFaces; ++f)
    for (int k = 0; k < 3; ++k) h.faces(f, k) = static_cast<std::int32_t>(mesh->mFaces[f].mIndices[k]);
  h.weights.setZero(nv, 16);
  std::array<bool, 21> found{};
  for (unsigned b = 0; b < mesh->mNumBones; ++b) {
    const aiBone* bone = mesh->mBones[b];
    const auto it = joint_map().find(bone->mName.C_Str());
    if (it == joint_map().end()) continue;
    // The bind pose of a joint is the inverse of its offset (inverse bind) matrix; its
    // translation is the joint's rest position.
    aiMatrix4x4 bind = bone->mOffsetMatrix;
    bind.Inverse();
    const Eigen::Vector3d position(bind.a4, bind.b4, bind.c4);
    const int j = it->second;
    const bool is_joint = j < 16 && (j != 0 || std::string(bone->mName.C_Str()) == "wrist");
    if (is_joint) h.rest_joints[static_cast<std::size_t>(j)] = position;
    if (j >= 16) h.rest_tips[static_cast<std::size_t>(j - 16)] = position;
    if (is_joint || j >= 16) found[static_cast<std::size_t>(j)] = true;
    const int target = j < 16 ? j : kTipParent[static_cast<std::size_t>(j - 16)];
    for (unsigned w = 0; w < bone->mNumWeights; ++w)
      h.weights(bone->mWeights[w].mVertexId, target) += bone->mWeights[w].mWeight;
  }
  for (std::size_t j = 0; j < found.size(); ++j)
    if (!found[j]) throw std::runtime_error("hand model " + path + " lacks joint " + std::to_string(j));
  for (Eigen::Index v = 0; v < nv; ++v) {
    const float s = h.weights.row(v).sum();
    if (s <= 0) throw std::runtime_error("hand model " + path + ": vertex " + std::to_string(v) + " has no weights");
    h.weights.row(v) /= s;
  }
  return h;
}

HandPose pose_hand(const HandModel& h, const ManoParams& p) {
  std::array<Eigen::Matrix3d, 16> R;
  std::array<Eigen::Vector3d, 16> t;  // G_j = [R[j] | t[j]]
  R[0] = rodrigues(p.global_rot.data());
  t[0] = h.rest_joints[0];
  for (int j = 1; j < 16; ++j) {
    const int parent = HandModel::kParents[static_cast<std::size_t>(j)];
    const Eigen::Matrix3d local = rodrigues(p.hand_pose.data() + 3 * (j - 1));
    R[j] = R[parent] * local;
    t[j] = R[parent] * (h.rest_joints[j] - h.rest_joints[parent]) + t[parent];
  }
  const Eigen::Vector3d transl(p.transl[0], p.transl[1], p.transl[2]);
  // Skinning transforms A_j = G_j [I | -J_j]: x -> R_j x + (t_j - R_j J_j).
  std::array<Eigen::Matrix3d, 16> AR;
  std::array<Eigen::Vector3d, 16> At;
  for (int j = 0; j < 16; ++j) {
    AR[j] = R[j];
    At[j] = t[j] - R[j] * h.rest_joints[j] + transl;
  }
  HandPose out;
  const Eigen::Index nv = h.rest_vertices.rows();
  out.vertices.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d x = h.rest_vertices.row(v).transpose().cast<double>();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (int j = 0; j < 16; ++j) {
      const double w = h.weights(v, j);
      if (w != 0) y += w * (AR[j] * x + At[j]);
    }
    out.vertices.row(v) = y.cast<float>().transpose();
  }
  // 21 keypoints: 16 joints + 5 tips, in the common order.
  static constexpr std::array<int, 21> kOrder = {0, 13, 14, 15, 16, 1, 2, 3, 17, 4, 5,
                                                 6, 18, 10, 11, 12, 19, 7, 8, 9, 20};
  for (int k = 0; k < 21; ++k) {
    const int j = kOrder[static_cast<std::size_t>(k)];
    Eigen::Vector3d x;
    if (j < 16) {
      x = t[j] + transl;
    } else {
      const int d = kTipParent[static_cast<std::size_t>(j - 16)];
      x = AR[d] * h.rest_tips[static_cast<std::size_t>(j - 16)] + At[d];
    }
    out.joints.row(k) = x.cast<float>().transpose();
  }
  return out;
}

}  // namespace freehoi
