// Stage 2 from several starts. A silhouette seen from one side can be fitted by a pose turned
// tens of degrees from the true one (an object turned about its up axis changes its outline
// little), and the one start of the paper's stage 2 (the reference view at the found
// elevation, turned as A_hoi turns) cannot tell: with realistic inputs camera errors of 35-63
// degrees passed a soft-IoU gate at 0.82-0.84. So the alignment also runs from starts turned
// about the object's up axis (canonical z, InstantMesh's frame), and optionally tilted about
// the camera's x axis, each a short run first. The best short run at least `distinct_deg`
// from the first start's pose that comes near its fit is run to the end; if it ends within
// `ambiguity_iou` of the first start's fit, the alignment is ambiguous: the image does not say
// which. The first start's pose is kept unless keep_first is false (then a start that fits
// better by `win_iou` replaces it). Where this was measured and why it is off by default:
// CameraAlignmentSystemSettings::several_starts, docs/reconstruction.md.
#pragma once

#include <vector>

#include "systems/recon/camera_alignment.hpp"

namespace freehoi {

struct AlignmentStartsSettings {
  std::vector<double> turn_deg = {-90, -45, 45, 90, 180};  // about the object's up axis
  std::vector<double> tilt_deg;  // about the camera's x axis (none by default)
  int screen_iterations = 25;    // each other start's short run
  // The other starts only test the first start's pose; with keep_first false, one that fits
  // better by win_iou replaces it. On 72 realistic clips the one start that fitted better was
  // further off (camera rotation 35.9 deg against 18.5): with a made-up back and a segmenter's
  // masks, a better silhouette is not a better pose.
  bool keep_first = true;
  double win_iou = 0.01;       // soft IoU by which another start must beat the first
  double finalist_iou = 0.03;  // a distinct short run this close to the first runs to the end
  double ambiguity_iou = 0.01;
  double distinct_deg = 20;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("turn_deg", s.turn_deg, "deg: other starts turned about the object's up axis");
    v("tilt_deg", s.tilt_deg, "deg: other starts tilted about the camera's x axis");
    v("screen_iterations", s.screen_iterations, "Adam steps of each other start's short run");
    v("keep_first", s.keep_first, "the other starts only test the first start's pose");
    v("win_iou", s.win_iou,
      "without keep_first: soft IoU by which another start must beat the first to replace it");
    v("finalist_iou", s.finalist_iou,
      "a distinct short run within this soft IoU of the first start runs to the end");
    v("ambiguity_iou", s.ambiguity_iou,
      "a distinct pose within this soft IoU of the best makes the alignment ambiguous");
    v("distinct_deg", s.distinct_deg, "deg: poses at least this far apart are distinct");
  }
};

struct AlignmentStartsResult {
  CameraAlignmentResult best;
  int best_start = 0;        // 0: the first start; k > 0: the k-th other start
  double first_iou = 0;      // the first start's soft IoU at the end
  double runner_up_iou = 0;  // the best distinct pose's soft IoU (0 when none)
  double runner_up_deg = 0;  // its rotation from the best pose, degrees
  int full_runs = 1;         // alignments run to the end (the first start's included)
  bool ambiguous = false;
};

// The geodesic angle between two rotations, degrees.
double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// The other starts of `init` (turns, then tilts, in the settings' order), each placed as
// initial_pose places the first: its projected box on the mask's (M_inpaint, CV_8U).
std::vector<ObjectPose> other_starts(const PointsXd& points, const ObjectPose& init,
                                     const cv::Mat& mask, const AlignmentStartsSettings& settings);

// align_camera from `init` and from other_starts(init); obs and settings as align_camera's.
AlignmentStartsResult align_from_starts(const PointsXd& points, const AlignmentObservations& obs,
                                        const ObjectPose& init,
                                        const CameraAlignmentSettings& alignment,
                                        const AlignmentStartsSettings& starts);

}  // namespace freehoi
