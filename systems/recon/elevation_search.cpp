#include "systems/recon/elevation_search.hpp"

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
  double mse, iou, agreement;
};

Compared compare(const Aligned& a, const Aligned& b) {
  cv::Mat d = a.colour - b.colour, d2;
  cv::multiply(d, d, d2);
  const cv::Scalar s = cv::mean(d2);
  const double mse = (s[0] + s[1] + s[2]) / 3;
  const double inter = cv::countNonZero(a.mask & b.mask), uni = cv::countNonZero(a.mask | b.mask);
  const cv::Scalar su = cv::mean(d2, a.mask | b.mask);
  return {mse, uni > 0 ? inter / uni : 0.0, 1 - std::sqrt((su[0] + su[1] + su[2]) / 3)};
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
    *out = compare(align(img.color, img.mask, s.size), target);
    return out->mse;
  };
  ElevationResult r;
  Compared best_c{1e9, 0, 0};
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
  return r;
}

}  // namespace freehoi
