#include "systems/recon/elevation_search.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "systems/recon/instantmesh_frame.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {

namespace {

struct Aligned {
  cv::Mat colour;  // CV_32FC3 0..1, grey outside the mask
  cv::Mat mask;    // CV_8U
};

// The square around the mask's box (10 % margin), resized to size x size.
Aligned align(const cv::Mat& bgr, const cv::Mat& mask, int size) {
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) throw std::invalid_argument("empty object mask");
  const int side = static_cast<int>(std::ceil(1.1 * std::max(box.width, box.height)));
  const cv::Point c(box.x + box.width / 2, box.y + box.height / 2);
  const cv::Rect sq(c.x - side / 2, c.y - side / 2, side, side);
  cv::Mat padded_c(side, side, CV_8UC3, cv::Scalar(127, 127, 127)),
      padded_m(side, side, CV_8U, cv::Scalar(0));
  const cv::Rect in = sq & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const cv::Rect at(in.x - sq.x, in.y - sq.y, in.width, in.height);
  bgr(in).copyTo(padded_c(at));
  mask(in).copyTo(padded_m(at));
  Aligned a;
  cv::resize(padded_m, a.mask, {size, size}, 0, 0, cv::INTER_NEAREST);
  cv::Mat small;
  cv::resize(padded_c, small, {size, size}, 0, 0, cv::INTER_AREA);
  small.setTo(cv::Scalar(127, 127, 127), a.mask == 0);
  small.convertTo(a.colour, CV_32FC3, 1.0 / 255);
  return a;
}

struct Compared {
  double mse, iou, agreement, correlation;
};

// Pearson's correlation of the two images' colours over the pixels both masks hold, the three
// channels pooled after each channel's mean is taken out: 1 for the same pattern at any
// exposure gain, about 0 for unrelated colours, -1 for inverted ones. NaN when either side's
// colours spread less than min_spread (standard deviation, 0..1): a plain object has no
// pattern to compare.
double colour_correlation(const Aligned& a, const Aligned& b, double min_spread) {
  const cv::Mat both = a.mask & b.mask;
  const int n = cv::countNonZero(both);
  if (n < 16) return std::numeric_limits<double>::quiet_NaN();
  const cv::Scalar ma = cv::mean(a.colour, both), mb = cv::mean(b.colour, both);
  double xy = 0, xx = 0, yy = 0;
  for (int y = 0; y < both.rows; ++y)
    for (int x = 0; x < both.cols; ++x) {
      if (!both.at<std::uint8_t>(y, x)) continue;
      const cv::Vec3f& p = a.colour.at<cv::Vec3f>(y, x);
      const cv::Vec3f& q = b.colour.at<cv::Vec3f>(y, x);
      for (int c = 0; c < 3; ++c) {
        const double u = p[c] - ma[c], v = q[c] - mb[c];
        xy += u * v, xx += u * u, yy += v * v;
      }
    }
  // The spreads: each side's standard deviation, the channels pooled.
  const double spread_a = std::sqrt(xx / (3.0 * n)), spread_b = std::sqrt(yy / (3.0 * n));
  if (spread_a < min_spread || spread_b < min_spread || xx <= 0 || yy <= 0)
    return std::numeric_limits<double>::quiet_NaN();
  return xy / std::sqrt(xx * yy);
}

Compared compare(const Aligned& a, const Aligned& b, double min_spread) {
  cv::Mat d = a.colour - b.colour, d2;
  cv::multiply(d, d, d2);
  const cv::Scalar s = cv::mean(d2);
  const double mse = (s[0] + s[1] + s[2]) / 3;
  const double inter = cv::countNonZero(a.mask & b.mask), uni = cv::countNonZero(a.mask | b.mask);
  const cv::Scalar su = cv::mean(d2, a.mask | b.mask);
  return {mse, uni > 0 ? inter / uni : 0.0, 1 - std::sqrt((su[0] + su[1] + su[2]) / 3),
          colour_correlation(a, b, min_spread)};
}

}  // namespace

ElevationResult search_elevation(const ObjectMesh& mesh, const cv::Mat& ref_bgr,
                                 const cv::Mat& ref_mask, const ElevationSearchSettings& s) {
  if (cv::countNonZero(ref_mask) == 0)
    throw std::invalid_argument("the reference frame's object mask is empty");
  if (mesh.vertices.rows() == 0 || mesh.faces.rows() == 0)
    throw std::invalid_argument("empty object mesh");
  const Aligned target = align(ref_bgr, ref_mask, s.size);
  ColorsXf colours;
  if (mesh.colors.rows() == mesh.vertices.rows()) colours = mesh.colors.cast<float>() / 255.0f;
  RenderMesh rm;
  rm.vertices = &mesh.vertices;
  rm.faces = &mesh.faces;
  if (colours.rows()) rm.vertex_colors = &colours;
  RenderSettings rs;
  rs.background = {127 / 255.0f, 127 / 255.0f, 127 / 255.0f};
  rs.shade = false;  // InstantMesh's colours are the image's, unlit
  const int render_size = 3 * s.size;
  auto score = [&](double deg, Compared* out) {
    const RenderImages img = render(instantmesh_camera(deg, render_size, render_size), {rm}, rs);
    if (cv::countNonZero(img.mask) == 0) return 1e9;
    *out = compare(align(img.color, img.mask, s.size), target, s.min_colour_spread);
    return out->mse;
  };
  ElevationResult r;
  Compared best_c{1e9, 0, 0, std::numeric_limits<double>::quiet_NaN()};
  double best = 1e18;
  auto sweep = [&](double lo, double hi, int n, std::vector<double>& degs,
                   std::vector<double>& mses) {
    for (int i = 0; i < n; ++i) {
      const double deg = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
      Compared c{};
      const double m = score(deg, &c);
      degs.push_back(deg);
      mses.push_back(m);
      if (m < best) best = m, r.elevation_deg = deg, best_c = c;
    }
  };
  sweep(s.lo_deg, s.hi_deg, s.coarse, r.coarse_deg, r.coarse_mse);
  const double centre = r.elevation_deg;
  sweep(centre - s.fine_half_deg, centre + s.fine_half_deg, s.fine, r.fine_deg, r.fine_mse);
  r.mse = best_c.mse;
  r.silhouette_iou = best_c.iou;
  r.colour_agreement = best_c.agreement;
  r.colour_correlation = best_c.correlation;
  return r;
}

bool has_colours(const ObjectMesh& mesh) {
  if (mesh.colors.rows() == 0 || mesh.colors.rows() != mesh.vertices.rows()) return false;
  for (Eigen::Index i = 1; i < mesh.colors.rows(); ++i)
    if (mesh.colors.row(i) != mesh.colors.row(0)) return true;
  return false;
}

bool colours_disagree(const ElevationResult& r, const ObjectMesh& canonical,
                      const ElevationSearchSettings& s) {
  return has_colours(canonical) && std::isfinite(r.colour_correlation) &&
         r.colour_correlation < s.min_colour_correlation;
}

}  // namespace freehoi
