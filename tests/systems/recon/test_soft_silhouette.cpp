// The differentiable silhouette terms against an independent numpy computation
// (tests/python/soft_silhouette_reference.py), and their gradients against central differences.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "systems/recon/soft_silhouette.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

struct SilhouetteScene {
  Points2d u, a, b;
  cv::Mat mask = cv::Mat::zeros(40, 50, CV_8U);
  cv::Rect window{5, 3, 36, 30};
  SplatSettings s{1.3, 0.9};
  SilhouetteScene() {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> x(12, 34), y(9, 28);
    u.resize(120, 2);
    for (Eigen::Index k = 0; k < u.rows(); ++k) u(k, 0) = x(rng), u(k, 1) = y(rng);
    cv::ellipse(mask, {24, 18}, {11, 8}, 20, 0, 360, 255, -1);
    a = u.topRows(40);
    b.resize(35, 2);
    for (Eigen::Index k = 0; k < b.rows(); ++k) b(k, 0) = x(rng) + 3, b(k, 1) = y(rng) - 2;
  }
};

template <class F>
double worst_gradient_error(F f, Points2d x, const Points2d& grad, double h, double* largest) {
  double worst = 0;
  *largest = 0;
  for (Eigen::Index k = 0; k < x.rows(); k += 7)
    for (int c = 0; c < 2; ++c) {
      const double x0 = x(k, c);
      x(k, c) = x0 + h;
      const double up = f(x);
      x(k, c) = x0 - h;
      const double down = f(x);
      x(k, c) = x0;
      worst = std::max(worst, std::abs((up - down) / (2 * h) - grad(k, c)));
      *largest = std::max(*largest, std::abs(grad(k, c)));
    }
  return worst;
}

TEST(SoftSilhouette, ValuesMatchNumpy) {
  const SilhouetteScene sc;
  nlohmann::json in;
  for (Eigen::Index k = 0; k < sc.u.rows(); ++k) in["u"].push_back({sc.u(k, 0), sc.u(k, 1)});
  for (Eigen::Index k = 0; k < sc.a.rows(); ++k) in["a"].push_back({sc.a(k, 0), sc.a(k, 1)});
  for (Eigen::Index k = 0; k < sc.b.rows(); ++k) in["b"].push_back({sc.b(k, 0), sc.b(k, 1)});
  for (int y = 0; y < sc.mask.rows; ++y) {
    nlohmann::json row = nlohmann::json::array();
    for (int x = 0; x < sc.mask.cols; ++x) row.push_back(sc.mask.at<std::uint8_t>(y, x) ? 1 : 0);
    in["mask"].push_back(row);
  }
  in["window"] = {sc.window.x, sc.window.y, sc.window.width, sc.window.height};
  in["sigma"] = sc.s.sigma_px;
  in["opacity"] = sc.s.opacity;
  in["epsilon"] = 4.0;
  in["iterations"] = 200;
  test::TempDir dir;
  std::ofstream(dir / "in.json") << in.dump();
  std::string out;
  ASSERT_EQ(test::run_python("soft_silhouette_reference.py", dir / "in.json", &out), 0) << out;
  const auto ref = nlohmann::json::parse(out);
  const double iou = soft_iou_loss(sc.u, sc.mask, sc.window, sc.s, nullptr);
  EXPECT_NEAR(iou, ref["soft_iou_loss"].get<double>(), 1e-9);
  EXPECT_GT(iou, 0.05);
  EXPECT_LT(iou, 0.95);
  EXPECT_NEAR(sinkhorn_loss(sc.a, sc.b, 4.0, 200, nullptr), ref["sinkhorn"].get<double>(), 1e-7);
}

TEST(SoftSilhouette, GradientsMatchFiniteDifferences) {
  const SilhouetteScene sc;
  Points2d g;
  double largest = 0;
  soft_iou_loss(sc.u, sc.mask, sc.window, sc.s, &g);
  const double e1 = worst_gradient_error(
      [&](const Points2d& x) { return soft_iou_loss(x, sc.mask, sc.window, sc.s, nullptr); }, sc.u,
      g, 1e-5, &largest);
  EXPECT_LT(e1, 1e-7 + 1e-4 * largest) << "largest " << largest;
  EXPECT_GT(largest, 1e-5);
  // Sinkhorn: converged (many iterations), where the envelope theorem makes the gradient exact.
  sinkhorn_loss(sc.a, sc.b, 4.0, 600, &g);
  const double e2 = worst_gradient_error(
      [&](const Points2d& x) { return sinkhorn_loss(x, sc.b, 4.0, 600, nullptr); }, sc.a, g, 1e-4,
      &largest);
  EXPECT_LT(e2, 1e-5 + 1e-3 * largest) << "largest " << largest;
  edge_loss(sc.u * 1.8, 50, 40, 2, &g);
  const double e3 =
      worst_gradient_error([&](const Points2d& x) { return edge_loss(x, 50, 40, 2, nullptr); },
                           sc.u * 1.8, g, 1e-6, &largest);
  EXPECT_LT(e3, 1e-6);
  EXPECT_GT(largest, 0);
}

TEST(SoftSilhouette, DenseSplatsFillTheOutline) {
  // Points on a grid of 1 px inside a disc: the soft silhouette is ~1 inside, ~0 outside.
  std::vector<Eigen::RowVector2d> pts;
  for (int y = -10; y <= 10; ++y)
    for (int x = -10; x <= 10; ++x)
      if (x * x + y * y <= 100) pts.push_back({20.0 + x, 20.0 + y});
  Points2d u(static_cast<Eigen::Index>(pts.size()), 2);
  for (std::size_t i = 0; i < pts.size(); ++i) u.row(static_cast<Eigen::Index>(i)) = pts[i];
  const cv::Mat S = soft_silhouette(u, {0, 0, 40, 40}, {1.0, 0.9});
  EXPECT_GT(S.at<double>(20, 20), 0.99);
  EXPECT_GT(S.at<double>(20, 29), 0.9);
  EXPECT_LT(S.at<double>(20, 35), 0.01);
  EXPECT_LT(S.at<double>(2, 2), 1e-9);
}

}  // namespace
}  // namespace freehoi
