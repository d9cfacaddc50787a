#include "product_util.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <type_traits>

#include "components/catalog.hpp"
#include "components/reconstruction_quality.hpp"
#include "graphs/construct.hpp"
#include "graphs/import_meshes.hpp"
#include "systems/hand/hand_forward.hpp"

namespace freehoi::test {

void fill_every_component(EntityRecord& e, std::uint64_t seed) {
  const float s = static_cast<float>(seed % 1000) * 0.001f;
  const int n = static_cast<int>(seed % 7);  // 0 .. 6 rows, so some rows are empty
  e.emplace(SourceFile{"key/" + std::to_string(seed), "/data/" + std::to_string(seed) + ".obj",
                       seed % 2 ? "bottle" : "bunny"});
  ClipMeta clip;
  clip.video_id = std::to_string(100000 + seed);
  clip.template_label = "Pushing [something] from left to right";
  clip.label = "Pushing a cup \xc3\xa9 from left to right";  // UTF-8
  clip.action_group = seed % 3 ? "push" : "grasp";
  clip.object_noun = seed % 2 ? "bottle" : "cup";
  clip.num_frames = static_cast<std::int32_t>(40 + seed);
  clip.fps = 12.f;
  e.emplace(clip);
  FramePair fp;
  fp.ref_frame = 1;
  fp.hoi_frame = static_cast<std::int32_t>(5 + seed % 9);
  fp.ref_png.assign(static_cast<std::size_t>(n * 3), static_cast<std::uint8_t>(seed));
  fp.hoi_png = {1, 2, 3};
  fp.affine_hoi << 1, s, 2, -s, 1, 3;
  for (int i = 0; i < n; ++i) {
    fp.candidate_frames.push_back(i);
    fp.angle_deg.push_back(i * 0.5f + s);
    fp.iou.push_back(1.f - i * 0.1f);
  }
  e.emplace(fp);
  Masks masks;
  masks.ref_object_png = {137, 80, 78, 71};
  masks.inpaint_png.assign(static_cast<std::size_t>(n), 255);
  e.emplace(masks);
  ObjectMesh mesh;
  mesh.vertices.resize(n + 3, 3);
  for (int r = 0; r < n + 3; ++r) mesh.vertices.row(r) << r * 0.01f + s, -r * 0.02f, 0.5f;
  mesh.faces.resize(n + 1, 3);
  for (int r = 0; r < n + 1; ++r) mesh.faces.row(r) << r, r + 1, r + 2;
  if (seed % 2) mesh.colors.setConstant(n + 3, 3, static_cast<std::uint8_t>(seed));
  e.emplace(mesh);
  ObjectPoints pts;
  pts.points.setConstant(n, 3, s);
  pts.normals.setConstant(n, 3, -s);
  pts.scale_m = 0.1f + s;
  pts.centre_m << s, 2 * s, 3 * s;
  e.emplace(pts);
  Camera cam;
  cam.K << 500, 0, 160, 0, 500 + s, 120, 0, 0, 1;
  cam.t << 0, 0, 0.5f + s;
  cam.image_size = {320, 240};
  e.emplace(cam);
  ManoParams mano;
  for (int i = 0; i < 10; ++i) mano.beta[i] = i * 0.1f + s;
  for (int i = 0; i < 45; ++i) mano.hand_pose[i] = -i * 0.01f;
  mano.global_rot = {0.1f, s, 0.3f};
  mano.transl = {s, 0.f, 0.4f};
  mano.side = static_cast<std::uint8_t>(seed % 2);
  e.emplace(mano);
  HandVertices hv;
  hv.vertices.setConstant(2 * n, 3, 0.25f + s);
  hv.model = "builtin-webxr-right";
  e.emplace(hv);
  Joints21 j21;
  for (int r = 0; r < 21; ++r) j21.joints.row(r) << r * 0.001f, s, -r * 0.002f;
  e.emplace(j21);
  ContactMaps cm;
  cm.object.assign(static_cast<std::size_t>(n), 1);
  cm.hand.assign(static_cast<std::size_t>(2 * n), 0);
  e.emplace(cm);
  PartContacts pc;
  pc.parts[seed % 17] = 1;
  pc.label7 = static_cast<std::uint8_t>(seed % 128);
  e.emplace(pc);
  Captions cap;
  cap.ssc = "Pushing cup from left to right";
  cap.dsc_obj_category = "cup";
  cap.dsc_general = "A hand pushes a cup.";
  cap.dsc_physical = "";
  for (int i = 0; i < n; ++i) cap.dsc_hand_contact.push_back(i % 2 ? "index pad" : "");
  cap.dsc_obj_contact = "side";
  e.emplace(cap);
  TextFeatures tf;
  tf.encoder = "builtin-hash-bow";
  tf.source = "dsc";
  tf.dim = 4;
  tf.values = {s, 1, 2, 3};
  e.emplace(tf);
  e.emplace(Split{static_cast<std::uint8_t>(seed % 4)});
  {  // every ReconstructionQuality field a distinct value of its type
    ReconstructionQuality rq;
    int k = 0;
    auto fill = [&](const char*, auto& field, const char*) {
      using T = std::decay_t<decltype(field)>;
      ++k;
      if constexpr (std::is_same_v<T, double>)
        field = k * 0.25 + s;
      else if constexpr (std::is_same_v<T, std::uint8_t>)
        field = static_cast<std::uint8_t>((seed + k) % 2);
      else
        field = static_cast<T>(k + static_cast<int>(seed % 5));
    };
    ReconstructionQuality::visit(rq, fill);
    e.emplace(rq);
  }
  Quality q;
  q.set("surface_area_m2", 0.01 * static_cast<double>(seed));
  e.emplace(q);
  if (seed % 5 == 0)
    e.emplace(Failure{"sample_points", "ObjectPoints", "bad " + std::to_string(seed), "", "{}"});
  Provenance p;
  p.systems = {"import_mesh", "sample_points"};
  p.versions = {"1", "1"};
  p.params_hash = {seed, ~seed};
  p.params = {"{}", "{\"n\":3}"};
  p.time_unix_s = 1700000000 + static_cast<std::int64_t>(seed);
  e.emplace(p);
}

ObjectMesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  ObjectMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.vertices.row(i) << ((i & 1) ? hi.x() : lo.x()), ((i & 2) ? hi.y() : lo.y()),
        ((i & 4) ? hi.z() : lo.z());
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4,
      6, 1, 3, 5, 3, 7, 5;
  return m;
}

ObjectMesh sphere_mesh(double radius, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [&](std::array<double, 3> p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{p[0] / n, p[1] / n, p[2] / n};
  };
  for (auto& p : v) p = normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(
          normalize({(v[a][0] + v[b][0]) / 2, (v[a][1] + v[b][1]) / 2, (v[a][2] + v[b][2]) / 2}));
      return mid[key] = static_cast<int>(v.size() - 1);
    };
    std::vector<std::array<int, 3>> next;
    for (auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  ObjectMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k)
      m.vertices(static_cast<Eigen::Index>(i), k) = static_cast<float>(v[i][k] * radius);
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int k = 0; k < 3; ++k) m.faces(static_cast<Eigen::Index>(i), k) = f[i][k];
  return m;
}

void write_sphere_obj(const std::string& path, double radius, int levels) {
  const ObjectMesh m = sphere_mesh(radius, levels);
  std::ofstream out(path);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    out << "v " << m.vertices(i, 0) << " " << m.vertices(i, 1) << " " << m.vertices(i, 2) << "\n";
  for (Eigen::Index i = 0; i < m.faces.rows(); ++i)
    out << "f " << m.faces(i, 0) + 1 << " " << m.faces(i, 1) + 1 << " " << m.faces(i, 2) + 1
        << "\n";
}

std::size_t import_ball_store(const TempDir& dir, double radius_m, int levels, int points) {
  std::filesystem::create_directories(dir / "meshes");
  write_sphere_obj(dir / "meshes/ball.obj", radius_m, levels);
  ImportMeshesOptions imp;
  imp.input_dir = dir / "meshes";
  imp.store_dir = dir / "objects";
  imp.run.progress = false;
  imp.sample.num_points = points;
  return import_meshes(imp).failed;
}

std::size_t construct_synthetic_clips(const TempDir& dir, SyntheticDatasetOptions& syn) {
  syn.out_dir = dir / "clips";
  write_synthetic_dataset(syn);
  ConstructOptions con;
  con.input_dir = syn.out_dir;
  con.store_dir = dir / "con";
  con.masks = "files";
  con.run.progress = false;
  return construct(con).paired;
}

double joint_angle_deg(const ManoParams& a, const ManoParams& b) {
  // The hand model's own axis-angle conversion (float -> double first).
  auto rotation = [](const ManoParams& p, int j) {
    const std::array<double, 3> w{p.hand_pose[static_cast<std::size_t>(3 * j)],
                                  p.hand_pose[static_cast<std::size_t>(3 * j + 1)],
                                  p.hand_pose[static_cast<std::size_t>(3 * j + 2)]};
    return hand_detail::rodrigues(w.data());
  };
  double sum = 0;
  for (int j = 0; j < 15; ++j)
    sum += Eigen::AngleAxisd(rotation(a, j).transpose() * rotation(b, j)).angle();
  return sum / 15 * 180 / M_PI;
}

}  // namespace freehoi::test
