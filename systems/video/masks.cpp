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
  const cv::Rect r(cv::Point(static_cast<int>(std::floor(b.x1)), static_cast<int>(std::floor(b.y1))),
                   cv::Point(static_cast<int>(std::ceil(b.x2)), static_cast<int>(std::ceil(b.y2))));
  return r & image;
}

}  // namespace

std::vector<FrameMasks> MaskProvider::all_masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                                const ClipBoxes* boxes) const {
  ClipMasks lazy(*this, video_id, frames, boxes);
  std::vector<FrameMasks> out(frames.size());
  for (int t = 0; t < lazy.frames(); ++t) out[static_cast<std::size_t>(t)] = {lazy.hand(t), lazy.object(t)};
  return out;
}

cv::Mat GrabCutMaskProvider::mask(const std::string&, int index, const cv::Mat& frame, const std::vector<Box2D>& boxes,
                                  MaskKind kind) const {
  cv::Mat out = cv::Mat::zeros(frame.size(), CV_8U);
  const cv::Rect image(0, 0, frame.cols, frame.rows);
  for (const auto& b : boxes) {
    if (!box_of_kind(b, kind)) continue;
    const cv::Rect r = pixel_rect(b, image);
    if (r.width < 3 || r.height < 3) continue;
    // GrabCut on a window of the box plus a margin of a quarter of its size: the colour models
    // learn the background next to the object, and the cut's cost (per pixel) stays small. A
    // margin of half the size paired the same synthetic clips, with a slightly lower
    // IoU(M_inpaint, GT), at 1.3x the time.
    const int mx = std::max(8, r.width / 4), my = std::max(8, r.height / 4);
    const cv::Rect window = cv::Rect(r.x - mx, r.y - my, r.width + 2 * mx, r.height + 2 * my) & image;
    const cv::Rect inner(r.x - window.x, r.y - window.y, r.width, r.height);
    if (inner.width >= window.width - 1 && inner.height >= window.height - 1) {
      out(r).setTo(255);  // GrabCut needs some background outside the rectangle
      continue;
    }
    cv::Mat label, bgd, fgd;
    // GrabCut's k-means draws from this thread's RNG: seed it per frame and box, so masks do
    // not depend on which worker thread ran the clip.
    cv::theRNG().state = 0x2545F4914F6CDD1Dull ^ (static_cast<std::uint64_t>(index) << 20) ^ static_cast<std::uint64_t>(r.x * 7919 + r.y);
    // GC_INIT_WITH_RECT labels everything outside `inner` background, so the mask stays
    // inside the box (masks_inside_boxes).
    cv::grabCut(frame(window), label, inner, bgd, fgd, iterations_, cv::GC_INIT_WITH_RECT);
    out(window).setTo(255, (label == cv::GC_FGD) | (label == cv::GC_PR_FGD));
  }
  return out;
}

cv::Mat MaskDirectoryProvider::mask(const std::string& video_id, int index, const cv::Mat& frame, const std::vector<Box2D>&,
                                    MaskKind kind) const {
  char name[40];
  std::snprintf(name, sizeof name, "%05d_%s.png", index, kind == MaskKind::kHand ? "hand" : "object");
  const std::string path = dir_ + "/" + video_id + "/" + name;
  cv::Mat m = cv::Mat::zeros(frame.size(), CV_8U);
  if (!std::filesystem::exists(path)) return m;
  const cv::Mat read = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (read.empty()) throw std::runtime_error("mask " + path + ": cannot decode");
  if (read.size() != frame.size())
    throw std::runtime_error("mask " + path + ": " + std::to_string(read.cols) + "x" + std::to_string(read.rows) + ", frame is " +
                             std::to_string(frame.cols) + "x" + std::to_string(frame.rows));
  m.setTo(255, read > 0);
  return m;
}

ClipMasks::ClipMasks(const MaskProvider& provider, std::string video_id, const std::vector<cv::Mat>& frames, const ClipBoxes* boxes)
    : provider_(&provider), video_id_(std::move(video_id)), frames_(&frames), boxes_(frames.size()), cache_(frames.size()) {
  if (!boxes) return;
  for (const auto& f : boxes->frames)
    if (f.index >= 0 && f.index < static_cast<int>(frames.size())) {
      auto& dst = boxes_[static_cast<std::size_t>(f.index)];
      dst.insert(dst.end(), f.boxes.begin(), f.boxes.end());
    }
}

ClipMasks::ClipMasks(std::vector<FrameMasks> given) : cache_(given.size()) {
  for (std::size_t t = 0; t < given.size(); ++t) cache_[t] = {std::move(given[t].hand), std::move(given[t].object)};
}

const cv::Mat& ClipMasks::get(int index, MaskKind kind) {
  auto& slot = cache_.at(static_cast<std::size_t>(index))[kind == MaskKind::kHand ? 0 : 1];
  if (!slot) {
    const auto start = std::chrono::steady_clock::now();
    const auto t = static_cast<std::size_t>(index);
    slot = provider_->mask(video_id_, index, (*frames_)[t], boxes_[t], kind);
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
      if (h.is_hand() && !o.is_hand() && std::floor(h.x1) - g < std::ceil(o.x2) + g && std::floor(o.x1) - g < std::ceil(h.x2) + g &&
          std::floor(h.y1) - g < std::ceil(o.y2) + g && std::floor(o.y1) - g < std::ceil(h.y2) + g)
        return true;
  return false;
}

}  // namespace freehoi
