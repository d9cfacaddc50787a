#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "product_util.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/solid_grid.hpp"

namespace freehoi {
namespace {

TEST(Metrics, TwoCubesOverlapByAKnownVolume) {
  const ObjectMesh a = test::box_mesh({0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const ObjectMesh b = test::box_mesh({0.01f, 0, 0}, {0.03f, 0.02f, 0.02f});
  EXPECT_NEAR(enclosed_volume_m3(a), 8e-6, 1e-12);
  // Overlap 1 x 2 x 2 cm = 4 cm^3; at 1 mm every cell centre is strictly inside or outside.
  EXPECT_NEAR(penetration_volume_cm3(a, b), 4.0, 1e-9);
  EXPECT_NEAR(penetration_volume_cm3(a, b, 2e-3), 4.0, 1e-9);
  EXPECT_NEAR(penetration_volume_cm3(a, a), 8.0, 1e-9);
  const ObjectMesh far = test::box_mesh({0.05f, 0, 0}, {0.06f, 0.02f, 0.02f});
  EXPECT_EQ(penetration_volume_cm3(a, far), 0.0);
}

TEST(Metrics, SpherePushedIntoAPlaneByAKnownDepth) {
  test::TempDir dir;
  test::write_sphere_obj(dir / "s.obj", 0.01, 3);
  ObjectMesh sphere = load_mesh_file(dir / "s.obj", {});
  const ObjectMesh slab = test::box_mesh({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.0f});
  for (double depth : {0.003, 0.0055}) {
    ObjectMesh s = sphere;
    s.vertices.col(2).array() += static_cast<float>(0.01 - depth);
    // The slab's top is z = 0 and much wider than the sphere: a vertex at z < 0 is |z| deep.
    const double expected_cm = -s.vertices.col(2).minCoeff() * 100.0;
    EXPECT_NEAR(penetration_depth_cm(s.vertices, slab), expected_cm, 1e-6);
    EXPECT_NEAR(expected_cm, depth * 100, 0.02);  // the level-3 sphere's lowest vertex
    EXPECT_TRUE(in_contact(s.vertices, slab));
  }
  ObjectMesh above = sphere;
  above.vertices.col(2).array() += 0.01f + 0.003f;  // 3 mm gap: GraspTTA contact (< 5 mm)
  EXPECT_EQ(penetration_depth_cm(above.vertices, slab), 0.0);
  EXPECT_TRUE(in_contact(above.vertices, slab));
  above.vertices.col(2).array() += 0.01f;  // 13 mm gap
  EXPECT_FALSE(in_contact(above.vertices, slab));
}

TEST(Metrics, SealClosesAnOpenBox) {
  ObjectMesh open = test::box_mesh({0, 0, 0}, {0.02f, 0.02f, 0.02f});
  open.faces.conservativeResize(10, 3);  // drop the x = max side (two triangles)
  std::size_t loops = 0;
  const ObjectMesh sealed = seal_mesh(open, &loops);
  EXPECT_EQ(loops, 1u);
  EXPECT_EQ(sealed.faces.rows(), 10 + 4);  // a fan of four around the opening's centroid
  EXPECT_NEAR(enclosed_volume_m3(sealed), 8e-6, 1e-12);
  EXPECT_NEAR(penetration_volume_cm3(sealed, sealed), 8.0, 1e-9);
  std::size_t again = 1;
  seal_mesh(sealed, &again);
  EXPECT_EQ(again, 0u);
}

TEST(Metrics, MpvpeInMillimetres) {
  PointsXf a(50, 3);
  a.setRandom();
  a *= 0.05f;
  EXPECT_DOUBLE_EQ(mpvpe_mm(a, a), 0.0);
  PointsXf b = a;
  b.col(0).array() += 0.003f;
  b.col(1).array() += 0.004f;
  EXPECT_NEAR(mpvpe_mm(a, b), 5.0, 1e-3);
  EXPECT_THROW(mpvpe_mm(a, PointsXf(3, 3)), std::invalid_argument);
}

TEST(Metrics, PointTriangleDistanceRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_DOUBLE_EQ(point_triangle_distance({0.2, 0.2, 0.5}, a, b, c), 0.5);         // face
  EXPECT_DOUBLE_EQ(point_triangle_distance({-1, -1, 0}, a, b, c), std::sqrt(2.0));  // vertex a
  EXPECT_DOUBLE_EQ(point_triangle_distance({0.5, -2, 0}, a, b, c), 2.0);            // edge ab
  EXPECT_NEAR(point_triangle_distance({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);  // edge bc
}

TEST(Metrics, SealedBuiltInHandIsClosedAndItsVoxelVolumeMatchesItsVolume) {
  const std::string path = test::source_dir() + "/data/open/hand/right.glb";
  ASSERT_TRUE(std::filesystem::exists(path)) << "run scripts/fetch-data";
  // The WebXR hand is closed at the wrist already once its UV-seam duplicates are welded.
  std::size_t loops = 0;
  const ObjectMesh hand = seal_mesh(load_mesh_file(path, {}), &loops);
  EXPECT_EQ(loops, 0u);
  const double v_cm3 = enclosed_volume_m3(hand) * 1e6;
  EXPECT_GT(v_cm3, 100.0);  // an adult hand is a few hundred cm^3
  EXPECT_LT(v_cm3, 800.0);
  EXPECT_NEAR(penetration_volume_cm3(hand, hand), v_cm3, 0.03 * v_cm3);
}

TEST(Metrics, PartScoresClosedForms) {
  const std::vector<std::uint8_t> p = {1, 1, 0, 0, 1}, g = {1, 0, 1, 0, 1};
  EXPECT_DOUBLE_EQ(part_scores(p, g).iou, 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(part_scores(p, g).f1, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(part_scores(p, p).iou, 1.0);
  EXPECT_DOUBLE_EQ(part_scores({0, 0}, {0, 0}).f1, 1.0);
  EXPECT_DOUBLE_EQ(part_scores({1, 0}, {0, 1}).iou, 0.0);
  EXPECT_THROW(part_scores({1}, {1, 0}), std::invalid_argument);
}

TEST(Metrics, FrechetDistanceMatchesScipySqrtm) {
  test::TempDir dir;
  for (int d : {4, 16}) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(300, d), b = Eigen::MatrixXd::Random(250, d);
    b = (b * 1.5).eval();
    b.col(0).array() += 0.7;
    a.col(1) += 0.5 * a.col(0);  // correlated features
    for (auto& [name, m] : {std::pair<std::string, Eigen::MatrixXd*>{"a", &a}, {"b", &b}}) {
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> r = *m;
      std::ofstream(dir / (name + ".f64"), std::ios::binary)
          .write(reinterpret_cast<const char*>(r.data()),
                 static_cast<std::streamsize>(r.size() * 8));
    }
    std::string out;
    ASSERT_EQ(
        test::run_python("fid_reference.py",
                         (dir / "a.f64") + " " + (dir / "b.f64") + " " + std::to_string(d), &out),
        0)
        << out;
    const double ref = std::stod(out);
    EXPECT_NEAR(frechet_distance(a, b), ref, 1e-8 * std::max(1.0, std::abs(ref))) << "d = " << d;
  }
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(100, 8);
  EXPECT_NEAR(frechet_distance(x, x), 0.0, 1e-9);  // identical inputs give zero
}

// The bunny (holes sealed, 0.15 m) with the WebXR hand pressed `depth_m` into its top.
void bunny_and_hand_meshes(double depth_m, ObjectMesh& bunny, ObjectMesh& hand) {
  const std::string data = test::source_dir() + "/data/open/";
  bunny = seal_mesh(load_mesh_file(data + "meshes/bunny.obj", {}));
  const Eigen::RowVector3f lo = bunny.vertices.colwise().minCoeff();
  const float extent = (bunny.vertices.colwise().maxCoeff() - lo).maxCoeff();
  bunny.vertices = ((bunny.vertices.rowwise() - lo) * (0.15f / extent)).eval();
  hand = seal_mesh(load_mesh_file(data + "hand/right.glb", {}));
  Eigen::Index top, low;
  bunny.vertices.col(1).maxCoeff(&top);
  hand.vertices.col(1).minCoeff(&low);
  const Eigen::RowVector3f shift = bunny.vertices.row(top) - hand.vertices.row(low) +
                                   Eigen::RowVector3f(0, -static_cast<float>(depth_m), 0);
  hand.vertices.rowwise() += shift;
}

void write_mesh(const std::string& stem, const ObjectMesh& m) {
  const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> v = m.vertices.cast<double>();
  std::ofstream(stem + ".f64", std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 8));
  std::ofstream(stem + ".i32", std::ios::binary)
      .write(reinterpret_cast<const char*>(m.faces.data()),
             static_cast<std::streamsize>(m.faces.size() * 4));
}

TEST(Metrics, PenetrationVolumeMatchesNumpyOnTheBunny) {
  ObjectMesh bunny, hand;
  bunny_and_hand_meshes(0.01, bunny, hand);
  const double pv = penetration_volume_cm3(hand, bunny);
  test::TempDir dir;
  write_mesh(dir / "hand", hand);
  write_mesh(dir / "bunny", bunny);
  std::string out;
  ASSERT_EQ(test::run_python("pv_reference.py",
                             (dir / "hand.f64") + " " + (dir / "hand.i32") + " " +
                                 (dir / "bunny.f64") + " " + (dir / "bunny.i32") + " 0.001",
                             &out),
            0)
      << out;
  const double ref = nlohmann::json::parse(out)["pv_cm3"].get<double>();
  EXPECT_GT(pv, 0.1);  // pressed 1 cm in: a real overlap
  EXPECT_NEAR(pv, ref, 1e-9) << "numpy says " << ref;
  std::printf("PV bunny + hand pressed 10 mm: %.3f cm^3 (numpy %.3f)\n", pv, ref);
}

}  // namespace
}  // namespace freehoi
