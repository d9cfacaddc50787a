// Per-frame hand and object masks of a clip, from a mask provider:
//   - GrabCutMaskProvider (built-in default): OpenCV's GrabCut seeded with each annotated box;
//     a hand box that meets an object box is cut a second time with the object's mask as
//     probable background, so the hand's mask does not take the object it holds. A stand-in
//     for SAM2 (which the paper uses); coarser, and wrong where colours are alike.
//   - MaskDirectoryProvider (adapter): masks computed outside (SAM2 or any tool), as PNGs
//     DIR/<video id>/<frame:05d>_hand.png and _object.png (8-bit, nonzero = inside). A missing
//     file means an empty mask.
// ClipMasks asks a provider for one frame's mask only when pairing needs it: with GrabCut the
// masks lie inside their boxes, so frames whose boxes cannot touch never need a hand mask.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "systems/video/annotations.hpp"

namespace freehoi {

enum class MaskKind { kHand, kObject };

struct FrameMasks {
  cv::Mat hand, object;  // CV_8U, 255 inside, 0 outside (frame-sized; all 0 when absent)
};

class MaskProvider {
 public:
  virtual ~MaskProvider() = default;
  virtual std::string name() const = 0;
  // The mask of `kind` in frame `index` of the clip: CV_8U, the frame's size, 255 inside and
  // 0 outside (all 0 when there is none). `boxes` are that frame's annotated boxes, of both
  // kinds (empty when the frame has none). Throws std::runtime_error for unreadable input.
  virtual cv::Mat mask(const std::string& video_id, int index, const cv::Mat& frame,
                       const std::vector<Box2D>& boxes, MaskKind kind) const = 0;
  // True when every mask lies inside the union of its frame's boxes of the same kind. Pairing
  // then skips the frames whose boxes cannot touch (their masks cannot either).
  virtual bool masks_inside_boxes() const { return false; }
  // True when the hand's mask depends on the object's mask of the same frame. ClipMasks then
  // passes its own object mask to hand_mask_given_object, so it is not computed twice; the
  // result must equal mask(..., kHand).
  virtual bool hand_uses_object_mask() const { return false; }
  virtual cv::Mat hand_mask_given_object(const std::string& video_id, int index,
                                         const cv::Mat& frame, const std::vector<Box2D>& boxes,
                                         const cv::Mat& /*object*/) const {
    return mask(video_id, index, frame, boxes, MaskKind::kHand);
  }
  // Every frame's masks at once. boxes may be null (no annotation for the clip).
  std::vector<FrameMasks> all_masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                    const ClipBoxes* boxes) const;
};

class GrabCutMaskProvider final : public MaskProvider {
 public:
  // iterations: GrabCut's EM iterations per box (one is enough on boxes this tight; three
  // gave a lower object IoU on the demo clips, 0.82 against 0.87). separate_hand: cut a hand
  // box that meets an object box a second time, the object's mask as probable background
  // (false: one pass, the hand's mask then takes the part of the object inside its box).
  explicit GrabCutMaskProvider(int iterations = 1, bool separate_hand = true)
      : iterations_(iterations), separate_hand_(separate_hand) {}
  std::string name() const override { return "grabcut-from-boxes (stand-in for SAM2)"; }
  cv::Mat mask(const std::string& video_id, int index, const cv::Mat& frame,
               const std::vector<Box2D>& boxes, MaskKind kind) const override;
  bool masks_inside_boxes() const override { return true; }
  bool hand_uses_object_mask() const override { return separate_hand_; }
  cv::Mat hand_mask_given_object(const std::string& video_id, int index, const cv::Mat& frame,
                                 const std::vector<Box2D>& boxes,
                                 const cv::Mat& object) const override;

 private:
  // One kind's mask. A hand box that meets an object box is cut again with the object's mask
  // as probable background (when separate_hand_; masks.cpp says why): object, when given, is
  // that mask, else it is computed here.
  cv::Mat grabcut(int index, const cv::Mat& frame, const std::vector<Box2D>& boxes, MaskKind kind,
                  const cv::Mat* object) const;
  int iterations_;
  bool separate_hand_;
};

class MaskDirectoryProvider final : public MaskProvider {
 public:
  explicit MaskDirectoryProvider(std::string dir) : dir_(std::move(dir)) {}
  std::string name() const override { return "mask files in " + dir_; }
  cv::Mat mask(const std::string& video_id, int index, const cv::Mat& frame,
               const std::vector<Box2D>& boxes, MaskKind kind) const override;

 private:
  std::string dir_;
};

// The masks of one clip, computed on first use and kept. Not thread-safe (one clip, one
// worker). The provider, frames and boxes must outlive it.
class ClipMasks {
 public:
  ClipMasks(const MaskProvider& provider, std::string video_id, const std::vector<cv::Mat>& frames,
            const ClipBoxes* boxes);
  // Masks given up front (every frame); nothing is computed.
  explicit ClipMasks(std::vector<FrameMasks> given);

  int frames() const { return static_cast<int>(cache_.size()); }
  const cv::Mat& get(int index, MaskKind kind);
  const cv::Mat& hand(int index) { return get(index, MaskKind::kHand); }
  const cv::Mat& object(int index) { return get(index, MaskKind::kObject); }
  // False only when the hand and object masks of frame `index`, each dilated by margin_px, are
  // known to be disjoint without computing them (the provider keeps masks inside their boxes
  // and the boxes, grown by margin_px, do not meet).
  bool may_touch(int index, int margin_px) const;
  // Whether frame `index` has a box of `kind`, when the provider keeps masks inside boxes
  // (nothing when it does not: only the mask can tell).
  std::optional<bool> has_box(int index, MaskKind kind) const;
  double seconds_computing() const { return seconds_; }  // wall time spent in the provider
  int masks_computed() const { return computed_; }

 private:
  const MaskProvider* provider_ = nullptr;
  std::string video_id_;
  const std::vector<cv::Mat>* frames_ = nullptr;
  std::vector<std::vector<Box2D>> boxes_;  // per frame
  std::vector<std::array<std::optional<cv::Mat>, 2>> cache_;
  double seconds_ = 0;
  int computed_ = 0;
};

}  // namespace freehoi
