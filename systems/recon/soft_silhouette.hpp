// Differentiable silhouette terms for camera alignment (paper §3.2, stage 2), on the CPU.
//
// The renderer is soft point splatting, a stand-in for SoftRas's soft triangle rasterizer: the
// object's surface samples (ObjectPoints, projected to pixels u_k) each cover the pixels near
// them with a Gaussian, a_k(p) = a (g - g3) / (1 - g3), g = exp(-|p - u_k|^2 / (2 s^2)),
// g3 = exp(-9/2) (shifted so it reaches 0 at the 3 s cut-off), and the soft silhouette is
// their union, S(p) = 1 - prod_k (1 - a_k(p)). Points are dense enough on the surface that the
// union fills the object's outline, and since a silhouette is a union, no visibility is needed.
// Every term returns its value and its gradient with respect to the projected points u_k; the
// camera's parameters get theirs by the chain rule (camera_alignment.hpp). Splats are cut off at
// 3 s, continuously. Pixel centres at integer coordinates (PinholeCamera's convention).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "engine/field.hpp"

namespace freehoi {

using Points2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct SplatSettings {
  double sigma_px = 1.0;  // Gaussian width s
  double opacity = 0.9;   // a: below 1 keeps log(1 - a_k) finite

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("sigma_px", s.sigma_px, "Gaussian width s");
    v("opacity", s.opacity, "a: below 1 keeps log(1 - a_k) finite");
  }
};

// The soft silhouette over `window` (pixels of the image; S is window-sized, CV_64F).
cv::Mat soft_silhouette(const Points2d& u, const cv::Rect& window, const SplatSettings& s = {});

// L_mask = 1 - softIoU(S, M), softIoU = sum S M / sum (S + M - S M), over `window`; M is the
// whole image's mask: CV_8U (nonzero = inside) or CV_64F (0..1, a soft target). grad (n x 2) =
// dL/du, when given. `ignore` (optional, CV_8U, the image's size): pixels left out of both sums
// (where the mask cannot be trusted, e.g. where an occluder hides what the mask shows).
double soft_iou_loss(const Points2d& u, const cv::Mat& mask, const cv::Rect& window,
                     const SplatSettings& s, Points2d* grad, const cv::Mat* ignore = nullptr);

// Entropic optimal transport between uniform distributions on points a (n) and b (m), cost
// |a_i - b_j|^2 (pixels^2), regularization epsilon (pixels^2), solved by log-domain Sinkhorn
// iterations (stable for small epsilon). Returns the dual value OT_eps = mean_i f_i + mean_j g_j
// (pixels^2; = <P, C> + eps KL(P | mu nu) at convergence). grad (n x 2) = dOT_eps/da =
// 2 sum_j P_ij (a_i - b_j): the envelope theorem, exact at convergence (the plan need not be
// differentiated, which is why the dual value is returned rather than <P, C>).
//
// warm (optional): dual potentials to start from and to leave the result in. When its f and g
// have n and m entries (the same points, moved a little, as in an optimizer's next step) the
// iterations start there, so few are needed; otherwise from zero. Owned by the caller.
struct SinkhornPotentials {
  Eigen::VectorXd f, g;
};
double sinkhorn_loss(const Points2d& a, const Points2d& b, double epsilon, int iterations,
                     Points2d* grad, SinkhornPotentials* warm = nullptr);

// L_cover = 1 - sum S M / sum M: how much of the mask the splats leave uncovered. Unlike the
// IoU it does not punish splats outside the mask, which is right where something the renderer
// does not know (a table, an arm) may hide them. Same arguments as soft_iou_loss.
double soft_coverage_loss(const Points2d& u, const cv::Mat& mask, const cv::Rect& window,
                          const SplatSettings& s, Points2d* grad, const cv::Mat* ignore = nullptr);

// The splats' union reaches beyond the outline its points sample: where S = 1/2 lies this
// many pixels outside the true edge, for points `spacing_px` apart (uniform surface samples:
// the outermost lie on average half a spacing inside the edge). Found numerically on a
// straight edge.
double splat_edge_bias(const SplatSettings& s, double spacing_px);

// A soft target for soft_iou_loss whose 1/2 contour lies `bias_px` outside the mask's outline
// (a one-pixel linear ramp on the signed distance to the outline), so that the splatted
// silhouette of the true pose fits it best. CV_64F, the mask's size.
cv::Mat calibrated_target(const cv::Mat& mask, double bias_px);

// L_edge: sum over points of the squared distance (pixels^2) by which they lie outside the
// image shrunk by `margin_px`, divided by the point count (keeps the projection in view).
double edge_loss(const Points2d& u, int width, int height, double margin_px, Points2d* grad);

}  // namespace freehoi
