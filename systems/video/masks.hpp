// Per-frame hand and object masks of a clip, from a mask provider:
//   - GrabCutMaskProvider (built-in default): OpenCV's GrabCut seeded with each annotated box.
//     A stand-in for SAM2 (which the paper uses); coarser, and wrong where colours are alike.
//   - MaskDirectoryProvider (adapter): masks computed outside (SAM2 or any tool), as PNGs
//     DIR/<video id>/<frame:05d>_hand.png and _object.png (8-bit, nonzero = inside). A missing
//     file means an empty mask.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "systems/video/annotations.hpp"

namespace freehoi {

struct FrameMasks {
  cv::Mat hand, object;  // CV_8U, 255 inside, 0 outside (frame-sized; all 0 when absent)
};

class MaskProvider {
 public:
  virtual ~MaskProvider() = default;
  virtual std::string name() const = 0;
  // One FrameMasks per frame. boxes may be null (no annotation for the clip).
  virtual std::vector<FrameMasks> masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                        const ClipBoxes* boxes) const = 0;
};

class GrabCutMaskProvider final : public MaskProvider {
 public:
  explicit GrabCutMaskProvider(int iterations = 1) : iterations_(iterations) {}
  std::string name() const override { return "grabcut-from-boxes (stand-in for SAM2)"; }
  std::vector<FrameMasks> masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                const ClipBoxes* boxes) const override;

 private:
  int iterations_;
};

class MaskDirectoryProvider final : public MaskProvider {
 public:
  explicit MaskDirectoryProvider(std::string dir) : dir_(std::move(dir)) {}
  std::string name() const override { return "mask files in " + dir_; }
  std::vector<FrameMasks> masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                const ClipBoxes* boxes) const override;

 private:
  std::string dir_;
};

}  // namespace freehoi
