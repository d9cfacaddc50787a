// The hand adapters' files (paper §3.2, stage 1): HaMeR's outputs and OpenPose's keypoints,
// read into a HandObservation in the interaction frame's camera coordinates (OpenCV
// convention, metres). The formats are described in hand_init.hpp, which fits the hand model
// to them. Parsing only: no hand model, no solver (so the fuzz targets link just this).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "components/mano_params.hpp"

namespace freehoi {

using Keypoints2d = Eigen::Matrix<double, 21, 2, Eigen::RowMajor>;

struct HandObservation {
  ManoParams hand;      // camera frame
  double focal_px = 0;  // the focal length the observation assumes (0: unknown)
  Keypoints2d keypoints = Keypoints2d::Zero();  // pixels, the common 21-keypoint order
  std::array<double, 21> confidence{};          // 0..1
};

// The HaMeR entry for `frame` of the file. Throws std::runtime_error naming the file, the frame
// and the field: a missing or malformed field, a left hand, no entry for that frame.
HandObservation read_hamer_file(const std::string& path, int frame);

// The right hand of the most confident person in an OpenPose JSON file (keypoints and
// confidence; `hand` untouched), or nullopt when nobody has one. Throws on malformed JSON.
std::optional<HandObservation> read_openpose_file(const std::string& path);
// The OpenPose file of `frame` in DIR/<video_id>/ ("*_<frame:012d>_keypoints.json"), or "".
std::string find_openpose_file(const std::string& dir, const std::string& video_id, int frame);

}  // namespace freehoi
