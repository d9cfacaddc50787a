// PCL's normal estimation and PCD files, against an independent numpy/scipy reading.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "systems/mesh/pcd_file.hpp"
#include "systems/mesh/point_normals.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

// A curved patch (metres) in front of the camera: z = 0.5 + 2 x^2 + y^2, jittered grid.
PointsXd patch() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.0004, 0.0004);
  PointsXd p(30 * 30, 3);
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      const double x = -0.06 + 0.004 * i + jitter(rng), y = -0.06 + 0.004 * j + jitter(rng);
      p.row(i * 30 + j) << x, y, 0.5 + 2 * x * x + y * y;
    }
  return p;
}

TEST(PointCloudFiles, NormalsFaceTheViewpointAndMatchTheSurface) {
  const PointsXd p = patch();
  const PointsXd n = estimate_normals(p, Eigen::Vector3d::Zero(), 12);
  ASSERT_EQ(n.rows(), p.rows());
  double worst = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    // The surface's normal, closed form: (-4x, -2y, 1) normalized, turned toward the camera.
    const Eigen::Vector3d truth = -Eigen::Vector3d(-4 * p(i, 0), -2 * p(i, 1), 1).normalized();
    EXPECT_GE(n.row(i).dot(-p.row(i)), 0.0) << i;
    worst = std::max(worst, std::acos(std::min(1.0, n.row(i).dot(truth))));
  }
  EXPECT_LT(worst * 180 / M_PI, 5.0);
  EXPECT_THROW(estimate_normals(p, Eigen::Vector3d::Zero(), 2), std::invalid_argument);
}

TEST(PointCloudFiles, PcdWrittenByPclReadsTheSameInNumpy) {
  test::TempDir dir;
  const PointsXd p = patch();
  PointCloudData c;
  c.points = p.cast<float>();
  c.normals = estimate_normals(p, Eigen::Vector3d::Zero(), 12).cast<float>();
  const std::string path = dir / "patch.pcd";
  write_pcd(path, c);
  const PointCloudData back = read_pcd(path);
  EXPECT_EQ(back.points, c.points);
  EXPECT_EQ(back.normals, c.normals);
  std::string out;
  ASSERT_EQ(test::run_python("point_cloud_reference.py", path + " 12 0 0 0", &out), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["points"], p.rows());
  EXPECT_NEAR(j["sum"].get<double>(), c.points.cast<double>().sum(), 1e-6);
  EXPECT_LT(j["max_angle_deg"].get<double>(), 0.5);  // PCL's normals are scipy's
  // A body cut short (a copy interrupted) is an error naming the file, not a crash.
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  EXPECT_THROW(read_pcd(path), std::runtime_error);
  // Without normals: x y z only.
  write_pcd(dir / "xyz.pcd", {c.points, {}});
  EXPECT_EQ(read_pcd(dir / "xyz.pcd").normals.size(), 0);
}

TEST(PointCloudFiles, ReadsPclAsciiFilesAndNamesBadOnes) {
  test::TempDir dir;
  // A file as PCL's tools write it (format 0.7, ascii).
  std::ofstream(dir / "ascii.pcd") << "# .PCD v0.7 - Point Cloud Data file format\n"
                                      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                      "POINTS 3\nDATA ascii\n0.1 0.2 0.3\n1 2 3\n-1 0.5 2.25\n";
  const PointCloudData a = read_pcd(dir / "ascii.pcd");
  ASSERT_EQ(a.points.rows(), 3);
  EXPECT_FLOAT_EQ(a.points(2, 2), 2.25f);
  std::ofstream(dir / "bad.pcd") << "not a point cloud\n";
  try {
    read_pcd(dir / "bad.pcd");
    FAIL() << "a bad file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.pcd"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_pcd(dir / "missing/x.pcd", a), std::runtime_error);
  PointCloudData mismatched{a.points, PointsXf::Zero(2, 3)};
  EXPECT_THROW(write_pcd(dir / "m.pcd", mismatched), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
