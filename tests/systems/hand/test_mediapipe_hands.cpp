// MediaPipe Hands in headless Chromium (systems/hand/mediapipe_hands.hpp) against a synthetic
// clip's truth: the rendered hand's joints projected through the clip's camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "systems/hand/hand_model.hpp"
#include "systems/hand/mediapipe_hands.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/synth/synthetic_clip.hpp"

namespace freehoi {
namespace {

// A push of the bunny in front of the building, 320 x 240: the hand seen from the side.
const SyntheticClip& push_clip() {
  static const SyntheticClip clip = [] {
    MeshLoadSettings load;
    load.drop_degenerate_faces = true;
    const HandModel hand = load_hand_model(test::open_data_dir() + "hand/right.glb");
    SyntheticClipSettings set;
    set.action = "push";
    return render_synthetic_clip(
        load_mesh_file(test::open_data_dir() + "meshes/bunny_viz.ply", load), "bunny", hand,
        cv::imread(test::open_data_dir() + "images/building.jpg"), set);
  }();
  return clip;
}

// In four frames of the contact, the detector finds the hand and puts its visible joints
// where the truth projects them: median within 12 px (what it measured on such frames:
// 4-7 px; the keypoint files' realistic noise is 2 px on a visible joint).
TEST(MediapipeHands, FindsTheRenderedRightHandWhereTheTruthProjects) {
  const SyntheticClip& clip = push_clip();
  const HandModel hand = load_hand_model(test::open_data_dir() + "hand/right.glb");
  ASSERT_GE(clip.contact_first, 0);
  std::vector<int> frames;
  std::vector<cv::Mat> images;
  for (int k = 0; k < 4; ++k) {
    const int t = clip.contact_first + k * (clip.contact_last - clip.contact_first) / 4;
    frames.push_back(t);
    images.push_back(clip.frames[static_cast<std::size_t>(t)]);
  }
  MediapipeHands detector({});
  const auto found = detector.detect(images);
  ASSERT_EQ(found.size(), images.size());
  int with_hand = 0;
  std::vector<double> errors;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const auto obs = MediapipeHands::hand_to_fit(found[i]);
    if (!obs) continue;
    ++with_hand;
    const std::size_t t = static_cast<std::size_t>(frames[i]);
    const HandPose truth = pose_hand(hand, clip.hand[t]);
    for (int j = 0; j < 21; ++j) {
      if (clip.joint_hidden[t][static_cast<std::size_t>(j)]) continue;
      const Eigen::Vector2d p =
          clip.cameras[t].project(truth.joints.row(j).cast<double>().transpose());
      errors.push_back((obs->keypoints.row(j).transpose() - p).norm());
    }
    // One score for the hand, on every joint, at least the detector's threshold.
    for (double c : obs->confidence) {
      EXPECT_EQ(c, obs->confidence[0]) << t;
      EXPECT_GE(c, 0.3) << t;
      EXPECT_LE(c, 1.0) << t;
    }
  }
  EXPECT_GE(with_hand, 3) << "frames with a hand, of 4";
  ASSERT_FALSE(errors.empty());
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  EXPECT_LT(errors[errors.size() / 2], 12.0) << "median px error of the visible joints";
}

// The same browser serves a second call: the background alone has no hand, and the clip's
// first frame (before the hand enters) neither.
TEST(MediapipeHands, AnImageWithoutAHandHasNone) {
  MediapipeHands detector({});
  cv::Mat background = cv::imread(test::open_data_dir() + "images/building.jpg");
  cv::resize(background, background, cv::Size(320, 240));
  const auto found = detector.detect({background, push_clip().frames.front()});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_TRUE(found[0].empty()) << found[0].size() << " hands on the bare background";
  EXPECT_TRUE(found[1].empty()) << found[1].size() << " hands before the hand comes in";
}

// What is missing is named: the package's folder, the browser.
TEST(MediapipeHands, AMissingPackageOrBrowserIsNamed) {
  MediapipeHandsSettings s;
  s.package_dir = "/nonexistent/mediapipe";
  try {
    MediapipeHands d(s);
    ADD_FAILURE() << "no error for a missing package";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mediapipe"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hands.js"), std::string::npos) << e.what();
  }
  MediapipeHandsSettings b;
  b.chromium = "/nonexistent/chromium";
  MediapipeHands d(b);
  for (int call = 0; call < 2; ++call) {  // a later call says the same, starting nothing again
    try {
      d.detect({cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3))});
      ADD_FAILURE() << "no error for a missing browser, call " << call;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/nonexistent/chromium"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace freehoi
