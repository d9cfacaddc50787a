// Test-time adaptation (issue 11: "TTA 500 iterations < 2 s" per sample on one core), without
// a network, so the optimisation alone is timed:
//   - scene: the bunny, 15 cm across (69,666 triangles), 3000 of its vertices as the object
//     points, the built-in right hand (1360 vertices);
//   - hands: scripted placements (poke, push, lift; random variations, seeds 1..K), each
//     disturbed as a generated hand is (every finger joint by N(0, 0.1 rad) per axis, the hand
//     moved 4 mm into the object along its approach), then adapted with tta_settings(500)
//     towards the contact maps of the undisturbed placement (Eq. 1's maps: what a contact CVAE
//     that agrees with the intended hand gives);
//   - the time of each loss term at the start pose, so what dominates is visible.
// Prints seconds per sample, PD and PV before and after, and the term table.
//
// With --broad the targets are as broad as an untrained model's maps (what `generate` gives
// before the CVAEs have learnt; bench/touch_bench.cpp measured 2511 / 453 contact points):
// every object point within 8 cm of the undisturbed hand, every hand vertex within 3 cm of
// the object points. The cost of L_contact and L_cyc grows with the contact points.
// Usage: freehoi_tta_bench [SAMPLES_PER_ACTION] [ITERATIONS] [--broad]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include "bench_bunny.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_jacobian.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/hand/scripted_placement.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/physics/refine_hand.hpp"
#include "systems/touch/tta_system.hpp"

using namespace freehoi;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <typename F>
double mean_seconds(int repeats, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) f();
  return seconds_since(t0) / repeats;
}

// 1 for each point of `a` within `radius_m` of a point of `b` (exhaustive; the bench's setup).
std::vector<std::uint8_t> within(const PointsXd& a, const PointsXd& b, double radius_m) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(a.rows()), 0);
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    out[static_cast<std::size_t>(i)] =
        (b.rowwise() - a.row(i)).rowwise().squaredNorm().minCoeff() < radius_m * radius_m;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int per_action = argc > 1 ? std::atoi(argv[1]) : 2;
  const int iterations = argc > 2 ? std::atoi(argv[2]) : 500;
  const bool broad = argc > 3 && std::string(argv[3]) == "--broad";
  setvbuf(stdout, nullptr, _IOLBF, 0);
  const auto hand = labelled_hand("builtin-right");
  const HandModel& model = hand->model;
  const ObjectMesh bunny = bench::bench_bunny();
  constexpr int kObjectPoints = 3000;
  const PointsXd object_m = bench::bench_bunny_points(bunny, kObjectPoints).cast<double>();
  const HandPhysics physics = make_hand_physics(model);
  std::printf(
      "TTA bench: bunny %ld triangles, %d object points, hand %ld vertices, %d iterations\n",
      static_cast<long>(bunny.faces.rows()), kObjectPoints, static_cast<long>(model.num_vertices()),
      iterations);

  std::mt19937_64 rng(7);
  std::normal_distribution<double> joint(0.0, 0.1);
  double total_s = 0, pd[2] = {0, 0}, pv[2] = {0, 0}, contacts[2] = {0, 0};
  int n = 0;
  std::vector<ManoParams> starts;
  std::vector<ContactMaps> all_targets;
  for (const std::string action : {"poke", "push", "lift"}) {
    for (int k = 1; k <= per_action; ++k) {
      const PlacementVariation var = random_placement_variation(action, k);
      const ManoParams placed = scripted_placement(model, bunny, action, var);
      const PointsXd v = pose_hand(model, placed).vertices.cast<double>();
      const ContactMapResult maps = compute_contact_maps(object_m, v);
      ContactMaps targets;
      targets.object = maps.object;
      targets.hand = maps.hand;
      if (broad) {
        targets.object = within(object_m, v, 0.08);
        targets.hand = within(v, object_m, 0.03);
      }
      contacts[0] += std::count(targets.object.begin(), targets.object.end(), 1);
      contacts[1] += std::count(targets.hand.begin(), targets.hand.end(), 1);
      ManoParams start = placed;
      for (auto& a : start.hand_pose) a += static_cast<float>(joint(rng));
      // 4 mm towards the object's centre (the origin), as a generated hand overshoots.
      const Eigen::Vector3d into = -v.colwise().mean().transpose().normalized();
      for (int c = 0; c < 3; ++c)
        start.transl[static_cast<std::size_t>(c)] += static_cast<float>(4e-3 * into[c]);
      starts.push_back(start);
      all_targets.push_back(targets);
      ManoParams adapted = start;
      const auto t0 = std::chrono::steady_clock::now();
      refine_hand(model, physics, bunny, object_m, adapted, tta_settings(iterations), &targets);
      total_s += seconds_since(t0);
      for (int s = 0; s < 2; ++s) {
        const PointsXf hv = pose_hand(model, s ? adapted : start).vertices;
        pd[s] += penetration_depth_cm(hv, bunny);
        pv[s] += penetration_volume_cm3(seal_mesh(ObjectMesh{hv, model.faces, {}}), bunny);
      }
      ++n;
    }
  }
  std::printf(
      "TTA per sample: %.3f s (%d iterations, %d samples); PD %.3f -> %.3f cm, PV %.3f -> %.3f "
      "cm3; contact targets object/hand %.0f/%.0f on average\n",
      total_s / n, iterations, n, pd[0] / n, pd[1] / n, pv[0] / n, pv[1] / n, contacts[0] / n,
      contacts[1] / n);

  // Each term at every sample's start pose (mean over the samples and 20 repeats).
  const MeshDistance surface(bunny.vertices.cast<double>(), bunny.faces);
  const InsideTest inside(bunny.vertices, bunny.faces);
  const auto prep_t0 = std::chrono::steady_clock::now();
  {
    const MeshDistance d(bunny.vertices.cast<double>(), bunny.faces);
    const InsideTest t(bunny.vertices, bunny.faces);
  }
  const double t_prep = seconds_since(prep_t0);
  double t_pen = 0, t_con = 0, t_cyc = 0, t_self = 0, t_vjp = 0, t_all = 0;
  const int r = 20;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const HandPose posed = pose_hand(model, starts[i]);
    const PointsXd V = posed.vertices.cast<double>();
    const Keypoints21d K = posed.joints.cast<double>();
    const HandParameterVector x = pack_hand_parameters(starts[i]);
    const ContactMaps& c = all_targets[i];
    t_pen += mean_seconds(r, [&] { penetration_loss(V, physics, surface, object_m, &inside); });
    t_con += mean_seconds(r, [&] { contact_loss(V, c.hand, surface, object_m, c.object); });
    t_cyc += mean_seconds(r, [&] { cycle_loss(V, c.hand, object_m, c.object, 1e-6); });
    t_self += mean_seconds(r, [&] { self_penetration_loss(physics.self, V, K); });
    const Eigen::VectorXd g = Eigen::VectorXd::Ones(3 * model.num_vertices() + 63);
    t_vjp += mean_seconds(r, [&] { hand_vjp(model, x, g); });
    HoiScene scene;
    scene.object_surface = &surface;
    scene.object_inside = &inside;
    scene.object_points = object_m;
    scene.object_contact = c.object;
    scene.hand_contact = c.hand;
    t_all +=
        mean_seconds(r, [&] { refinement_loss(model, physics, x, scene, tta_settings().weights); });
  }
  const double k = 1e3 / static_cast<double>(starts.size());
  std::printf(
      "\n| term (mean over the start poses) | ms per call |\n|---|---:|\n"
      "| penetration (both ways) | %.3f |\n| contact | %.3f |\n| cycle | %.3f |\n"
      "| self-penetration | %.3f |\n| hand forward + J^T g (all vertices) | %.3f |\n"
      "| refinement_loss, all terms and gradient | %.3f |\n"
      "| object preparation (MeshDistance + InsideTest), once per sample | %.3f |\n",
      k * t_pen, k * t_con, k * t_cyc, k * t_self, k * t_vjp, k * t_all, 1e3 * t_prep);
  return 0;
}
