#include "systems/physics/contact_closing.hpp"

#include <algorithm>
#include <stdexcept>

#include "components/contact_maps.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_distance.hpp"

namespace freehoi {

namespace {

// Each vertex's distance to the surface (unsigned).
std::vector<double> vertex_gaps(const PointsXf& V, const MeshDistance& surface) {
  std::vector<double> d(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    d[static_cast<std::size_t>(v)] = surface.closest(V.row(v).cast<double>().transpose()).distance;
  return d;
}

}  // namespace

double hand_object_gap_m(const PointsXf& hand_vertices_m, const ObjectMesh& object) {
  if (object.faces.rows() == 0) throw std::invalid_argument("hand_object_gap_m: empty mesh");
  const std::vector<double> d =
      vertex_gaps(hand_vertices_m, MeshDistance(object.vertices.cast<double>(), object.faces));
  return d.empty() ? 0.0 : *std::min_element(d.begin(), d.end());
}

ContactClosingResult close_contact(const HandModel& model, const HandPhysics& physics,
                                   const ObjectMesh& object, const PointsXd& object_points,
                                   ManoParams& hand, const ContactClosingSettings& s) {
  if (object.faces.rows() == 0) throw std::invalid_argument("close_contact: empty object mesh");
  ContactClosingResult r;
  const MeshDistance surface(object.vertices.cast<double>(), object.faces);
  const std::vector<double> d = vertex_gaps(pose_hand(model, hand).vertices, surface);
  r.gap_before_m = r.gap_after_m = *std::min_element(d.begin(), d.end());
  if (!s.enabled || r.gap_before_m <= s.touch_m || r.gap_before_m > s.reach_m) return r;
  ContactMaps targets;
  targets.object.assign(static_cast<std::size_t>(object_points.rows()), 0);
  targets.hand.resize(d.size());
  for (std::size_t v = 0; v < d.size(); ++v) {
    targets.hand[v] = d[v] <= r.gap_before_m + s.band_m;
    r.attracted += targets.hand[v];
  }
  ManoParams trial = hand;
  refine_hand(model, physics, object, object_points, trial, s.refine, &targets);
  const std::vector<double> after = vertex_gaps(pose_hand(model, trial).vertices, surface);
  const double gap = *std::min_element(after.begin(), after.end());
  if (gap < r.gap_before_m) {
    hand = trial;
    r.gap_after_m = gap;
    r.applied = true;
  }
  return r;
}

}  // namespace freehoi
