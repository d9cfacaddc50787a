#include "systems/synth/input_profile.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace freehoi {

InputProfile input_profile(const std::string& name) {
  InputProfile p;
  p.name = name;
  if (name == "oracle") return p;  // the defaults are the oracle's: no error anywhere
  if (name != "realistic")
    throw std::invalid_argument("input profile '" + name + "': oracle or realistic");
  p.mesh_smoothing = 4;
  p.mesh_scale_sd = 0.05;
  p.mesh_back_error = 0.3;
  p.mesh_colours_from_frame = true;
  p.hamer_crop_focal = true;
  p.hamer_prior_betas = true;
  p.hamer_orient_deg = 8;
  p.hamer_depth_sd = 0.08;
  p.hidden_keypoint_px = 8;
  p.depth = "none";
  p.depth_smooth_error = 0.05;
  p.depth_edge_px = 3;
  p.mask_boundary_px = 2;
  p.mask_hole_rate = 0.1;
  p.mask_bleed_rate = 0.15;
  p.mask_bleed_px = 4;
  p.blur_px = 0.8;
  p.noise_level = 3;
  p.exposure_sd = 0.1;
  return p;
}

namespace {

// A smooth random field in [-1, 1] the size of `size`: Gaussian noise on a grid `cell` pixels
// apart, interpolated (bicubic) and normalised by its largest magnitude.
cv::Mat smooth_field(cv::Size size, int cell, std::mt19937_64& rng) {
  std::normal_distribution<float> n(0, 1);
  cv::Mat coarse(size.height / cell + 2, size.width / cell + 2, CV_32F);
  for (int r = 0; r < coarse.rows; ++r)
    for (int c = 0; c < coarse.cols; ++c) coarse.at<float>(r, c) = n(rng);
  cv::Mat f;
  cv::resize(coarse, f, size, 0, 0, cv::INTER_CUBIC);
  double lo = 0, hi = 0;
  cv::minMaxLoc(f, &lo, &hi);
  const double m = std::max(std::abs(lo), std::abs(hi));
  if (m > 0) f /= m;
  return f;
}

// Taubin smoothing (lambda, then mu, a pass): smooths without the shrinking of plain Laplacian
// smoothing. Uniform weights over each vertex's edge neighbours.
void taubin(PointsXf& v, const FacesXi& f, int passes) {
  std::vector<std::vector<int>> nb(static_cast<std::size_t>(v.rows()));
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const int a = f(i, k), b = f(i, (k + 1) % 3);
      nb[static_cast<std::size_t>(a)].push_back(b);
      nb[static_cast<std::size_t>(b)].push_back(a);
    }
  auto step = [&](float w) {
    PointsXf next = v;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const auto& n = nb[static_cast<std::size_t>(i)];
      if (n.empty()) continue;
      Eigen::RowVector3f mean = Eigen::RowVector3f::Zero();
      for (int j : n) mean += v.row(j);
      mean /= static_cast<float>(n.size());
      next.row(i) += w * (mean - v.row(i));
    }
    v = next;
  };
  for (int p = 0; p < passes; ++p) step(0.5f), step(-0.53f);
}

}  // namespace

ObjectMesh image_to_3d_mesh(const ObjectMesh& rest, const cv::Mat& frame, const cv::Mat& depth,
                            const PinholeCamera& camera, const InputProfile& p,
                            std::mt19937_64& rng) {
  ObjectMesh out = rest;
  if (p.mesh_smoothing > 0) taubin(out.vertices, out.faces, p.mesh_smoothing);
  const Eigen::RowVector3f lo = rest.vertices.colwise().minCoeff(),
                           hi = rest.vertices.colwise().maxCoeff();
  const Eigen::RowVector3f centre = 0.5f * (lo + hi);
  // The unseen side: its depth along the view axis (centre -> eye) made up.
  const Eigen::Vector3d eye = -camera.R.transpose() * camera.t;
  const Eigen::RowVector3f view =
      (eye - centre.cast<double>().transpose()).normalized().cast<float>().transpose();
  if (p.mesh_back_error > 0) {
    std::uniform_real_distribution<float> u(static_cast<float>(1 - p.mesh_back_error),
                                            static_cast<float>(1 + p.mesh_back_error));
    const float k = u(rng);
    for (Eigen::Index i = 0; i < out.vertices.rows(); ++i) {
      const float along = (out.vertices.row(i) - centre).dot(view);
      if (along < 0) out.vertices.row(i) += (k - 1) * along * view;
    }
  }
  if (p.mesh_scale_sd > 0) {
    std::normal_distribution<float> n(1.0f, static_cast<float>(p.mesh_scale_sd));
    Eigen::RowVector3f s(n(rng), n(rng), n(rng));
    s = s.cwiseMax(0.5f);
    for (Eigen::Index i = 0; i < out.vertices.rows(); ++i)
      out.vertices.row(i) = centre + (out.vertices.row(i) - centre).cwiseProduct(s);
  }
  if (p.mesh_colours_from_frame) {
    // Each vertex of the true surface the reference frame sees (its depth within 3 mm of the
    // rendered depth) takes that pixel's colour; the rest the mean of what was seen.
    out.colors.resize(rest.vertices.rows(), 3);
    std::vector<bool> seen(static_cast<std::size_t>(rest.vertices.rows()), false);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (Eigen::Index i = 0; i < rest.vertices.rows(); ++i) {
      const Eigen::Vector3d X = rest.vertices.row(i).cast<double>().transpose();
      const double z = (camera.R * X + camera.t).z();
      const Eigen::Vector2d px = camera.project(X);
      const int u = static_cast<int>(std::lround(px.x())),
                v = static_cast<int>(std::lround(px.y()));
      if (z <= 0 || u < 0 || v < 0 || u >= frame.cols || v >= frame.rows) continue;
      const float d = depth.at<float>(v, u);
      if (!(d > 0) || std::abs(d - z) > 3e-3) continue;
      const cv::Vec3b bgr = frame.at<cv::Vec3b>(v, u);
      for (int c = 0; c < 3; ++c) out.colors(i, c) = bgr[2 - c];
      seen[static_cast<std::size_t>(i)] = true;
      sum += Eigen::Vector3d(bgr[2], bgr[1], bgr[0]);
      ++count;
    }
    const Eigen::Vector3d mean =
        count > 0 ? Eigen::Vector3d(sum / count) : Eigen::Vector3d(128, 128, 128);
    for (Eigen::Index i = 0; i < rest.vertices.rows(); ++i)
      if (!seen[static_cast<std::size_t>(i)])
        for (int c = 0; c < 3; ++c)
          out.colors(i, c) = static_cast<std::uint8_t>(std::lround(mean[c]));
  }
  return out;
}

namespace {

// The mask's boundary moved by up to `px` pixels (in or out, smoothly along it).
void move_boundary(cv::Mat& m, double px, std::mt19937_64& rng) {
  if (px <= 0 || cv::countNonZero(m) == 0) return;
  cv::Mat in, out;
  cv::distanceTransform(m > 0, in, cv::DIST_L2, 3);
  cv::distanceTransform(m == 0, out, cv::DIST_L2, 3);
  const cv::Mat signed_distance = in - out;  // > 0 inside
  const cv::Mat field = smooth_field(m.size(), 12, rng);
  m = (signed_distance + static_cast<float>(px) * field) > 0.5f;
}

}  // namespace

void segmenter_masks(cv::Mat& hand, cv::Mat& object, const InputProfile& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  if (p.mask_bleed_rate > 0 && u(rng) < p.mask_bleed_rate && cv::countNonZero(hand) > 0 &&
      cv::countNonZero(object) > 0 && p.mask_bleed_px > 0) {
    cv::Mat grown;
    const int k = 2 * p.mask_bleed_px + 1;
    cv::dilate(hand, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
    const cv::Mat taken = grown & object;
    hand |= taken;
    object &= ~taken;
  }
  for (cv::Mat* m : {&hand, &object}) {
    move_boundary(*m, p.mask_boundary_px, rng);
    if (p.mask_hole_rate > 0 && u(rng) < p.mask_hole_rate) {
      cv::Mat in;
      cv::distanceTransform(*m > 0, in, cv::DIST_L2, 3);
      std::vector<cv::Point> deep;
      for (int r = 0; r < in.rows; ++r)
        for (int c = 0; c < in.cols; ++c)
          if (in.at<float>(r, c) > 5) deep.push_back({c, r});
      if (!deep.empty()) {
        std::uniform_int_distribution<std::size_t> pick(0, deep.size() - 1);
        std::uniform_int_distribution<int> radius(2, 4);
        cv::circle(*m, deep[pick(rng)], radius(rng), cv::Scalar(0), cv::FILLED);
      }
    }
  }
}

cv::Mat camera_frame(const cv::Mat& rendered, double gain, const InputProfile& p,
                     std::mt19937_64& rng) {
  cv::Mat f;
  rendered.convertTo(f, CV_32FC3, gain);
  if (p.blur_px > 0) cv::GaussianBlur(f, f, {0, 0}, p.blur_px);
  if (p.noise_level > 0) {
    cv::Mat n(f.size(), CV_32FC3);
    cv::RNG draw(rng());  // seeded from the clip's generator: the same clip, the same noise
    draw.fill(n, cv::RNG::NORMAL, 0.0, p.noise_level);
    f += n;
  }
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

cv::Mat monocular_depth(const cv::Mat& depth_m, const InputProfile& p, std::mt19937_64& rng) {
  cv::Mat z = depth_m.clone();
  if (p.depth_smooth_error > 0)
    z = z.mul(1.0f + static_cast<float>(p.depth_smooth_error) * smooth_field(z.size(), 24, rng));
  if (p.depth_edge_px > 0) {
    // Edges bled: near and far surfaces mixed across a discontinuity (what a network's
    // upsampled output does), where there is a surface on both sides.
    cv::Mat blurred;
    cv::GaussianBlur(z, blurred, {0, 0}, p.depth_edge_px);
    blurred.copyTo(z, depth_m > 0);
  }
  // Unknown scale and shift: the frame's own range mapped onto 16 bits above a random floor.
  double lo = 0, hi = 0;
  cv::minMaxLoc(z, &lo, &hi);
  std::uniform_real_distribution<double> floor(0.0, 0.3);
  const double f = floor(rng);
  cv::Mat out;
  z.convertTo(out, CV_16U, hi > 0 ? 65535.0 * (1 - f) / hi : 0.0, hi > 0 ? 65535.0 * f : 0.0);
  out.setTo(0, depth_m <= 0);
  return out;
}

}  // namespace freehoi
