#include "systems/video/masks.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace freehoi {

namespace {

bool box_of_kind(const Box2D& b, MaskKind kind) { return b.is_hand() == (kind == MaskKind::kHand); }

// The pixels a box covers (floor of the top-left, ceil of the bottom-right), clipped to image.
cv::Rect pixel_rect(const Box2D& b, const cv::Rect& image) {
  const cv::Rect r(
      cv::Point(static_cast<int>(std::floor(b.x1)), static_cast<int>(std::floor(b.y1))),
      cv::Point(static_cast<int>(std::ceil(b.x2)), static_cast<int>(std::ceil(b.y2))));
  return r & image;
}

// Seeds this thread's RNG, which GrabCut's k-means draws from, per frame and box: masks then do
// not depend on which worker thread ran the clip.
void seed_grabcut(int index, const cv::Rect& r) {
  cv::theRNG().state = 0x2545F4914F6CDD1Dull ^ (static_cast<std::uint64_t>(index) << 20) ^
                       static_cast<std::uint64_t>(r.x * 7919 + r.y);
}

// Whether rectangle a overlaps a box of kind `other` (its pixels, pixel_rect).
bool boxes_meet(const cv::Rect& a, const std::vector<Box2D>& boxes, MaskKind other,
                const cv::Rect& image) {
  for (const auto& b : boxes)
    if (box_of_kind(b, other) && (pixel_rect(b, image) & a).area() > 0) return true;
  return false;
}

}  // namespace

std::vector<FrameMasks> MaskProvider::all_masks(const std::string& video_id,
                                                const std::vector<cv::Mat>& frames,
                                                const ClipBoxes* boxes) const {
  ClipMasks lazy(*this, video_id, frames, boxes);
  std::vector<FrameMasks> out(frames.size());
  for (int t = 0; t < lazy.frames(); ++t)
    out[static_cast<std::size_t>(t)] = {lazy.hand(t), lazy.object(t)};
  return out;
}

cv::Mat GrabCutMaskProvider::mask(const std::string&, int index, const cv::Mat& frame,
                                  const std::vector<Box2D>& boxes, MaskKind kind) const {
  return grabcut(index, frame, boxes, kind, nullptr);
}

cv::Mat GrabCutMaskProvider::hand_mask_given_object(const std::string&, int index,
                                                    const cv::Mat& frame,
                                                    const std::vector<Box2D>& boxes,
                                                    const cv::Mat& object) const {
  return grabcut(index, frame, boxes, MaskKind::kHand, &object);
}

cv::Mat GrabCutMaskProvider::grabcut(int index, const cv::Mat& frame,
                                     const std::vector<Box2D>& boxes, MaskKind kind,
                                     const cv::Mat* given_object) const {
  cv::Mat out = cv::Mat::zeros(frame.size(), CV_8U);
  const cv::Rect image(0, 0, frame.cols, frame.rows);
  cv::Mat object;  // the frame's object mask, computed when a hand box meets an object box
  if (given_object) object = *given_object;
  for (const auto& b : boxes) {
    if (!box_of_kind(b, kind)) continue;
    const cv::Rect r = pixel_rect(b, image);
    if (r.width < 3 || r.height < 3) continue;
    // GrabCut on a window of the box plus a margin of a quarter of its size: the colour models
    // learn the background next to the object, and the cut's cost (per pixel) stays small. A
    // margin of half the size paired the same synthetic clips, with a slightly lower
    // IoU(M_inpaint, GT), at 1.3x the time.
    const int mx = std::max(8, r.width / 4), my = std::max(8, r.height / 4);
    const cv::Rect window =
        cv::Rect(r.x - mx, r.y - my, r.width + 2 * mx, r.height + 2 * my) & image;
    const cv::Rect inner(r.x - window.x, r.y - window.y, r.width, r.height);
    if (inner.width >= window.width - 1 && inner.height >= window.height - 1) {
      out(r).setTo(255);  // GrabCut needs some background outside the rectangle
      continue;
    }
    cv::Mat label, bgd, fgd;
    seed_grabcut(index, r);
    // GC_INIT_WITH_RECT labels everything outside `inner` background, so the mask stays
    // inside the box (masks_inside_boxes).
    cv::grabCut(frame(window), label, inner, bgd, fgd, iterations_, cv::GC_INIT_WITH_RECT);
    if (kind == MaskKind::kHand && separate_hand_ &&
        boxes_meet(r, boxes, MaskKind::kObject, image)) {
      // The hand box holds part of the object (a grip, a push): a colour model learnt from the
      // box takes the object's pixels as hand too (on the 24 demo clips' lifts, hand IoU
      // against the true visible mask 0.75-0.83). The object's own mask (as mask(kObject)
      // gives it) is turned to probable background, and GrabCut goes on from there
      // (GC_EVAL: its colour models are learnt again from the new labels, with no new
      // k-means): the background model learns the object's colours, and the pixels that look
      // like hand (the fingers over the object) come back. Hand IoU on the demo clips' frames
      // where the boxes meet: 0.921 -> 0.949, lifts 0.89-0.93 (freehoi_video_bench masks).
      // Cutting the object against this hand the same way did not help (0.853 -> 0.854), so
      // the object's mask stays one pass.
      if (object.empty()) object = grabcut(index, frame, boxes, MaskKind::kObject, nullptr);
      const cv::Mat claimed = object(window) & ((label == cv::GC_FGD) | (label == cv::GC_PR_FGD));
      if (cv::countNonZero(claimed) > 0) {
        label.setTo(cv::GC_PR_BGD, claimed);
        cv::grabCut(frame(window), label, inner, bgd, fgd, iterations_, cv::GC_EVAL);
      }
    }
    out(window).setTo(255, (label == cv::GC_FGD) | (label == cv::GC_PR_FGD));
  }
  return out;
}

cv::Mat MaskDirectoryProvider::mask(const std::string& video_id, int index, const cv::Mat& frame,
                                    const std::vector<Box2D>&, MaskKind kind) const {
  char name[40];
  std::snprintf(name, sizeof name, "%05d_%s.png", index,
                kind == MaskKind::kHand ? "hand" : "object");
  const std::string path = dir_ + "/" + video_id + "/" + name;
  cv::Mat m = cv::Mat::zeros(frame.size(), CV_8U);
  if (!std::filesystem::exists(path)) return m;
  const cv::Mat read = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (read.empty()) throw std::runtime_error("mask " + path + ": cannot decode");
  if (read.size() != frame.size())
    throw std::runtime_error("mask " + path + ": " + std::to_string(read.cols) + "x" +
                             std::to_string(read.rows) + ", frame is " +
                             std::to_string(frame.cols) + "x" + std::to_string(frame.rows));
  m.setTo(255, read > 0);
  return m;
}

ClipMasks::ClipMasks(const MaskProvider& provider, std::string video_id,
                     const std::vector<cv::Mat>& frames, const ClipBoxes* boxes)
    : provider_(&provider),
      video_id_(std::move(video_id)),
      frames_(&frames),
      boxes_(frames.size()),
      cache_(frames.size()) {
  if (!boxes) return;
  for (const auto& f : boxes->frames)
    if (f.index >= 0 && f.index < static_cast<int>(frames.size())) {
      auto& dst = boxes_[static_cast<std::size_t>(f.index)];
      dst.insert(dst.end(), f.boxes.begin(), f.boxes.end());
    }
}

ClipMasks::ClipMasks(std::vector<FrameMasks> given) : cache_(given.size()) {
  for (std::size_t t = 0; t < given.size(); ++t)
    cache_[t] = {std::move(given[t].hand), std::move(given[t].object)};
}

const cv::Mat& ClipMasks::get(int index, MaskKind kind) {
  auto& slot = cache_.at(static_cast<std::size_t>(index))[kind == MaskKind::kHand ? 0 : 1];
  if (!slot) {
    // A hand cut against the object takes the object's mask from this cache (computed first,
    // outside the timer below, which counts it itself), where the boxes can meet.
    const cv::Mat* object = nullptr;
    if (kind == MaskKind::kHand && provider_->hand_uses_object_mask() && may_touch(index, 0))
      object = &get(index, MaskKind::kObject);
    const auto start = std::chrono::steady_clock::now();
    const auto t = static_cast<std::size_t>(index);
    slot = object ? provider_->hand_mask_given_object(video_id_, index, (*frames_)[t], boxes_[t],
                                                      *object)
                  : provider_->mask(video_id_, index, (*frames_)[t], boxes_[t], kind);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++computed_;
  }
  return *slot;
}

std::optional<bool> ClipMasks::has_box(int index, MaskKind kind) const {
  if (!provider_ || !provider_->masks_inside_boxes()) return std::nullopt;
  for (const auto& b : boxes_.at(static_cast<std::size_t>(index)))
    if (box_of_kind(b, kind)) return true;
  return false;
}

bool ClipMasks::may_touch(int index, int margin_px) const {
  if (!provider_ || !provider_->masks_inside_boxes()) return true;
  const auto& boxes = boxes_.at(static_cast<std::size_t>(index));
  // Each box's pixels grown by margin_px + 1 on every side contain its mask dilated by any
  // kernel of radius margin_px.
  const int g = margin_px + 1;
  for (const auto& h : boxes)
    for (const auto& o : boxes)
      if (h.is_hand() && !o.is_hand() && std::floor(h.x1) - g < std::ceil(o.x2) + g &&
          std::floor(o.x1) - g < std::ceil(h.x2) + g &&
          std::floor(h.y1) - g < std::ceil(o.y2) + g && std::floor(o.y1) - g < std::ceil(h.y2) + g)
        return true;
  return false;
}

}  // namespace freehoi
