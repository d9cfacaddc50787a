#include "systems/recon/soft_silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace freehoi {

namespace {

// The splat kernel, shifted to reach 0 at the 3 s cut-off so that S is continuous as points move
// (a jump there, summed over thousands of points, made the loss's slope differ from its
// gradient by a factor of 3 in camera alignment). g = exp(-d2 / (2 s^2)), g3 = exp(-9/2).
constexpr double kCutoffSigmas = 3.0;
const double kG3 = std::exp(-0.5 * kCutoffSigmas * kCutoffSigmas);

// a(d2) = opacity (g - g3) / (1 - g3) for d2 <= (3 s)^2, else 0.
double splat_alpha(double d2, const SplatSettings& s) {
  const double r = kCutoffSigmas * s.sigma_px;
  if (d2 > r * r) return 0.0;
  return s.opacity * (std::exp(-d2 / (2 * s.sigma_px * s.sigma_px)) - kG3) / (1 - kG3);
}

// da/du_k = splat_slope(d2) (p - u_k): opacity g / ((1 - g3) s^2) inside the cut-off.
double splat_slope(double d2, const SplatSettings& s) {
  const double r = kCutoffSigmas * s.sigma_px;
  if (d2 > r * r) return 0.0;
  return s.opacity * std::exp(-d2 / (2 * s.sigma_px * s.sigma_px)) /
         ((1 - kG3) * s.sigma_px * s.sigma_px);
}

// log(1 - a_k(p)) accumulated per pixel: L(p) = sum_k log(1 - a_k(p)); S = 1 - exp(L).
cv::Mat log_transmittance(const Points2d& u, const cv::Rect& w, const SplatSettings& s) {
  cv::Mat L(w.height, w.width, CV_64F, cv::Scalar(0));
  const double r = kCutoffSigmas * s.sigma_px;
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const double ux = u(k, 0) - w.x, uy = u(k, 1) - w.y;
    const int x0 = std::max(0, static_cast<int>(std::ceil(ux - r))),
              x1 = std::min(w.width - 1, static_cast<int>(std::floor(ux + r)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(uy - r))),
              y1 = std::min(w.height - 1, static_cast<int>(std::floor(uy + r)));
    for (int y = y0; y <= y1; ++y) {
      double* row = L.ptr<double>(y);
      for (int x = x0; x <= x1; ++x) {
        const double d2 = (x - ux) * (x - ux) + (y - uy) * (y - uy);
        if (d2 > r * r) continue;
        row[x] += std::log1p(-splat_alpha(d2, s));
      }
    }
  }
  return L;
}

}  // namespace

cv::Mat soft_silhouette(const Points2d& u, const cv::Rect& w, const SplatSettings& s) {
  cv::Mat L = log_transmittance(u, w, s), S;
  cv::exp(L, S);
  return 1.0 - S;
}

namespace {

// The per-pixel state both losses need: transmittance T = 1 - S and the target M (-1 where
// ignored), over the window; plus the target's mass outside the window.
struct SilhouetteState {
  cv::Mat T, M;
  double outside = 0;
};

SilhouetteState silhouette_state(const Points2d& u, const cv::Mat& mask, const cv::Rect& w,
                                 const SplatSettings& s, const cv::Mat* ignore) {
  SilhouetteState st;
  const cv::Mat L = log_transmittance(u, w, s);
  cv::exp(L, st.T);
  st.M = cv::Mat(w.height, w.width, CV_64F, cv::Scalar(0));
  const bool soft = mask.type() == CV_64F;
  auto ignored = [&](int ix, int iy) {
    return ignore && iy >= 0 && ix >= 0 && iy < ignore->rows && ix < ignore->cols &&
           ignore->at<std::uint8_t>(iy, ix);
  };
  auto target = [&](int ix, int iy) {
    return soft ? mask.at<double>(iy, ix) : (mask.at<std::uint8_t>(iy, ix) ? 1.0 : 0.0);
  };
  for (int y = 0; y < w.height; ++y)
    for (int x = 0; x < w.width; ++x) {
      const int iy = y + w.y, ix = x + w.x;
      if (ignored(ix, iy)) {
        st.T.at<double>(y, x) = 1;  // no silhouette, no gradient
        st.M.at<double>(y, x) = -1;
        continue;
      }
      const bool in_image = iy >= 0 && ix >= 0 && iy < mask.rows && ix < mask.cols;
      st.M.at<double>(y, x) = in_image ? target(ix, iy) : 0.0;
    }
  // Target pixels outside the window count (they can never be covered there).
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (!w.contains({x, y}) && !ignored(x, y)) st.outside += target(x, y);
  return st;
}

// grad_k = sum_p dL/dS(p) dS(p)/du_k, dS/du_k = T(p) / (1 - a_k) da_k/du_k, for a
// per-pixel dL/dS given by `dLdS(y, x)` (pixels with M < 0 are ignored).
template <class F>
void chain_to_points(const Points2d& u, const cv::Rect& w, const SplatSettings& s,
                     const SilhouetteState& st, F dLdS, Points2d* grad) {
  grad->setZero(u.rows(), 2);
  const double r = kCutoffSigmas * s.sigma_px;
  for (Eigen::Index k = 0; k < u.rows(); ++k) {
    const double ux = u(k, 0) - w.x, uy = u(k, 1) - w.y;
    const int x0 = std::max(0, static_cast<int>(std::ceil(ux - r))),
              x1 = std::min(w.width - 1, static_cast<int>(std::floor(ux + r)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(uy - r))),
              y1 = std::min(w.height - 1, static_cast<int>(std::floor(uy + r)));
    double gx = 0, gy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (st.M.at<double>(y, x) < 0) continue;
        const double d2 = (x - ux) * (x - ux) + (y - uy) * (y - uy);
        if (d2 > r * r) continue;
        const double c =
            dLdS(y, x) * st.T.at<double>(y, x) / (1 - splat_alpha(d2, s)) * splat_slope(d2, s);
        gx += c * (x - ux);
        gy += c * (y - uy);
      }
    (*grad)(k, 0) = gx;
    (*grad)(k, 1) = gy;
  }
}

}  // namespace

double soft_iou_loss(const Points2d& u, const cv::Mat& mask, const cv::Rect& w,
                     const SplatSettings& s, Points2d* grad, const cv::Mat* ignore) {
  const SilhouetteState st = silhouette_state(u, mask, w, s, ignore);
  double inter = 0, uni = st.outside;
  for (int y = 0; y < w.height; ++y)
    for (int x = 0; x < w.width; ++x) {
      const double m = st.M.at<double>(y, x);
      if (m < 0) continue;
      const double S = 1 - st.T.at<double>(y, x);
      inter += S * m;
      uni += S + m - S * m;
    }
  if (uni <= 0) {
    if (grad) grad->setZero(u.rows(), 2);
    return 1.0;
  }
  // L = 1 - I/U: dL/dS(p) = -(m U - I (1 - m)) / U^2.
  if (grad)
    chain_to_points(
        u, w, s, st,
        [&](int y, int x) {
          const double m = st.M.at<double>(y, x);
          return -(m * uni - inter * (1 - m)) / (uni * uni);
        },
        grad);
  return 1 - inter / uni;
}

double soft_coverage_loss(const Points2d& u, const cv::Mat& mask, const cv::Rect& w,
                          const SplatSettings& s, Points2d* grad, const cv::Mat* ignore) {
  const SilhouetteState st = silhouette_state(u, mask, w, s, ignore);
  double covered = 0, total = st.outside;
  for (int y = 0; y < w.height; ++y)
    for (int x = 0; x < w.width; ++x) {
      const double m = st.M.at<double>(y, x);
      if (m < 0) continue;
      covered += (1 - st.T.at<double>(y, x)) * m;
      total += m;
    }
  if (total <= 0) {
    if (grad) grad->setZero(u.rows(), 2);
    return 0.0;
  }
  if (grad)
    chain_to_points(
        u, w, s, st, [&](int y, int x) { return -st.M.at<double>(y, x) / total; }, grad);
  return 1 - covered / total;
}

double splat_edge_bias(const SplatSettings& s, double h) {
  // Points on a half plane x <= 0 at spacing h, the true edge at x = h / 2.
  std::vector<Eigen::RowVector2d> pts;
  const int rows = static_cast<int>(std::ceil(10 * s.sigma_px / h)) + 2;
  for (int i = 0; i < rows; ++i)
    for (int j = -rows; j <= rows; ++j) pts.push_back({-i * h, j * h});
  auto S = [&](double x) {
    double L = 0;
    for (const auto& p : pts) {
      const double d2 = (x - p.x()) * (x - p.x()) + p.y() * p.y();
      L += std::log1p(-splat_alpha(d2, s));
    }
    return 1 - std::exp(L);
  };
  double lo = 0, hi = 3 * s.sigma_px + h;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (S(mid) > 0.5 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) - 0.5 * h;
}

cv::Mat calibrated_target(const cv::Mat& mask, double bias) {
  cv::Mat inside = mask != 0, outside = mask == 0, d_in, d_out;
  cv::distanceTransform(outside, d_out, cv::DIST_L2,
                        cv::DIST_MASK_PRECISE);  // outside: distance to the mask
  cv::distanceTransform(inside, d_in, cv::DIST_L2,
                        cv::DIST_MASK_PRECISE);  // inside: distance to outside
  cv::Mat t(mask.rows, mask.cols, CV_64F);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      // Signed distance to the outline (pixel centres; the outline is half a pixel out).
      const double sd =
          mask.at<std::uint8_t>(y, x) ? 0.5 - d_in.at<float>(y, x) : d_out.at<float>(y, x) - 0.5;
      t.at<double>(y, x) = std::clamp(0.5 - (sd - bias), 0.0, 1.0);
    }
  return t;
}

double sinkhorn_loss(const Points2d& a, const Points2d& b, double eps, int iterations,
                     Points2d* grad, SinkhornPotentials* warm) {
  const Eigen::Index n = a.rows(), m = b.rows();
  if (n == 0 || m == 0) {
    if (grad) grad->setZero(n, 2);
    return 0;
  }
  // -C / eps, once, in both layouts: each half-iteration then reads contiguous memory.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Kr(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) Kr(i, j) = -(a.row(i) - b.row(j)).squaredNorm() / eps;
  const Eigen::MatrixXd Kc = Kr;  // column-major copy
  // Log-domain: f, g dual potentials; P_ij = exp((f_i + g_j - C_ij) / eps) mu_i nu_j.
  const double log_mu = -std::log(static_cast<double>(n)),
               log_nu = -std::log(static_cast<double>(m));
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n), g = Eigen::VectorXd::Zero(m);
  if (warm && warm->f.size() == n && warm->g.size() == m) f = warm->f, g = warm->g;
  // -eps log sum_k exp(x_k + y_k / eps + log_w), x = a row or column of -C/eps.
  Eigen::VectorXd buf(std::max(n, m));
  auto soft_min = [&](const double* x, const double* y, Eigen::Index len, double log_w) {
    double mx = -1e300;
    for (Eigen::Index k = 0; k < len; ++k) mx = std::max(mx, buf[k] = x[k] + y[k] / eps);
    double sum = 0;
    for (Eigen::Index k = 0; k < len; ++k) sum += std::exp(buf[k] - mx);
    return -eps * (mx + std::log(sum) + log_w);
  };
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index i = 0; i < n; ++i) f[i] = soft_min(&Kr(i, 0), g.data(), m, log_nu);
    for (Eigen::Index j = 0; j < m; ++j) g[j] = soft_min(&Kc(0, j), f.data(), n, log_mu);
  }
  if (warm) warm->f = f, warm->g = g;
  const double cost = f.mean() + g.mean();
  if (!grad) return cost;
  grad->setZero(n, 2);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      const double P = std::exp((f[i] + g[j]) / eps + Kr(i, j) + log_mu + log_nu);
      grad->row(i) += 2 * P * (a.row(i) - b.row(j));
    }
  return cost;
}

double edge_loss(const Points2d& u, int width, int height, double margin, Points2d* grad) {
  double L = 0;
  if (grad) grad->setZero(u.rows(), 2);
  const double lo[2] = {margin, margin}, hi[2] = {width - 1 - margin, height - 1 - margin};
  const double n = std::max<double>(1, static_cast<double>(u.rows()));
  for (Eigen::Index k = 0; k < u.rows(); ++k)
    for (int c = 0; c < 2; ++c) {
      const double v = u(k, c);
      double d = 0;
      if (v < lo[c])
        d = v - lo[c];
      else if (v > hi[c])
        d = v - hi[c];
      L += d * d / n;
      if (grad) (*grad)(k, c) = 2 * d / n;
    }
  return L;
}

}  // namespace freehoi
