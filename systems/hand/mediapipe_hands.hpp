// MediaPipe Hands (Google, Apache-2.0: npm @mediapipe/hands 0.4.1675469240, a palm detector and
// a 21-landmark model; scripts/fetch-data puts the package in data/open/mediapipe-hands/), run
// offline in headless Chromium: a learned hand detector that runs here, the built-in default of
// stage 1 when no HaMeR or OpenPose files are given (`--keypoints mediapipe`).
//
// How: the package is JavaScript and WebAssembly, so it runs in a browser. A MediapipeHands owns
// a loopback HTTP server (GuardedHttpServer, a per-run token on every request) and one headless
// Chromium (WebGL on SwiftShader, no GPU) that loads the server's page. The page initialises the
// model once, then asks the server for work: for each call of detect(), it fetches the images
// (PNG), runs the model on each (static-image mode) and posts the landmarks back. One browser
// serves every call of a run (starting it and the model takes a few seconds; a frame then takes
// about 0.5 s on one core of the 2-core machine).
//
// Output: the 21 landmarks in the common 21-keypoint order (wrist, then thumb, index, middle,
// ring and little finger, each from its base to its tip: OpenPose's order), in pixels of the
// image with pixel centres at integers (MediaPipe's normalised x * W - 0.5). MediaPipe gives a
// score per hand, not per landmark: every landmark gets the hand's score as its confidence, so a
// hidden joint is not marked as OpenPose marks it. Handedness: MediaPipe labels hands as if the
// image were mirrored (a selfie camera); for the unmirrored frames of a video its "Left" is the
// right hand, and `right` is set accordingly.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "systems/recon/hand_files.hpp"

namespace freehoi {

// `--keypoints mediapipe`: the keypoints are MediaPipe Hands', not files.
inline constexpr const char* kMediapipeKeypoints = "mediapipe";

struct MediapipeHandsSettings {
  std::string package_dir;  // the npm package's files; "": data_path("open/mediapipe-hands")
  std::string chromium = "chromium";      // the browser to run (PATH is searched)
  int model_complexity = 1;               // 0: the lite landmark model, 1: the full one
  int max_hands = 2;                      // hands looked for per image
  double min_detection_confidence = 0.3;  // the palm detector's threshold (0..1)
  double start_seconds = 120;             // for Chromium to load the page and the model
  double frame_seconds = 20;              // for each image of a call, after the start

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("package_dir", s.package_dir, "@mediapipe/hands files; \"\": data/open/mediapipe-hands");
    v("chromium", s.chromium, "the headless browser that runs the model");
    v("model_complexity", s.model_complexity, "0: lite landmark model, 1: full");
    v("max_hands", s.max_hands, "hands looked for per image");
    v("min_detection_confidence", s.min_detection_confidence, "palm detector threshold (0..1)");
    v("start_seconds", s.start_seconds, "s for Chromium to load the page and the model");
    v("frame_seconds", s.frame_seconds, "s per image of a call");
  }
};

struct DetectedHand {
  Keypoints2d keypoints = Keypoints2d::Zero();  // pixels, the common 21-keypoint order
  double score = 0;                             // MediaPipe's handedness score (0..1)
  bool right = false;                           // the right hand (see above)
};

class MediapipeHands {
 public:
  // Checks the package and the browser are there (throws std::runtime_error naming what is
  // missing); Chromium itself starts at the first detect().
  explicit MediapipeHands(const MediapipeHandsSettings& settings);
  ~MediapipeHands();  // stops Chromium and the server, removes the browser's profile
  MediapipeHands(const MediapipeHands&) = delete;
  MediapipeHands& operator=(const MediapipeHands&) = delete;

  // The hands in each image (BGR, CV_8UC3, any size), most confident first. Safe to call from
  // several threads (the calls take turns: one browser). Throws std::runtime_error when the
  // browser fails, exits or does not answer within its time, with the page's error or the end
  // of the browser's log.
  std::vector<std::vector<DetectedHand>> detect(const std::vector<cv::Mat>& images);

  // The hand to fit the right hand model to, as an OpenPose-like observation (keypoints, each
  // joint's confidence the hand's score): the most confident hand called right, else the most
  // confident hand (nullopt when there is none). Not right hands only, because MediaPipe's
  // handedness is unreliable on such frames while its landmarks are not: on the synthetic push of
  // the tests it called the right hand left in all 13 frames of contact and right in the
  // approach and the retreat, the landmarks within a few pixels throughout.
  static std::optional<HandObservation> hand_to_fit(const std::vector<DetectedHand>& hands);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The page the browser runs (HTML with its script), for the tests' inspection.
std::string mediapipe_hands_page();

}  // namespace freehoi
