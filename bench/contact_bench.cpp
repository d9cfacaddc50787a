// freehoi_contact_bench: the contact-map figures of the contacts issue.
//   freehoi_contact_bench scene DIR          writes DIR/o.f64, DIR/h.f64 (bunny + posed hand)
//   freehoi_contact_bench single DIR REPS    median ms per sample, one thread
//   freehoi_contact_bench batch N THREADS    N samples through the scheduler (batch mode)
//   freehoi_contact_bench hand BATCH REPS [MODEL.h5]  hand forward with shape and pose blend
//                                            shapes, microseconds per hand; writes the model
//   freehoi_contact_bench pv DIR REPS        penetration volume at 1 mm, bunny + hand pressed
//                                            1 cm in; writes DIR/{hand,bunny}.{f64,i32} for
//                                            tests/python/pv_reference.py
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "components/catalog.hpp"
#include "engine/scheduler.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"

using namespace freehoi;
using Clock = std::chrono::steady_clock;

namespace {

// The bunny (3000 points, scaled to 0.15 m) with the built-in right hand pressed 3 mm into it.
void scene(PointsXd& object, PointsXd& hand, ObjectPoints* points = nullptr) {
  const ObjectMesh bunny = load_mesh_file("data/open/meshes/bunny.obj", {});
  ObjectPoints p = sample_surface_points(bunny, 3000, 11);
  const float s =
      0.15f / (p.points.colwise().maxCoeff() - p.points.colwise().minCoeff()).maxCoeff();
  p.scale_m = s;
  p.centre_m.setZero();
  object = p.points.cast<double>() * s;
  hand = load_mesh_file("data/open/hand/right.glb", {}).vertices.cast<double>();
  Eigen::Index top, low;
  object.col(1).maxCoeff(&top);
  hand.col(1).minCoeff(&low);
  hand.rowwise() += object.row(top) - hand.row(low) + Eigen::RowVector3d(0, -0.003, 0);
  if (points) *points = p;
}

}  // namespace

void write_mesh(const std::string& stem, const ObjectMesh& m) {
  const PointsXd v = m.vertices.cast<double>();
  std::ofstream(stem + ".f64", std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), v.size() * 8);
  std::ofstream(stem + ".i32", std::ios::binary)
      .write(reinterpret_cast<const char*>(m.faces.data()), m.faces.size() * 4);
}

int pv_bench(const std::string& dir, int reps) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  ObjectMesh bunny = seal_mesh(load_mesh_file("data/open/meshes/bunny.obj", {}));
  const Eigen::RowVector3f lo = bunny.vertices.colwise().minCoeff();
  const float extent = (bunny.vertices.colwise().maxCoeff() - lo).maxCoeff();
  bunny.vertices = ((bunny.vertices.rowwise() - lo) * (0.15f / extent)).eval();
  ObjectMesh hand = seal_mesh(load_mesh_file("data/open/hand/right.glb", {}));
  Eigen::Index top, low;
  bunny.vertices.col(1).maxCoeff(&top);
  hand.vertices.col(1).minCoeff(&low);
  hand.vertices.rowwise() +=
      bunny.vertices.row(top) - hand.vertices.row(low) + Eigen::RowVector3f(0, -0.01f, 0);
  write_mesh(dir + "/hand", hand);
  write_mesh(dir + "/bunny", bunny);
  std::vector<double> ms;
  double pv = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    pv = penetration_volume_cm3(hand, bunny);
    ms.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e3);
  }
  std::sort(ms.begin(), ms.end());
  std::printf("{\"bench\":\"pv\",\"pv_cm3\":%f,\"median_ms\":%f}\n", pv, ms[ms.size() / 2]);
  return 0;
}

// Hand forward with shape and pose blend shapes: the built-in hand given random pose blend
// shapes (so both sides evaluate all of MANO's equations), saved to `model_out` for numpy.
int hand_bench(int batch, int reps, const std::string& model_out) {
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  HandModel h = load_webxr_hand("data/open/hand/right.glb");
  std::mt19937 rng(0);
  std::normal_distribution<double> n(0.0, 1e-3);
  h.pose_dirs.resize(3 * h.num_vertices(), HandModel::kPoseFeatures);
  for (Eigen::Index i = 0; i < h.pose_dirs.size(); ++i) h.pose_dirs.data()[i] = n(rng);
  if (!model_out.empty()) save_hand_model(h, model_out);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::normal_distribution<double> shape(0.0, 1.0);
  std::vector<std::array<double, 61>> params(static_cast<std::size_t>(batch));
  for (auto& p : params)
    for (int i = 0; i < 61; ++i)
      p[static_cast<std::size_t>(i)] = i < 10 ? shape(rng) : u(rng) * (i >= 58 ? 0.2 : 1.0);
  std::vector<double> vertices(static_cast<std::size_t>(3 * h.num_vertices() * batch)),
      keypoints(static_cast<std::size_t>(63 * batch));
  std::vector<double> us;
  double sink = 0;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    pose_hands_d(h, params.size(), params[0].data(), vertices.data(), keypoints.data());
    sink += vertices[0];
    us.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e6 / batch);
  }
  std::sort(us.begin(), us.end());
  std::printf("{\"bench\":\"hand\",\"us_per_hand\":%f,\"vertices\":%lld,\"sink\":%g}\n",
              us[us.size() / 2], static_cast<long long>(h.v_template.rows()), sink);
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const std::string cmd = argv[1];
  if (cmd == "hand")
    return hand_bench(std::stoi(argv[2]), argc > 3 ? std::stoi(argv[3]) : 5,
                      argc > 4 ? argv[4] : "");
  if (cmd == "pv") return pv_bench(argv[2], argc > 3 ? std::stoi(argv[3]) : 20);
  PointsXd object, hand;
  ObjectPoints points;
  scene(object, hand, &points);
  if (cmd == "scene") {
    const std::string dir = argv[2];
    std::ofstream(dir + "/o.f64", std::ios::binary)
        .write(reinterpret_cast<const char*>(object.data()), object.size() * 8);
    std::ofstream(dir + "/h.f64", std::ios::binary)
        .write(reinterpret_cast<const char*>(hand.data()), hand.size() * 8);
    return 0;
  }
  if (cmd == "single") {
    const int reps = argc > 3 ? std::stoi(argv[3]) : 50;
    std::vector<double> ms;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = Clock::now();
      const auto res = compute_contact_maps(object, hand);
      ms.push_back(std::chrono::duration<double>(Clock::now() - t0).count() * 1e3);
      if (res.object.empty()) return 1;
    }
    std::sort(ms.begin(), ms.end());
    std::printf("{\"bench\":\"contact-single\",\"median_ms\":%f}\n", ms[ms.size() / 2]);
    return 0;
  }
  if (cmd == "batch") {
    const int n = std::stoi(argv[2]);
    const int threads = argc > 3 ? std::stoi(argv[3]) : 2;
    Registry reg;
    HandVertices hv;
    hv.vertices = hand.cast<float>();
    for (int i = 0; i < n; ++i) {
      const EntityId e = reg.create();
      reg.emplace(e, points);
      HandVertices moved = hv;
      moved.vertices.col(0).array() += 0.0005f * static_cast<float>(i % 20);
      reg.emplace(e, std::move(moved));
    }
    Scheduler s;
    s.add(make_contact_map_system());
    RunOptions o;
    o.threads = threads;
    o.record_provenance = false;
    const auto t0 = Clock::now();
    const RunStats st = s.run_batch(reg, o);
    const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf(
        "{\"bench\":\"contact-batch\",\"samples\":%d,\"threads\":%d,\"seconds\":%f,\"failed\":%zu}"
        "\n",
        n, threads, sec, st.failed);
    return 0;
  }
  return 2;
}
