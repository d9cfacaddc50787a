#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/failure_categories.hpp"
#include "components/frame_pair.hpp"
#include "components/masks.hpp"
#include "engine/failure.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/construct.hpp"
#include "graphs/synth_clips.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "systems/video/annotations.hpp"
#include "systems/video/clip_filter.hpp"
#include "systems/video/ecc_affine.hpp"
#include "systems/video/o2hoi_pairing.hpp"
#include "systems/video/select_clip.hpp"
#include "systems/video/something_else_index.hpp"
#include "systems/video/video_reader.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = test::source_dir();

// Four synthetic clips (push, poke, lift, spin) of OpenCV's viz bunny, read-only for the tests;
// under AddressSanitizer one set takes minutes to render, so it is made once per build of this
// binary (test::build_once) and shared by the test processes.
struct KeptDir {  // a directory that outlives the test process (unlike test::TempDir)
  std::string p;
  const std::string& path() const { return p; }
  std::string operator/(const std::string& name) const { return p + "/" + name; }
};
struct SynthSet {
  KeptDir dir;
  std::vector<std::string> ids;
  // The set's objects, backgrounds and hand (its out_dir and clip count left to the caller).
  static SyntheticDatasetOptions options() {
    SyntheticDatasetOptions o;
    o.inputs = input_profile("oracle");  // the renderer's masks, the clean video
    o.mesh_files = {test::open_data_dir() + "meshes/bunny_viz.ply"};
    o.background_files = {test::open_data_dir() + "images/building.jpg",
                          test::open_data_dir() + "images/board.jpg"};
    o.hand = test::open_data_dir() + "hand/right.glb";
    return o;
  }
  SynthSet() {
    dir.p = test::build_once("synth", [](const std::string& tmp) {
      SyntheticDatasetOptions o = options();
      o.out_dir = tmp;
      o.clips = 4;
      write_synthetic_dataset(o);
    });
    std::ifstream in(dir / "labels.json");
    for (const auto& l : nlohmann::json::parse(in)) ids.push_back(l["id"].get<std::string>());
  }
};
const SynthSet& synth() {
  static const SynthSet s;
  return s;
}

// The small horse of the bench's lifts (assimp's horse.3ds, degenerate faces dropped as
// synth-clips drops them) and the WebXR hand, loaded once.
const ObjectMesh& horse_mesh() {
  static const ObjectMesh m = [] {
    MeshLoadSettings load;
    load.drop_degenerate_faces = true;
    return load_mesh_file(test::open_data_dir() + "meshes/horse.3ds", load);
  }();
  return m;
}
const HandModel& webxr_right_hand() {
  static const HandModel h = load_hand_model(test::open_data_dir() + "hand/right.glb");
  return h;
}

nlohmann::json gt_of(const std::string& id) {
  std::ifstream in(synth().dir / ("gt/" + id + ".json"));
  return nlohmann::json::parse(in);
}

cv::Mat read_mask(const std::string& id, int frame, const char* kind) {
  char name[64];
  std::snprintf(name, sizeof name, "gt/masks/%s/%05d_%s.png", id.c_str(), frame, kind);
  return cv::imread(synth().dir / name, cv::IMREAD_GRAYSCALE) > 0;
}

// The selection rule, written again from the paper's formula for the test.
int rule_choice(const std::vector<int>& f, const std::vector<double>& a,
                const std::vector<double>& iou, double dt) {
  std::vector<double> d(iou.size());
  for (std::size_t i = 0; i < iou.size(); ++i)
    d[i] = iou.size() == 1 ? 0 : i == 0 ? iou[1] - iou[0] : iou[i] - iou[i - 1];
  double mn = 1e9, mx = 0;
  int arg_mn = 0, i_max = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i]) < mn) mn = std::abs(a[i]), arg_mn = static_cast<int>(i);
    mx = std::max(mx, std::abs(a[i]));
    if (iou[i] > iou[static_cast<std::size_t>(i_max)]) i_max = static_cast<int>(i);
  }
  if (mn > 1.0) return f[static_cast<std::size_t>(arg_mn)];
  int best = -1;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool ok = mx < 5.0 ? std::abs(d[i]) < dt : std::abs(a[i]) < 1.0;
    if (ok && (best < 0 || std::abs(f[i] - f[static_cast<std::size_t>(i_max)]) <
                               std::abs(f[static_cast<std::size_t>(best)] -
                                        f[static_cast<std::size_t>(i_max)])))
      best = static_cast<int>(i);
  }
  return best < 0 ? f[static_cast<std::size_t>(i_max)] : f[static_cast<std::size_t>(best)];
}

TEST(O2hoiPairing, SyntheticClipsWithGroundTruthMasks) {
  const auto& s = synth();
  const MaskDirectoryProvider masks(s.dir / "masks");
  const SiftMatcher sift;
  for (const auto& id : s.ids) {
    const DecodedClip clip = decode_clip(s.dir / ("videos/" + id + ".webm"));
    const auto gt = gt_of(id);
    ASSERT_EQ(static_cast<int>(clip.frames.size()), gt["frames"].get<int>()) << id;
    const PairingResult r =
        pair_frames(id, clip.frames, masks.all_masks(id, clip.frames, nullptr), sift);
    ASSERT_TRUE(r.ok) << id << ": " << r.reason;
    // The interaction period is the ground truth's contact frames (half the clip's peak
    // dilated-mask overlap; the absolute threshold alone takes in the approach, tested below).
    EXPECT_EQ(r.period_first, gt["contact_first"].get<int>())
        << id << " period " << r.period_first << "-" << r.period_last;
    EXPECT_EQ(r.period_last, gt["contact_last"].get<int>())
        << id << " period " << r.period_first << "-" << r.period_last;
    EXPECT_TRUE(r.ref_frame < r.period_first || r.ref_frame > r.period_last) << id;
    // The chosen frame is the one the paper's rule picks (checked by a second implementation).
    EXPECT_EQ(r.hoi_frame,
              rule_choice(r.candidates, r.angle_deg, r.iou, PairingSettings{}.dt_iou_thres))
        << id;
    EXPECT_GE(r.hoi_frame, gt["contact_first"].get<int>()) << id;
    EXPECT_LE(r.hoi_frame, gt["contact_last"].get<int>()) << id;
    // M_inpaint covers the object where it is at the chosen frame, occluded parts included.
    const double iou = mask_iou(r.inpaint_mask > 0, read_mask(id, r.hoi_frame, "object_amodal"));
    RecordProperty(id + "_inpaint_iou_gt_masks", std::to_string(iou));
    EXPECT_GE(iou, 0.9) << id;
  }
}

// The period's threshold. With period_iou alone (period_relative 0) the dilated masks of the
// approach frame (hand next to the object, not on it) count as interaction; the period then
// starts a frame before contact, and for a spin of the cat the selection picks that frame (the
// reference mask fits best where the hand covers least). Half the clip's peak overlap starts the
// period at contact, and the frame picked is in contact. Frames and ground-truth masks are
// rendered here, in memory.
TEST(O2hoiPairing, ThePeriodStartsAtContactNotAtTheApproach) {
  MeshLoadSettings load;
  load.drop_degenerate_faces = true;
  const ObjectMesh cat = load_mesh_file(test::open_data_dir() + "meshes/cat.3ds", load);
  const HandModel hand = load_hand_model(test::open_data_dir() + "hand/right.glb");
  const cv::Mat background = cv::imread(test::open_data_dir() + "images/building.jpg");
  const SiftMatcher sift;
  PairingSettings absolute;
  absolute.period_relative = 0;
  int before_contact = 0;
  for (const std::uint64_t seed : {1, 2}) {
    SyntheticClipSettings set;
    set.action = "spin";
    set.seed = seed;
    const SyntheticClip clip = render_synthetic_clip(cat, "cat", hand, background, set);
    std::vector<FrameMasks> masks;
    for (std::size_t t = 0; t < clip.frames.size(); ++t)
      masks.push_back({clip.hand_masks[t], clip.object_masks[t]});
    const std::string id = "cat spin, seed " + std::to_string(seed);
    const PairingResult r = pair_frames(id, clip.frames, masks, sift);
    const PairingResult a = pair_frames(id, clip.frames, masks, sift, absolute);
    ASSERT_TRUE(r.ok && a.ok) << id << ": " << r.reason << a.reason;
    EXPECT_EQ(r.period_first, clip.contact_first) << id;
    // The end: within the contact (the grip on top of the turning cat leaves the view's overlap
    // below half its peak four frames before the hand lets go).
    EXPECT_LE(r.period_last, clip.contact_last) << id;
    EXPECT_GT(r.period_last, r.period_first + (clip.contact_last - clip.contact_first) / 2) << id;
    EXPECT_GE(r.hoi_frame, clip.contact_first) << id;
    EXPECT_LE(r.hoi_frame, clip.contact_last) << id;
    EXPECT_NEAR(r.period_threshold,
                0.5 * *std::max_element(r.period_iou.begin(), r.period_iou.end()), 1e-12);
    EXPECT_LT(a.period_first, clip.contact_first) << id << ": the approach frame counts";
    EXPECT_DOUBLE_EQ(a.period_threshold, absolute.period_iou);
    before_contact += a.hoi_frame < clip.contact_first;
    std::printf(
        "[ info ] %s: contact %d-%d; period %d-%d, pair %d; absolute threshold: period "
        "%d-%d, pair %d\n",
        id.c_str(), clip.contact_first, clip.contact_last, r.period_first, r.period_last,
        r.hoi_frame, a.period_first, a.period_last, a.hoi_frame);
  }
  EXPECT_GE(before_contact, 1);
}

// In a lift the hand's box holds much of the object. One GrabCut pass over the hand's box
// takes the object's pixels as hand; the second pass, the object's mask as probable
// background, gives them back (masks.cpp). Against the clip's true visible masks.
TEST(GrabCutMasks, TheHandsMaskDoesNotTakeTheObjectItHolds) {
  const auto& s = synth();
  const auto boxes = read_something_else(s.dir / "boxes.json");
  std::string lift;
  std::ifstream in(s.dir / "labels.json");
  for (const auto& l : nlohmann::json::parse(in))
    if (l["template"].get<std::string>().rfind("Lifting", 0) == 0) lift = l["id"];
  ASSERT_FALSE(lift.empty());
  const DecodedClip clip = decode_clip(s.dir / ("videos/" + lift + ".webm"));
  const GrabCutMaskProvider one_pass(1, false), two_passes;
  ClipMasks a(one_pass, lift, clip.frames, &boxes.at(lift)),
      b(two_passes, lift, clip.frames, &boxes.at(lift));
  double iou_one = 0, iou_two = 0, object_in_one = 0, object_in_two = 0;
  int meet = 0;
  for (int t = 0; t < a.frames(); ++t) {
    if (!a.has_box(t, MaskKind::kHand).value_or(false)) continue;
    const cv::Mat truth = read_mask(lift, t, "hand"), object = read_mask(lift, t, "object");
    // The object's mask is one pass in both; where the boxes cannot meet, so is the hand's.
    EXPECT_EQ(cv::countNonZero(a.object(t) != b.object(t)), 0) << "frame " << t;
    if (!a.may_touch(t, 0)) {
      EXPECT_EQ(cv::countNonZero(a.hand(t) != b.hand(t)), 0) << "frame " << t;
      continue;
    }
    ++meet;
    // ClipMasks gives the provider its own object mask; the provider alone cuts the same hand.
    std::vector<Box2D> frame_boxes;
    for (const auto& f : boxes.at(lift).frames)
      if (f.index == t) frame_boxes.insert(frame_boxes.end(), f.boxes.begin(), f.boxes.end());
    const cv::Mat alone = two_passes.mask(lift, t, clip.frames[static_cast<std::size_t>(t)],
                                          frame_boxes, MaskKind::kHand);
    EXPECT_EQ(cv::countNonZero(alone != b.hand(t)), 0) << "frame " << t;
    iou_one += mask_iou(a.hand(t) > 0, truth), iou_two += mask_iou(b.hand(t) > 0, truth);
    // The share of the visible object that the hand's mask claims.
    object_in_one +=
        static_cast<double>(cv::countNonZero(a.hand(t) & object)) / cv::countNonZero(object);
    object_in_two +=
        static_cast<double>(cv::countNonZero(b.hand(t) & object)) / cv::countNonZero(object);
  }
  ASSERT_GE(meet, 5);
  iou_one /= meet, iou_two /= meet, object_in_one /= meet, object_in_two /= meet;
  std::fprintf(stderr,
               "%d frames: hand IoU %.3f -> %.3f; object share in the hand mask %.3f -> %.3f\n",
               meet, iou_one, iou_two, object_in_one, object_in_two);
  EXPECT_GE(iou_two, iou_one + 0.03);
  EXPECT_GE(iou_two, 0.85);
  EXPECT_LE(object_in_two, 0.5 * object_in_one);
}

// GrabCut's masks give a pair, and M_inpaint's IoU with the true object is reported. Pairing
// asks for masks only where it needs them; the pair must be the one every mask computed up
// front gives, and the frames it skipped must be ones whose masks cannot touch. One test, so
// that GrabCut runs over every frame once (the slowest part, above all under ASan).
TEST(O2hoiPairing, GrabCutMasksGiveAPairAndMasksOnDemandTheSamePair) {
  const auto& s = synth();
  const auto boxes = read_something_else(s.dir / "boxes.json");
  const GrabCutMaskProvider grabcut;
  const SiftMatcher sift;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {11, 11});
  int paired = 0;
  for (const auto& id : s.ids) {
    const DecodedClip clip = decode_clip(s.dir / ("videos/" + id + ".webm"));
    const std::vector<FrameMasks> every = grabcut.all_masks(id, clip.frames, &boxes.at(id));
    ClipMasks lazy(grabcut, id, clip.frames, &boxes.at(id));
    const PairingResult a = pair_frames(id, clip.frames, every, sift),
                        b = pair_frames(id, clip.frames, lazy, sift);
    ASSERT_EQ(a.ok, b.ok) << id;
    EXPECT_EQ(a.reason, b.reason) << id;
    EXPECT_EQ(a.period_first, b.period_first) << id;
    EXPECT_EQ(a.period_last, b.period_last) << id;
    EXPECT_EQ(a.ref_frame, b.ref_frame) << id;
    EXPECT_EQ(a.hoi_frame, b.hoi_frame) << id;
    EXPECT_EQ(a.candidates, b.candidates) << id;
    EXPECT_EQ(a.angle_deg, b.angle_deg) << id;
    EXPECT_EQ(a.iou, b.iou) << id;
    EXPECT_EQ(a.period_iou, b.period_iou) << id;
    if (a.ok) {
      EXPECT_EQ(cv::countNonZero(a.inpaint_mask != b.inpaint_mask), 0) << id;
      ++paired;
      const double iou = mask_iou(a.inpaint_mask > 0, read_mask(id, a.hoi_frame, "object_amodal"));
      RecordProperty(id + "_inpaint_iou_grabcut", std::to_string(iou));
      std::printf("[ info ] %s: IoU(M_inpaint, GT object) with GrabCut masks = %.3f\n", id.c_str(),
                  iou);
      EXPECT_GT(iou, 0.3) << id;  // a stand-in: reported, loosely bounded
    } else {
      std::printf("[ info ] %s: no pair with GrabCut masks: %s\n", id.c_str(), a.reason.c_str());
    }
    EXPECT_LT(b.masks_computed, static_cast<int>(clip.frames.size()))
        << id << ": half the masks of the clip or fewer";
    EXPECT_EQ(b.masks_computed, lazy.masks_computed());
    for (int t = 0; t < static_cast<int>(clip.frames.size()); ++t) {
      if (lazy.may_touch(t, PairingSettings{}.dilate_px)) continue;
      cv::Mat h, o;
      cv::dilate(every[static_cast<std::size_t>(t)].hand, h, kernel);
      cv::dilate(every[static_cast<std::size_t>(t)].object, o, kernel);
      EXPECT_EQ(cv::countNonZero(h & o), 0)
          << id << " frame " << t << " was skipped but its masks touch";
    }
  }
  EXPECT_GE(paired, 2);
}

// The per-clip index reads the same boxes as parsing the whole file.
TEST(Annotations, SomethingElseIndexReadsWhatTheWholeFileHolds) {
  const auto& s = synth();
  const auto whole = read_something_else(s.dir / "boxes.json");
  const SomethingElseIndex index(s.dir / "boxes.json");
  ASSERT_EQ(index.size(), whole.size());
  for (const auto& [id, clip] : whole) {
    const auto got = index.find(id);
    ASSERT_TRUE(got) << id;
    ASSERT_EQ(got->frames.size(), clip.frames.size()) << id;
    for (std::size_t f = 0; f < clip.frames.size(); ++f) {
      EXPECT_EQ(got->frames[f].index, clip.frames[f].index);
      ASSERT_EQ(got->frames[f].boxes.size(), clip.frames[f].boxes.size());
      for (std::size_t b = 0; b < clip.frames[f].boxes.size(); ++b) {
        const auto &x = got->frames[f].boxes[b], &y = clip.frames[f].boxes[b];
        EXPECT_EQ(x.category, y.category);
        EXPECT_EQ(std::make_tuple(x.x1, x.y1, x.x2, x.y2), std::make_tuple(y.x1, y.y1, y.x2, y.y2));
      }
    }
  }
}

// Angle of a known affine warp of box.png recovered from SIFT matches within 0.5 degrees.
TEST(O2hoiPairing, RecoversTheRotationOfAKnownWarp) {
  const cv::Mat box = cv::imread(test::open_data_dir() + "images/box.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(box.empty());
  for (double angle : {-12.0, 3.0, 25.0}) {
    const cv::Mat A = cv::getRotationMatrix2D({box.cols / 2.0f, box.rows / 2.0f}, angle, 0.9);
    cv::Mat warped;
    cv::warpAffine(box, warped, A, box.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, {40, 40, 40});
    const cv::Mat all(box.size(), CV_8U, cv::Scalar(255));
    const Correspondences c = SiftMatcher().match("box", 0, box, all, 1, warped, all);
    ASSERT_GT(c.ref.size(), 20u);
    cv::Mat inliers;
    const cv::Mat E = cv::estimateAffine2D(c.ref, c.other, inliers, cv::RANSAC, 3);
    // getRotationMatrix2D's positive angle is counter-clockwise on screen (y down): -angle here.
    EXPECT_NEAR(affine_rotation_deg(E), -angle, 0.5) << angle;
    EXPECT_NEAR(affine_rotation_deg(A), -angle, 1e-9);
  }
}

// A plain object (smooth shading, no blobs or corners for SIFT) lifted and turned by a known affine
// while a "hand" hides part of it: SIFT finds too few matches in every frame of contact, and
// the dense ECC alignment recovers the warp (ecc_affine.hpp).
TEST(O2hoiPairing, APlainObjectIsPairedByTheDenseAlignment) {
  const cv::Size size(160, 120);
  const cv::Point2d c(70, 62);
  cv::Mat object0(size, CV_8UC3, cv::Scalar(40, 40, 40)), mask0(size, CV_8U, cv::Scalar(0));
  cv::ellipse(mask0, cv::Point(70, 62), {32, 20}, 15, 0, 360, 255, cv::FILLED);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      if (mask0.at<uchar>(y, x)) {
        const double u = x - c.x, w = y - c.y;
        const double v = 110 + 45 * std::sin(0.09 * u) * std::cos(0.12 * w) + 0.6 * u;
        object0.at<cv::Vec3b>(y, x) = cv::Vec3b::all(cv::saturate_cast<uchar>(v));
      }
  // The lift: up 9 px, right 6 px, turned 7 degrees about the object's centre.
  cv::Mat truth = cv::getRotationMatrix2D(c, 7.0, 1.0);
  truth.at<double>(0, 2) += 6, truth.at<double>(1, 2) -= 9;
  std::vector<cv::Mat> frames;
  std::vector<FrameMasks> masks;
  for (int t = 0; t < 6; ++t) {
    FrameMasks m{cv::Mat(size, CV_8U, cv::Scalar(0)), mask0.clone()};
    cv::Mat frame = object0.clone();
    if (t >= 2) {
      cv::Mat moved;
      cv::warpAffine(object0, moved, truth, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                     cv::Scalar::all(40));
      cv::warpAffine(mask0, m.object, truth, size, cv::INTER_NEAREST);
      frame = moved;
      // The hand over the object's right end.
      const cv::Rect hand(92, 30, 26, 40);
      frame(hand).setTo(cv::Scalar(170, 150, 200));
      m.hand(hand).setTo(255);
      m.object(hand).setTo(0);
    }
    frames.push_back(frame);
    masks.push_back(m);
  }
  const SiftMatcher sift;
  PairingSettings without;
  without.ecc_fallback = false;
  const PairingResult none = pair_frames("plain", frames, masks, sift, without);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("too few correspondences"), std::string::npos) << none.reason;
  const PairingResult r = pair_frames("plain", frames, masks, sift);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(r.dense_fallback);
  EXPECT_EQ(r.ref_frame, 1);
  EXPECT_GE(r.hoi_frame, 2);
  // The reference box's corners land within a pixel of where the true warp puts them.
  const cv::Rect box = cv::boundingRect(mask0);
  for (const cv::Point2d p :
       {cv::Point2d(box.tl()), cv::Point2d(box.br()), cv::Point2d(box.x, box.y + box.height),
        cv::Point2d(box.x + box.width, box.y)}) {
    const cv::Mat h = (cv::Mat_<double>(3, 1) << p.x, p.y, 1);
    const cv::Mat want = truth * h, got = r.affine_hoi * h;
    EXPECT_LT(cv::norm(want - got), 1.0) << p;
  }
  EXPECT_NEAR(affine_rotation_deg(r.affine_hoi), -7.0, 0.5);
  // A frame of an unrelated scene does not align.
  cv::Mat noise(size, CV_8UC3);
  cv::randu(noise, 0, 255);
  EXPECT_FALSE(ecc_affine(frames[1], mask0, noise, masks[2].object));
}

// The bench's clip 10 (synth-clips: a lift of the bundled horse in front of building.jpg): the
// horse is about 700 pixels and the gripping hand hides 18-63 % of it while they touch. SIFT
// finds too few matches, and ECC started from the masks' centroids fails in every frame (the
// visible part's centroid is 5-12 px from the whole horse's). Started from the mask fit, which
// lets the hand's pixels hide the object (ecc_affine.hpp), the dense alignment pairs the clip,
// and M_inpaint covers the true, unoccluded object at the chosen frame.
TEST(O2hoiPairing, AHalfHiddenSmallObjectIsPairedFromTheMaskFit) {
  const ObjectMesh& horse = horse_mesh();
  const HandModel& hand = webxr_right_hand();
  SyntheticClipSettings set;
  set.action = "lift";
  set.frames = 24;
  set.seed = 10;
  const SyntheticClip clip = render_synthetic_clip(
      horse, "horse", hand, cv::imread(test::open_data_dir() + "images/building.jpg"), set);
  std::vector<FrameMasks> masks;
  for (std::size_t t = 0; t < clip.frames.size(); ++t)
    masks.push_back({clip.hand_masks[t], clip.object_masks[t]});
  const SiftMatcher sift;
  PairingSettings without;
  without.ecc_fallback = false;
  const PairingResult none = pair_frames("horse-lift", clip.frames, masks, sift, without);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("too few correspondences"), std::string::npos) << none.reason;
  const PairingResult r = pair_frames("horse-lift", clip.frames, masks, sift);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(r.dense_fallback);
  EXPECT_GE(r.hoi_frame, clip.contact_first);
  EXPECT_LE(r.hoi_frame, clip.contact_last);
  const auto hoi = static_cast<std::size_t>(r.hoi_frame);
  const double hidden = 1 - static_cast<double>(cv::countNonZero(clip.object_masks[hoi])) /
                                cv::countNonZero(clip.object_amodal[hoi]);
  const double iou = mask_iou(r.inpaint_mask > 0, clip.object_amodal[hoi] > 0);
  std::fprintf(stderr, "frame %d, %.0f %% hidden, M_inpaint IoU %.3f, %zu candidates\n",
               r.hoi_frame, 100 * hidden, iou, r.candidates.size());
  EXPECT_GE(iou, 0.8);
  // The start against the truth: the whole (amodal) object's move from the reference frame,
  // centroid to centroid, in every frame of the period. The visible part's centroid is pulled
  // off it by the hand; the mask fit lands within 2 px (the horse turns a little as it lifts).
  auto centre = [](const cv::Mat& m) {
    const cv::Moments mo = cv::moments(m, true);
    return cv::Point2d(mo.m10 / mo.m00, mo.m01 / mo.m00);
  };
  const auto ref = static_cast<std::size_t>(r.ref_frame);
  double worst_fit = 0, worst_centroid = 0;
  for (int t = r.period_first; t <= r.period_last; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const cv::Point2d truth = centre(clip.object_amodal[i]) - centre(clip.object_amodal[ref]);
    const cv::Point2d fit = mask_fit_translation(masks[ref].object, masks[i].object, masks[i].hand);
    const cv::Point2d by_centroid = centre(masks[i].object) - centre(masks[ref].object);
    worst_fit = std::max(worst_fit, cv::norm(fit - truth));
    worst_centroid = std::max(worst_centroid, cv::norm(by_centroid - truth));
  }
  std::fprintf(stderr, "start error, worst frame: mask fit %.1f px, centroids %.1f px\n", worst_fit,
               worst_centroid);
  EXPECT_LE(worst_fit, 2.0);
  EXPECT_GE(worst_centroid, 4.0);
}

TEST(O2hoiPairing, GrafPairRotationMatchesItsHomography) {
  // OpenCV's graf1/graf3 with the ground-truth homography H1to3p: the rotation of the affine
  // fitted to the SIFT inliers matches the rotation of H's own best affine fit over those
  // points within 0.5 degrees.
  const cv::Mat a = cv::imread(test::open_data_dir() + "images/graf1.png"),
                b = cv::imread(test::open_data_dir() + "images/graf3.png");
  cv::FileStorage fs(test::open_data_dir() + "images/H1to3p.xml", cv::FileStorage::READ);
  cv::Mat H;
  fs["H13"] >> H;
  ASSERT_FALSE(H.empty());
  const cv::Mat all(a.size(), CV_8U, cv::Scalar(255));
  const Correspondences c = SiftMatcher().match("graf", 0, a, all, 1, b, all);
  ASSERT_GT(c.ref.size(), 50u);
  cv::Mat inliers;
  const cv::Mat E = cv::estimateAffine2D(c.ref, c.other, inliers, cv::RANSAC, 3);
  std::vector<cv::Point2f> src, dst;
  for (std::size_t i = 0; i < c.ref.size(); ++i)
    if (inliers.at<uchar>(static_cast<int>(i))) src.push_back(c.ref[i]);
  cv::perspectiveTransform(src, dst, H);
  const cv::Mat G = cv::estimateAffine2D(src, dst, cv::noArray(), cv::LMEDS);
  EXPECT_NEAR(affine_rotation_deg(E), affine_rotation_deg(G), 0.5);
}

TEST(ClipFilter, CountsOnAHandBuiltFixture) {
  test::TempDir dir;
  auto box = [](double x1, double y1, double x2, double y2, const char* cat) {
    return nlohmann::json{{"box2d", {{"x1", x1}, {"y1", y1}, {"x2", x2}, {"y2", y2}}},
                          {"category", cat}};
  };
  auto frames = [&](std::vector<std::vector<nlohmann::json>> per) {
    nlohmann::json f = nlohmann::json::array();
    for (std::size_t i = 0; i < per.size(); ++i)
      f.push_back({{"name", "v/" + std::to_string(1000 + i + 1).substr(1) + ".jpg"},
                   {"nr_instances", per[i].size()},
                   {"labels", per[i]}});
    return f;
  };
  const auto cup = box(100, 100, 160, 150, "cup"), hand_far = box(10, 10, 40, 40, "hand"),
             hand_on = box(150, 120, 200, 180, "hand");
  nlohmann::json j;
  // Passes everything: object-only frames, then three frames with the hand on the cup.
  j["good"] = frames({{cup}, {cup, hand_far}, {cup, hand_on}, {cup, hand_on}, {cup, hand_on}});
  j["two_hands"] = frames({{cup, hand_far, hand_on}});                         // stops at step 2
  j["two_objects"] = frames({{cup, hand_far, box(10, 150, 60, 200, "pen")}});  // step 3
  j["tiny"] = frames({{box(100, 100, 110, 108, "bead"), hand_far}});           // step 4
  j["huge"] = frames({{box(0.5, 0.5, 310, 230, "box"), hand_far}});            // step 5
  j["never_touches"] = frames({{cup, hand_far}, {cup, hand_far}, {cup, hand_far}});  // step 6
  j["always_touching"] = frames({{cup, hand_on}, {cup, hand_on}, {cup, hand_on}});   // step 6
  j["bad_box"] = frames({{box(100, 100, 90, 150, "cup")}});            // x2 < x1: step 1
  j["hand_outside"] = frames({{cup, box(300, 10, 340, 40, "hand")}});  // beyond 320 px: step 1
  j["object_outside"] = frames({{box(-30, 100, 40, 150, "cup"), hand_far}});  // step 1
  std::ofstream(dir / "boxes.json") << j.dump();
  const auto clips = read_something_else(dir / "boxes.json");
  std::map<std::string, int> passed;
  for (const auto& [id, c] : clips) passed[id] = filter_clip(&c, 320, 240).passed;
  passed["no_boxes"] = filter_clip(nullptr, 320, 240).passed;
  EXPECT_EQ(passed["good"], 6);
  EXPECT_EQ(passed["two_hands"], 1);
  EXPECT_EQ(passed["two_objects"], 2);
  EXPECT_EQ(passed["tiny"], 3);
  EXPECT_EQ(passed["huge"], 4);
  EXPECT_EQ(passed["never_touches"], 5);
  EXPECT_EQ(passed["always_touching"], 5);
  EXPECT_EQ(passed["bad_box"], 0);
  EXPECT_EQ(passed["no_boxes"], 0);
  EXPECT_EQ(passed["hand_outside"], 0);
  EXPECT_EQ(passed["object_outside"], 0);
  const ClipVerdict outside = filter_clip(&clips.at("hand_outside"), 320, 240);
  EXPECT_NE(outside.reason.find(
                "box of hand (300.0, 10.0)-(340.0, 40.0) outside the 320x240 image in frame 0"),
            std::string::npos)
      << outside.reason;
  EXPECT_NE(clips.at("bad_box").error.find("x2 <= x1"), std::string::npos)
      << clips.at("bad_box").error;
}

TEST(Annotations, ActionGroupsAreCompleteAndCaptionsFillSlots) {
  const ActionGroups g(kSrc + "/data/action_groups.json");
  EXPECT_EQ(g.size(), 92u);  // every label of the paper's table
  EXPECT_EQ(g.group_of("Pushing [something] from right to left").value(), "Pushing");
  EXPECT_EQ(g.group_of("Stacking [number of] [something]").value(), "Stacking");
  EXPECT_EQ(
      g.group_of("[Something] colliding with [something] and both are being deflected").value(),
      "Pushing");
  EXPECT_FALSE(g.group_of("Dancing with [something]").has_value());
  EXPECT_EQ(short_caption("Putting [something] into [something]", {"a pen", "a cup"}),
            "Putting a pen into a cup");
  EXPECT_THROW(short_caption("Putting [something] into [something]", {"a pen"}),
               std::invalid_argument);
}

TEST(Construct, BadInputsBecomeFailuresAndTheRunGoesOn) {
  const auto& s = synth();
  test::TempDir dir;
  fs::create_directories(dir / "videos");
  fs::copy_file(s.dir / ("videos/" + s.ids[0] + ".webm"), dir / "videos/good.webm");
  fs::copy_file(s.dir / ("videos/" + s.ids[0] + ".webm"), dir / "videos/nobox.webm");
  fs::copy_file(s.dir / ("videos/" + s.ids[0] + ".webm"), dir / "videos/badjson.webm");
  std::ofstream(dir / "videos/corrupt.webm") << std::string(5000, 'x');
  fs::copy_file(s.dir / ("videos/" + s.ids[0] + ".webm"), dir / "videos/short.webm");
  // Labels: the good clip, one with corrupt bytes, one without boxes, one with wrong JSON types,
  // and two malformed entries.
  nlohmann::json labels = nlohmann::json::array();
  for (const char* id : {"good", "corrupt", "nobox", "badjson", "short"})
    labels.push_back({{"id", id},
                      {"label", "Pushing bunny from right to left"},
                      {"template", "Pushing [something] from right to left"},
                      {"placeholders", {"bunny"}}});
  labels.push_back({{"id", 5}});
  labels.push_back("not an object");
  std::ofstream(dir / "labels.json") << labels.dump();
  std::ifstream in(s.dir / "boxes.json");
  const auto all = nlohmann::json::parse(in);
  nlohmann::json boxes;
  boxes["good"] = all[s.ids[0]];
  boxes["corrupt"] = all[s.ids[0]];
  boxes["badjson"] = {{{"name", "badjson/0001.jpg"}, {"labels", 5}}};
  boxes["short"] = all[s.ids[0]];  // the boxes name one more frame than the video has
  boxes["short"].push_back(boxes["short"].back());
  boxes["short"].back()["name"] = "short/0049.jpg";
  std::ofstream(dir / "boxes.json") << boxes.dump();
  ConstructOptions o;
  o.input_dir = dir.path();
  o.store_dir = dir / "store";
  o.action_groups = kSrc + "/data/action_groups.json";
  o.run.progress = false;
  const ConstructResult r = construct(o);
  EXPECT_EQ(r.labelled, 5u);
  EXPECT_EQ(r.label_errors.size(), 2u);
  EXPECT_EQ(r.written, 5u);
  EXPECT_EQ(r.paired, 1u);
  EXPECT_EQ(r.failed, 4u);
  EXPECT_TRUE(fs::exists(dir / "store/construct_report.json"));
  StoreReader reader(dir / "store", component_catalog());
  std::map<std::string, std::string> why;
  for (EntityId id : reader.ids()) {
    EntityRecord e(id);
    reader.read(id, e);
    why[e.find<ClipMeta>()->video_id] = e.find<Failure>() ? e.find<Failure>()->message : "";
    if (const Failure* f = e.find<Failure>()) {  // every failure carries its category
      EXPECT_TRUE(f->category == kClipFiltered || f->category == kNoO2hoiPair ||
                  f->category == kOtherFailure)
          << e.find<ClipMeta>()->video_id << ": '" << f->category << "'";
    }
    if (!e.find<Failure>()) {
      EXPECT_EQ(e.find<ClipMeta>()->action_group, "Pushing");
      EXPECT_EQ(e.find<ClipMeta>()->label, "Pushing bunny from right to left");
      EXPECT_FALSE(e.find<FramePair>()->ref_png.empty());
      EXPECT_FALSE(e.find<Masks>()->inpaint_png.empty());
    }
  }
  EXPECT_EQ(why["good"], "");
  EXPECT_NE(why["corrupt"].find("cannot open"), std::string::npos) << why["corrupt"];
  EXPECT_NE(why["nobox"].find("no Something-Else boxes"), std::string::npos) << why["nobox"];
  EXPECT_NE(why["badjson"].find("'labels' missing or not a list"), std::string::npos)
      << why["badjson"];
  EXPECT_NE(why["short"].find("boxes annotate frame 49, the video has 48 frames"),
            std::string::npos)
      << why["short"];
  // Resume: nothing new to do, nothing lost.
  o.run.resume = true;
  const ConstructResult again = construct(o);
  EXPECT_EQ(again.skipped, 5u);
  EXPECT_EQ(again.written, 0u);
}

TEST(Construct, RealVideoWithoutHandsIsFilteredWithAReason) {
  const std::string vtest = test::open_data_dir() + "videos/vtest.avi";
  const DecodedClip clip = decode_clip(vtest, 60);  // a real video nobody here made
  EXPECT_EQ(clip.frames.size(), 60u);
  EXPECT_EQ(clip.width, 768);
  test::TempDir dir;
  fs::create_directories(dir / "videos");
  fs::create_symlink(vtest, dir / "videos/vtest.avi");
  std::ofstream(dir / "labels.json")
      << R"([{"id": "vtest", "label": "Moving person", "template": "Moving [something] up", "placeholders": ["person"]}])";
  std::ofstream(dir / "boxes.json")
      << R"({"vtest": [{"name": "vtest/0001.jpg", "nr_instances": 1, "labels": [{"box2d": {"x1": 300, "y1": 200, "x2": 340, "y2": 330}, "category": "person"}]}]})";
  ConstructOptions o;
  o.input_dir = dir.path();
  o.store_dir = dir / "store";
  o.action_groups = kSrc + "/data/action_groups.json";
  o.run.progress = false;
  const ConstructResult r = construct(o);
  EXPECT_EQ(r.written, 1u);
  EXPECT_EQ(r.failed, 1u);
  EXPECT_EQ(r.remaining[0], 1u);  // annotated
  EXPECT_EQ(r.remaining[1], 0u);  // but no hand
  StoreReader reader(dir / "store", component_catalog());
  EntityRecord e(reader.ids()[0]);
  reader.read(e.id(), e);
  ASSERT_NE(e.find<Failure>(), nullptr);
  EXPECT_NE(e.find<Failure>()->message.find("single hand: no hand in any frame"), std::string::npos)
      << e.find<Failure>()->message;
  // The step is a field, not text to parse.
  EXPECT_EQ(e.find<Failure>()->system, "select_clip");
  EXPECT_EQ(e.find<Failure>()->category, kClipFiltered);
  const auto detail = nlohmann::json::parse(e.find<Failure>()->detail);
  EXPECT_EQ(detail["step"], 2);
  EXPECT_EQ(detail["passed"], 1);
  EXPECT_EQ(detail["step_name"], kClipFilterStepNames[1]);
  EXPECT_EQ(filter_steps_passed(e.find<Failure>()), 1);
  // A failure of any other kind passed the whole filter; a filter failure without the field
  // (not one select_clip wrote) counts as passing none, never as a crash.
  EXPECT_EQ(filter_steps_passed(nullptr), kClipFilterSteps);
  const Failure other{"pair_o2hoi", "FramePair", "no pair", "", "{}"};
  EXPECT_EQ(filter_steps_passed(&other), kClipFilterSteps);
  const Failure bare{"select_clip", "ClipMeta", "filtered out at step 3 with no passed word",
                     kClipFiltered, "{}"};
  EXPECT_EQ(filter_steps_passed(&bare), 0);
  EXPECT_EQ(e.find<ClipMeta>()->action_group, "Moving");
}

TEST(Construct, SameStoreForOneAndTwoThreads) {
  const auto& s = synth();
  test::TempDir out;
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  for (int threads : {1, 2}) {
    ConstructOptions o;
    o.input_dir = s.dir.path();
    o.store_dir = out / ("store" + std::to_string(threads));
    o.action_groups = kSrc + "/data/action_groups.json";
    o.run.threads = threads;
    o.run.progress = false;
    o.contact_sheets_dir = out / ("sheets" + std::to_string(threads));
    const ConstructResult r = construct(o);
    EXPECT_EQ(r.paired, s.ids.size());
    EXPECT_EQ(r.remaining[5], s.ids.size());
    EXPECT_TRUE(fs::exists(out / ("sheets" + std::to_string(threads) + "/" + s.ids[0] + ".png")));
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string compared;
  EXPECT_EQ(
      test::run_python("compare_stores.py", (out / "store1") + " " + (out / "store2"), &compared),
      0)
      << compared;
}

// A clip written alone (first_clip) is the clip of a run from 0: every file of its ground truth,
// masks and adapter inputs equal byte for byte (the video's encoder is left out).
TEST(SyntheticClips, AClipWrittenAloneIsTheSameClip) {
  const auto& s = synth();
  test::TempDir out;
  SyntheticDatasetOptions o = SynthSet::options();
  o.out_dir = out.path();
  o.first_clip = 3;
  o.clips = 1;
  ASSERT_EQ(write_synthetic_dataset(o), std::vector<std::string>{"synth-00003"});
  ASSERT_EQ(s.ids.at(3), "synth-00003");
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int compared = 0;
  for (const auto& f : fs::recursive_directory_iterator(out.path())) {
    const fs::path rel = fs::relative(f.path(), out.path());
    const std::string top = rel.begin()->string();
    if (!f.is_regular_file() || top == "videos" || top == "labels.json" || top == "boxes.json")
      continue;
    EXPECT_NE(rel.string().find("synth-00003"), std::string::npos) << rel;
    ASSERT_TRUE(fs::exists(s.dir / rel.string())) << rel;
    EXPECT_EQ(bytes(f.path()), bytes(s.dir / rel.string())) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 3 * o.clip.frames);  // the masks of every frame, at least
  o.first_clip = -1;
  EXPECT_THROW(write_synthetic_dataset(o), std::invalid_argument);
}

// The generalized winding number of a closed mesh at p (Jacobson et al. 2013, the solid angles
// of its triangles by Van Oosterom and Strackee's formula, over 4 pi): about 1 inside, about 0
// outside. A reference independent of InsideTest's ray parity and of MeshDistance's
// pseudonormals: it sums every triangle, nothing is bucketed or welded.
double winding_number(const ObjectMesh& m, const Eigen::Vector3d& p) {
  double w = 0;
  for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)).cast<double>().transpose() - p;
    const Eigen::Vector3d b = m.vertices.row(m.faces(f, 1)).cast<double>().transpose() - p;
    const Eigen::Vector3d c = m.vertices.row(m.faces(f, 2)).cast<double>().transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)),
                        la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return w / (4 * M_PI);
}

// A lift grips the horse with the fingers under its belly. The hand came and went along a
// straight line with that grip, so the frames either side of the contact dragged the fingers
// through the body: 34 hand vertices, 7.1 mm deep, in the frame the O2HOI pairing then chose
// (the README's clips 10 and 22). No frame's true hand may reach deeper than the grip's 2 mm.
TEST(SyntheticClips, TheTrueHandNeverPassesThroughTheObject) {
  const ObjectMesh& horse = horse_mesh();
  const HandModel& hand = webxr_right_hand();
  SyntheticClipSettings set;
  set.action = "lift";
  set.width = 80, set.height = 60;  // the hand's path does not depend on the image size
  const SyntheticClip clip = render_synthetic_clip(
      horse, "horse", hand, cv::Mat(60, 80, CV_8UC3, cv::Scalar(90, 90, 90)), set);
  ASSERT_GE(clip.contact_first, 1);
  const ObjectMesh sealed = seal_mesh(clip.object);
  const MeshDistance surface(sealed.vertices.cast<double>(), sealed.faces);
  for (int t = clip.contact_first - 3; t <= clip.contact_last + 3; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const HandPose pose = pose_hand(hand, clip.hand[i]);
    double deepest = 0;
    int inside = 0;
    for (Eigen::Index v = 0; v < pose.vertices.rows(); ++v) {
      // In the object's rest frame.
      const Eigen::Vector3d p =
          clip.object_rotation[i].transpose() *
          (pose.vertices.row(v).cast<double>().transpose() - clip.object_offset_m[i]);
      const double d = surface.closest(p).distance;
      if (d > 0.02 || winding_number(sealed, p) < 0.5) continue;  // far or outside
      deepest = std::max(deepest, d), ++inside;
    }
    EXPECT_LE(deepest, 2.2e-3) << "frame " << t << ": " << inside << " hand vertices inside";
  }
}

// The truth obeys the scene: no frame's hand is under the table top (y = 0) by more than 1 mm,
// for pushes, spins and pokes of every bundled mesh (a push against a low object's side once
// put 54-61 % of the hand under the table, up to 10.8 cm), and the hand still touches the object.
// The lowest point is recomputed here from the stored parameters.
TEST(SyntheticClips, TheTrueHandNeverGoesUnderTheTable) {
  const HandModel& hand = webxr_right_hand();
  MeshLoadSettings load;
  load.drop_degenerate_faces = true;  // as synth-clips loads them
  int clips = 0;
  // Under the sanitizers the grip searches of the nine clips took 220 s: there, the bunny alone
  // (the mesh whose pushes need the most tilt).
  std::vector<std::string> meshes = open_clip_meshes();
  if (FREEHOI_SANITIZED) meshes.resize(1);
  for (const std::string& mesh : meshes) {
    const ObjectMesh object = load_mesh_file(mesh, load);
    // Lifts are not covered: the horse lift's fingers reach 13 mm into the table under its
    // belly (synthetic_clip.hpp).
    for (const char* action : {"push", "spin", "poke"}) {
      SyntheticClipSettings set;
      set.action = action;
      set.width = 80, set.height = 60, set.frames = 24;
      const SyntheticClip clip = render_synthetic_clip(
          object, "thing", hand, cv::Mat(60, 80, CV_8UC3, cv::Scalar(90, 90, 90)), set);
      const std::string what = mesh + " " + action;
      EXPECT_GE(clip.contact_first, 0) << what << ": the grip no longer touches";
      for (std::size_t t = 0; t < clip.hand.size(); ++t) {
        const float lowest = pose_hand(hand, clip.hand[t]).vertices.col(1).minCoeff();
        EXPECT_GE(lowest, -1e-3f) << what << ", frame " << t;
      }
      ++clips;
    }
  }
  EXPECT_EQ(clips, 3 * static_cast<int>(meshes.size()));
}

// The keypoint file marks what the truth hides: a joint the object or table hides from the camera
// (SyntheticClip::joint_hidden, from the rendered depth) gets OpenPose confidence 0.2, a visible
// one 0.9; and in a push clip some joint is hidden in some frame.
TEST(SyntheticClips, HiddenJointsGetLowConfidenceInTheKeypointFiles) {
  const test::TempDir dir;
  SyntheticDatasetOptions o;
  o.out_dir = dir.path();
  o.clips = 2;  // push, then poke
  o.clip.width = 160, o.clip.height = 120, o.clip.frames = 24;
  o.video_extension = ".avi";
  const std::vector<std::string> ids = synth_clips(o);
  int hidden = 0, checked = 0;
  for (const std::string& id : ids) {
    const nlohmann::json gt = nlohmann::json::parse(std::ifstream(dir / ("gt/" + id + ".json")));
    for (std::size_t t = 0; t < gt["per_frame"].size(); ++t) {
      char name[96];
      std::snprintf(name, sizeof name, "/openpose/%s/%s_%012zu_keypoints.json", id.c_str(),
                    id.c_str(), t);
      std::ifstream f(dir.path() + name);
      if (!f) continue;  // no visible hand in this frame
      const nlohmann::json k = nlohmann::json::parse(f)["people"][0]["hand_right_keypoints_2d"];
      for (int j = 0; j < 21; ++j) {
        const bool h = gt["per_frame"][t]["joints_hidden"][static_cast<std::size_t>(j)];
        EXPECT_DOUBLE_EQ(k[static_cast<std::size_t>(3 * j + 2)].get<double>(), h ? 0.2 : 0.9)
            << id << " frame " << t << " joint " << j;
        hidden += h, ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_GT(hidden, 0) << "no joint hidden in any frame of a push and a poke";
}

// The realistic profile's files carry the real tools' errors, against the oracle's from the
// same clip (same seed): HaMeR's focal convention 5000/256 * max(W, H) with the hand's depth
// scaled to match it and prior betas; no depth maps; SAM2-like masks a few pixels off the truth
// (IoU well above a wrong mask's, below 1); a smoothed, rescaled mesh with the same topology; a
// degraded video.
TEST(SyntheticClips, RealisticInputsCarryTheToolsErrors) {
  const test::TempDir dir;
  auto make = [&](const char* profile) {
    SyntheticDatasetOptions o;
    o.out_dir = dir / profile;
    o.clips = 1;  // a push
    o.clip.frames = 24;
    o.video_extension = ".avi";
    o.inputs = input_profile(profile);
    synth_clips(o);
    return o.out_dir + "/";
  };
  const std::string oracle = make("oracle"), real = make("realistic");
  const std::string id = "synth-00000";
  auto json = [](const std::string& f) { return nlohmann::json::parse(std::ifstream(f)); };
  const nlohmann::json ho = json(oracle + "hamer/" + id + ".json")["frames"],
                       hr = json(real + "hamer/" + id + ".json")["frames"];
  ASSERT_EQ(ho.size(), hr.size());
  ASSERT_GT(ho.size(), 5u);
  const double f_true = ho[0]["scaled_focal_length"];
  EXPECT_NEAR(f_true, 289.7, 0.1);
  for (std::size_t i = 0; i < hr.size(); ++i) {
    EXPECT_DOUBLE_EQ(hr[i]["scaled_focal_length"].get<double>(), 5000.0 / 256.0 * 320);
    for (const auto& b : hr[i]["betas"]) EXPECT_EQ(b.get<double>(), 0.0);
    // Depth scaled by HaMeR's focal over the true one, within the depth error (8 % sd).
    const double ratio =
        hr[i]["pred_cam_t_full"][2].get<double>() / ho[i]["pred_cam_t_full"][2].get<double>();
    EXPECT_NEAR(ratio, 5000.0 / 256.0 * 320 / f_true, 0.35 * 5000.0 / 256.0 * 320 / f_true)
        << "frame " << i;
  }
  EXPECT_TRUE(std::filesystem::exists(oracle + "depth/" + id));
  EXPECT_FALSE(std::filesystem::exists(real + "depth/" + id));
  // Masks: the oracle's are the truth; the realistic ones near it.
  double iou_sum = 0;
  int n = 0;
  for (int t = 0; t < 24; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "/%05d_object.png", t);
    const cv::Mat truth = cv::imread(oracle + "gt/masks/" + id + name, cv::IMREAD_GRAYSCALE) > 0;
    EXPECT_EQ(cv::countNonZero(
                  truth != (cv::imread(oracle + "masks/" + id + name, cv::IMREAD_GRAYSCALE) > 0)),
              0);
    const cv::Mat seen = cv::imread(real + "masks/" + id + name, cv::IMREAD_GRAYSCALE) > 0;
    const int uni = cv::countNonZero(truth | seen);
    if (uni == 0) continue;
    iou_sum += static_cast<double>(cv::countNonZero(truth & seen)) / uni, ++n;
  }
  ASSERT_GT(n, 0);
  EXPECT_GT(iou_sum / n, 0.75);
  EXPECT_LT(iou_sum / n, 0.99);
  // The mesh: same vertex count, moved.
  MeshLoadSettings load;
  const ObjectMesh mo = load_mesh_file(oracle + "meshes/" + id + ".obj", load),
                   mr = load_mesh_file(real + "meshes/" + id + ".obj", load);
  ASSERT_EQ(mo.vertices.rows(), mr.vertices.rows());
  const double moved = (mo.vertices - mr.vertices).rowwise().norm().mean();
  const double size = (mo.vertices.colwise().maxCoeff() - mo.vertices.colwise().minCoeff()).norm();
  EXPECT_GT(moved, 0.005 * size);
  EXPECT_LT(moved, 0.2 * size);
  // The video: the same scene, degraded.
  const DecodedClip a = decode_clip(oracle + "videos/" + id + ".avi", 1),
                    b = decode_clip(real + "videos/" + id + ".avi", 1);
  ASSERT_FALSE(a.frames.empty() || b.frames.empty());
  const cv::Mat &fa = a.frames[0], &fb = b.frames[0];
  const double diff = cv::norm(fa, fb, cv::NORM_L1) / static_cast<double>(fa.total() * 3);
  EXPECT_GT(diff, 1.0);
  EXPECT_LT(diff, 40.0);
}

}  // namespace
}  // namespace freehoi
