#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "systems/hand/hand_parts.hpp"
#include "systems/render/previews.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

const std::string kHandDir = test::source_dir() + "/data/open/hand/";

TEST(HandParts, EveryPartIsPresentOnBothBuiltInHands) {
  for (const char* file : {"right.glb", "left.glb"}) {
    const HandModel h = load_webxr_hand(kHandDir + file);
    const std::vector<int> labels = label_hand_parts(h);
    ASSERT_EQ(labels.size(), static_cast<std::size_t>(h.num_vertices()));
    std::array<int, 17> count{};
    for (int l : labels) {
      ASSERT_GE(l, 0);
      ASSERT_LT(l, 17);
      ++count[static_cast<std::size_t>(l)];
    }
    for (int p = 0; p < 17; ++p)
      EXPECT_GT(count[static_cast<std::size_t>(p)], 10)
          << file << " " << kHandPartNames[static_cast<std::size_t>(p)];
    // Fingertip keypoint vertices sit on their finger's distal segment (pad or nail).
    for (int f = 0; f < 5; ++f) {
      const int l = labels[static_cast<std::size_t>(h.tip_vertices[static_cast<std::size_t>(f)])];
      EXPECT_TRUE(l == f || l == 5 + f) << file << " finger " << f << " label " << l;
    }
  }
}

TEST(HandParts, LeftHandIsLabelledAsTheMirrorOfTheRight) {
  // The WebXR left hand is (nearly) the right one mirrored, vertex for vertex: a side error in
  // the palmar direction would swap pads and nails on one of them.
  const HandModel r = load_webxr_hand(kHandDir + "right.glb"),
                  l = load_webxr_hand(kHandDir + "left.glb");
  ASSERT_EQ(r.num_vertices(), l.num_vertices());
  const auto a = label_hand_parts(r), b = label_hand_parts(l);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a[i] == b[i];
  EXPECT_GT(same, 0.95 * static_cast<double>(a.size()));
  // The palmar direction points from the back of the hand to the palm: palm vertices lie on
  // that side of the back-of-palm vertices.
  for (const HandModel* h : {&r, &l}) {
    const auto labels = label_hand_parts(*h);
    const Eigen::Vector3d n = palmar_direction(*h);
    double palm = 0, back = 0;
    int np = 0, nb = 0;
    for (std::size_t v = 0; v < labels.size(); ++v) {
      const double s = h->v_template.row(static_cast<Eigen::Index>(v)).dot(n);
      if (labels[v] == 15) palm += s, ++np;
      if (labels[v] == 16) back += s, ++nb;
    }
    EXPECT_GT(palm / np, back / nb + 0.01) << h->name;
  }
}

TEST(HandParts, ContactAggregatesToPartsAndTheSevenBitLabel) {
  // Synthetic labels: vertex v has part v % 17.
  std::vector<int> labels(170);
  for (std::size_t v = 0; v < labels.size(); ++v) labels[v] = static_cast<int>(v % 17);
  std::vector<std::uint8_t> contact(170, 0);
  contact[1] = 1;       // index pad -> bit 1
  contact[15] = 1;      // palm -> bit 5
  contact[17 + 7] = 1;  // middle nail -> bit 6 (dorsal)
  const PartContacts pc = part_contacts_from_map(labels, contact);
  EXPECT_EQ(pc.parts[1], 1);
  EXPECT_EQ(pc.parts[7], 1);
  EXPECT_EQ(pc.parts[15], 1);
  EXPECT_EQ(pc.parts[0], 0);
  EXPECT_EQ(pc.label7, 0b1100010);
  // With at least 2 vertices per part required, single-vertex contacts do not count.
  EXPECT_EQ(part_contacts_from_map(labels, contact, 2).label7, 0);
  EXPECT_THROW(part_contacts_from_map(labels, std::vector<std::uint8_t>(3)), std::invalid_argument);
}

TEST(HandParts, PngShowsPalmarAndDorsalViews) {
  const HandModel h = load_webxr_hand(kHandDir + "right.glb");
  test::TempDir dir;
  write_png(dir / "parts.png", render_hand_parts(h, 240));
  const cv::Mat img = cv::imread(dir / "parts.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, 240);
  // The palmar view (left half) is mostly palm green and pads; the dorsal view mostly blue.
  auto count = [&](int x0, const Eigen::Vector3f& rgb) {
    int n = 0;
    for (int y = 0; y < 240; ++y)
      for (int x = x0; x < x0 + 240; ++x) {
        const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
        const float r = c[2] / 255.f, g = c[1] / 255.f, b = c[0] / 255.f;
        // Hue match up to shading: compare normalized colours.
        const Eigen::Vector3f v(r, g, b);
        if (v.norm() > 0.1f && (v.normalized() - rgb.normalized()).norm() < 0.08f) ++n;
      }
    return n;
  };
  const Eigen::Vector3f palm = hand_part_color(15), back = hand_part_color(16);
  EXPECT_GT(count(0, palm), 5 * count(0, back) + 100);
  EXPECT_GT(count(240, back), 5 * count(240, palm) + 100);
}

TEST(HandParts, TextNamesThePartsItSaysAndNoShorterNameInsideThem) {
  using V = std::vector<std::string>;
  EXPECT_EQ(hand_parts_in_text("Push it with the BACK OF PALM"), V{"back of palm"});
  EXPECT_EQ(hand_parts_in_text("push it with the palm"), V{"palm"});
  EXPECT_EQ(hand_parts_in_text("the palm and the back of palm"), (V{"palm", "back of palm"}));
  EXPECT_EQ(hand_parts_in_text("pinch it with the index pad and thumb pad"),
            (V{"thumb pad", "index pad"}));  // the parts' order
  EXPECT_EQ(hand_parts_in_text("lift the cup"), V{});
}

}  // namespace
}  // namespace freehoi
