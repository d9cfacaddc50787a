// Stage 2 (paper §3.2, Eq. cam_align): the canonical object placed in the interaction frame's
// camera. Unknowns: the rotation R and translation t taking canonical coordinates to the
// camera (canonical units: the mesh's own scale; metres come in stage 3, from the hand) and
// the focal length f (pixels; square pixels, principal point at the image centre):
//
//   L_cam = L_mask + w_sinkhorn L_sinkhorn + w_edge L_edge + lambda_fine (L_depth + L_rgb)
//
//   L_mask      1 - soft IoU of the splatted silhouette (soft_silhouette.hpp) with M_inpaint
//   L_sinkhorn  entropic OT between the projected points and M_inpaint's pixels, /pixels^2
//               normalized by the mask's area (a pull when the masks do not overlap yet)
//   L_edge      the projection kept in the image
//   L_depth     Eigen et al.'s scale-invariant log-depth error over visible points and a
//               depth map (optional): mean(d^2) - mean(d)^2, d = log z_render - log z_map
//   L_rgb       mean squared colour error (0..1) between visible points and I_hoi (optional)
// The fine terms join once the soft IoU passes `fine_iou`. Minimized by Adam on (w, t, log f)
// with the analytic gradient, the rotation updated multiplicatively, R <- exp([w]) R, so the
// gradient is always taken at w = 0 where it is exact. The splats' width follows the points'
// spacing on the image (from the mask's area and the point count), and the soft IoU compares
// with calibrated_target(M_inpaint, bias), so the true pose is the best fit. The bias is how far
// the splats' union reaches beyond the object's outline. Measured on the object's mesh
// (measured_splat_edge_bias) when there is one, it was 0.8-1.9 px where splat_edge_bias's
// straight-edge estimate said 0.5-0.9 on the bench's 24 synthetic clips: surface samples crowd
// the outline where the surface turns away from the camera. With the estimate, the fit drew
// the object 2.8 % too small for its depth (mean of (1 + focal error)(1 + scale error) - 1),
// and the focal made up for it; with the measured bias, 0.5 %.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>

#include "components/object_mesh.hpp"
#include "engine/field.hpp"
#include "systems/recon/soft_silhouette.hpp"

namespace freehoi {

// Canonical coordinates -> camera: x_cam = R c + t; pixels (f x/z + cx, f y/z + cy).
struct ObjectPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d(0, 0, 10);
  double focal_px = 500;
  // principal point, pixels
  double cx = 0;
  double cy = 0;
};

using Colours3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct CameraAlignmentSettings {
  int iterations = 150;
  double sinkhorn_weight = 1.0;
  double edge_weight = 1e-3;
  double sinkhorn_epsilon_px2 = 9;
  // Sinkhorn iterations: the first evaluation starts from zero potentials; later ones of an
  // align_camera run start from the previous step's (warm start), so fewer are needed.
  int sinkhorn_points = 200;
  int sinkhorn_iterations = 40;
  int sinkhorn_warm_iterations = 10;
  double fine_iou = 0.85;
  double lambda_fine = 0.5;
  bool optimize_focal = true;
  // Adam's steps (t: of |t|). The focal length is barely observable from a silhouette (a
  // shorter focal and a larger object look alike), and Adam's steps are normalized, so at
  // 0.01 the focal wandered 0.4-6.5 % short of the true one it started from on every one of
  // 24 synthetic clips (mean -3.2 %); at 0.002, -0.7 %, and over the 150 iterations it can still
  // move about 20 %. Start it from a focal you trust (HaMeR's, EXIF).
  double step_rad = 0.02;
  double step_t = 0.01;
  double step_log_f = 0.002;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("iterations", s.iterations, "Adam steps");
    v("sinkhorn_weight", s.sinkhorn_weight, "L_sinkhorn's weight");
    v("edge_weight", s.edge_weight, "L_edge's weight");
    v("sinkhorn_epsilon_px2", s.sinkhorn_epsilon_px2, "px^2: Sinkhorn's entropic regularisation");
    v("sinkhorn_points", s.sinkhorn_points, "boundary points matched by Sinkhorn");
    v("sinkhorn_iterations", s.sinkhorn_iterations, "Sinkhorn iterations from zero potentials");
    v("sinkhorn_warm_iterations", s.sinkhorn_warm_iterations,
      "Sinkhorn iterations from the previous potentials");
    v("fine_iou", s.fine_iou, "soft IoU at which the fine stage starts");
    v("lambda_fine", s.lambda_fine, "the fine stage's weight");
    v("optimize_focal", s.optimize_focal, "optimise the focal length too");
    v("step_rad", s.step_rad, "rad: Adam step of the rotation");
    v("step_t", s.step_t, "Adam step of the translation, a share of |t|");
    v("step_log_f", s.step_log_f, "Adam step of log focal");
  }
};

struct CameraAlignmentResult {
  ObjectPose pose;
  double soft_iou = 0;  // at the end
  double loss = 0;
  int iterations = 0;
  bool fine = false;  // the fine terms were used
};

// The pose of the object whose bounding box of projected points fits the mask's box: R as
// given, the depth from the boxes' sizes, x and y from their centres.
ObjectPose initial_pose(const PointsXd& points, const Eigen::Matrix3d& R, const cv::Mat& mask,
                        double focal_px);

// points: canonical samples (N,3); colours (N,3, 0..1, optional, for L_rgb); mask: M_inpaint
// (CV_8U, the image's size); depth: CV_32F metres (or any unit) of the image, 0 = none
// (optional); image: I_hoi (CV_8UC3, for L_rgb, optional); occluder: pixels the fine terms
// ignore (the hand's mask; optional).
struct AlignmentObservations {
  const cv::Mat* mask = nullptr;  // M_inpaint, required
  const cv::Mat* target =
      nullptr;  // soft-IoU target (calibrated_target of the mask); default: the mask
  const Colours3d* colours = nullptr;  // per point, with image
  const cv::Mat* image = nullptr;
  const cv::Mat* depth = nullptr;
  const cv::Mat* occluder = nullptr;
  // Sinkhorn's potentials kept between evaluations (align_camera sets it); nullptr: every
  // evaluation starts from zero (as finite-difference checks need).
  SinkhornPotentials* sinkhorn_warm = nullptr;
  // The canonical mesh the points sample (optional; canonical units, the points' frame): the
  // soft-IoU target is calibrated by the splats' reach beyond its silhouette at `init`.
  const ObjectMesh* mesh = nullptr;
};

// The splats' reach beyond the mesh's silhouette at `pose`, pixels: (area where the points'
// soft silhouette is >= 1/2, minus the mesh's rendered area) / the rendered outline's length,
// clamped to [0, 3 sigma]. width, height: the image's size.
double measured_splat_edge_bias(const ObjectMesh& mesh, const PointsXd& points,
                                const ObjectPose& pose, int width, int height,
                                const SplatSettings& splat);

CameraAlignmentResult align_camera(const PointsXd& points, const AlignmentObservations& obs,
                                   const ObjectPose& init,
                                   const CameraAlignmentSettings& settings = {});

// The loss and its gradient with respect to (w, t, log f) at `pose` (for tests against finite
// differences); `fine` selects the fine terms too.
// sigma_px: the splats' width (align_camera derives it from the mask); soft_iou_out: the
// soft IoU at `pose`, when given.
double camera_alignment_loss(const PointsXd& points, const AlignmentObservations& obs,
                             const ObjectPose& pose, const CameraAlignmentSettings& settings,
                             bool fine, double sigma_px, Eigen::Matrix<double, 7, 1>* gradient,
                             double* soft_iou_out = nullptr);

}  // namespace freehoi
