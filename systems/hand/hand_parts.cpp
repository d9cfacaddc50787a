#include "systems/hand/hand_parts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "systems/mesh/vertex_normals.hpp"

namespace freehoi {

const std::array<const char*, kHandParts> kHandPartNames = {
    "thumb pad",     "index pad",     "middle pad",     "ring pad",     "pinky pad",
    "thumb nail",    "index nail",    "middle nail",    "ring nail",    "pinky nail",
    "thumb knuckle", "index knuckle", "middle knuckle", "ring knuckle", "pinky knuckle",
    "palm",          "back of palm"};
const std::array<const char*, kHandCategories> kHandCategoryNames = {
    "thumb pad", "index pad", "middle pad", "ring pad", "pinky pad", "palm", "back of palm"};

namespace {

// MANO joint -> finger (0 thumb .. 4 pinky) and segment (0 proximal, 1 intermediate, 2 distal),
// or finger -1 for the palm region (wrist, thumb CMC).
struct Segment {
  int finger, segment;
};
Segment segment_of(int joint) {
  switch (joint) {
    case 1:
    case 2:
    case 3:
      return {1, joint - 1};
    case 4:
    case 5:
    case 6:
      return {2, joint - 4};
    case 10:
    case 11:
    case 12:
      return {3, joint - 10};
    case 7:
    case 8:
    case 9:
      return {4, joint - 7};
    case 14:
      return {0, 0};
    case 15:
      return {0, 2};
    default:
      return {-1, 0};
  }
}

Eigen::Vector3d joint_at(const HandModel& m, int j) { return m.joint_template.row(j).transpose(); }

}  // namespace

Eigen::Vector3d palmar_direction(const HandModel& m) {
  const Eigen::Vector3d w = joint_at(m, 0);
  Eigen::Vector3d n = (joint_at(m, 1) - w).cross(joint_at(m, 7) - w).normalized();
  return m.side == HandSide::kLeft ? -n : n;
}

Eigen::Vector3d bone_axis(const HandModel& m, int joint) {
  for (int c = 1; c < 16; ++c)
    if (HandModel::kParents[static_cast<std::size_t>(c)] == joint) {
      if (joint == 0)
        return (joint_at(m, 4) - joint_at(m, 0)).normalized();  // wrist: towards middle MCP
      return (joint_at(m, c) - joint_at(m, joint)).normalized();
    }
  // A distal joint: towards its fingertip vertex.
  constexpr std::array<int, 5> kDistal = {15, 3, 6, 12, 9};
  for (int f = 0; f < 5; ++f)
    if (kDistal[static_cast<std::size_t>(f)] == joint)
      return (m.v_template.row(m.tip_vertices[static_cast<std::size_t>(f)]).transpose() -
              joint_at(m, joint))
          .normalized();
  throw std::invalid_argument("bone_axis: no joint " + std::to_string(joint));
}

Eigen::Vector3d bone_palmar_direction(const HandModel& m, int joint) {
  Eigen::Vector3d p = palmar_direction(m);
  if (joint >= 13) p = (p + (joint_at(m, 1) - joint_at(m, 14)).normalized()).normalized();
  const Eigen::Vector3d u = bone_axis(m, joint);
  return (p - p.dot(u) * u).normalized();
}

std::vector<int> label_hand_parts(const HandModel& m) {
  const Eigen::Index nv = m.num_vertices();
  const PointsXd normals = area_weighted_vertex_normals(m.v_template, m.faces);
  std::array<Eigen::Vector3d, 16> palmar;
  for (int j = 0; j < 16; ++j)
    palmar[static_cast<std::size_t>(j)] =
        j == 0 || j == 13 ? palmar_direction(m) : bone_palmar_direction(m, j);
  std::vector<int> labels(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) {
    Eigen::Index j;
    m.weights.row(v).maxCoeff(&j);
    const bool palmar_side = normals.row(v).dot(palmar[static_cast<std::size_t>(j)]) > 0;
    const Segment s = segment_of(static_cast<int>(j));
    int label;
    if (s.finger < 0)
      label = palmar_side ? 15 : 16;
    else if (palmar_side)
      label = s.finger;
    else
      label = s.segment == 2 ? 5 + s.finger : 10 + s.finger;
    labels[static_cast<std::size_t>(v)] = label;
  }
  return labels;
}

std::uint8_t label7_from_parts(const std::array<std::uint8_t, 17>& parts) {
  std::uint8_t bits = 0;
  for (int p = 0; p < kHandParts; ++p)
    if (parts[static_cast<std::size_t>(p)])
      bits |= static_cast<std::uint8_t>(1u << hand_part_category(p));
  return bits;
}

PartContacts part_contacts_from_map(const std::vector<int>& labels,
                                    const std::vector<std::uint8_t>& hand_contact,
                                    int min_vertices) {
  if (labels.size() != hand_contact.size())
    throw std::invalid_argument("part contacts: hand contact map has " +
                                std::to_string(hand_contact.size()) + " values for a hand of " +
                                std::to_string(labels.size()) + " vertices");
  std::array<int, 17> count{};
  for (std::size_t v = 0; v < labels.size(); ++v)
    if (hand_contact[v]) ++count[static_cast<std::size_t>(labels[v])];
  PartContacts pc;
  for (int p = 0; p < kHandParts; ++p)
    pc.parts[static_cast<std::size_t>(p)] = count[static_cast<std::size_t>(p)] >= min_vertices;
  pc.label7 = label7_from_parts(pc.parts);
  return pc;
}

std::shared_ptr<const LabelledHand> labelled_hand(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const LabelledHand>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[name];
  if (!slot) {
    auto m = std::make_shared<LabelledHand>();
    m->model = load_hand_model(name);
    m->labels = label_hand_parts(m->model);
    slot = m;
  }
  return slot;
}

std::vector<std::string> hand_parts_in_text(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  // Longest names first, each match blanked out, so a shorter name cannot match inside it.
  std::array<int, kHandParts> order{};
  for (int p = 0; p < kHandParts; ++p) order[static_cast<std::size_t>(p)] = p;
  std::stable_sort(order.begin(), order.end(), [](int a, int b) {
    return std::strlen(kHandPartNames[static_cast<std::size_t>(a)]) >
           std::strlen(kHandPartNames[static_cast<std::size_t>(b)]);
  });
  std::array<bool, kHandParts> named{};
  for (int p : order) {
    const std::string name = kHandPartNames[static_cast<std::size_t>(p)];
    for (std::size_t at = lower.find(name); at != std::string::npos; at = lower.find(name, at)) {
      named[static_cast<std::size_t>(p)] = true;
      lower.replace(at, name.size(), name.size(), ' ');
    }
  }
  std::vector<std::string> out;
  for (int p = 0; p < kHandParts; ++p)
    if (named[static_cast<std::size_t>(p)])
      out.emplace_back(kHandPartNames[static_cast<std::size_t>(p)]);
  return out;
}

}  // namespace freehoi
