#include "systems/video/masks.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace freehoi {

std::vector<FrameMasks> GrabCutMaskProvider::masks(const std::string&, const std::vector<cv::Mat>& frames,
                                                   const ClipBoxes* boxes) const {
  std::vector<FrameMasks> out(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    out[i].hand = cv::Mat::zeros(frames[i].size(), CV_8U);
    out[i].object = cv::Mat::zeros(frames[i].size(), CV_8U);
  }
  if (!boxes) return out;
  const cv::Rect image(0, 0, frames.empty() ? 0 : frames[0].cols, frames.empty() ? 0 : frames[0].rows);
  for (const auto& f : boxes->frames) {
    if (f.index < 0 || f.index >= static_cast<int>(frames.size())) continue;
    for (const auto& b : f.boxes) {
      cv::Rect r(cv::Point(static_cast<int>(std::floor(b.x1)), static_cast<int>(std::floor(b.y1))),
                 cv::Point(static_cast<int>(std::ceil(b.x2)), static_cast<int>(std::ceil(b.y2))));
      r &= image;
      if (r.width < 3 || r.height < 3) continue;
      cv::Mat& target = b.is_hand() ? out[static_cast<std::size_t>(f.index)].hand : out[static_cast<std::size_t>(f.index)].object;
      // GrabCut on a window of the box plus a margin of half its size: the colour models learn
      // the background next to the object, and the graph cut runs on ~1/8 of the pixels.
      const int mx = std::max(8, r.width / 2), my = std::max(8, r.height / 2);
      const cv::Rect window = cv::Rect(r.x - mx, r.y - my, r.width + 2 * mx, r.height + 2 * my) & image;
      const cv::Rect inner(r.x - window.x, r.y - window.y, r.width, r.height);
      if (inner.width >= window.width - 1 && inner.height >= window.height - 1) {
        target(r).setTo(255);  // GrabCut needs some background outside the rectangle
        continue;
      }
      cv::Mat mask, bgd, fgd;
      // GrabCut's k-means draws from this thread's RNG: seed it per frame and box, so masks do
      // not depend on which worker thread ran the clip.
      cv::theRNG().state = 0x2545F4914F6CDD1Dull ^ (static_cast<std::uint64_t>(f.index) << 20) ^ static_cast<std::uint64_t>(r.x * 7919 + r.y);
      cv::grabCut(frames[static_cast<std::size_t>(f.index)](window), mask, inner, bgd, fgd, iterations_, cv::GC_INIT_WITH_RECT);
      target(window).setTo(255, (mask == cv::GC_FGD) | (mask == cv::GC_PR_FGD));
    }
  }
  return out;
}

std::vector<FrameMasks> MaskDirectoryProvider::masks(const std::string& video_id, const std::vector<cv::Mat>& frames,
                                                     const ClipBoxes*) const {
  std::vector<FrameMasks> out(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    for (int kind = 0; kind < 2; ++kind) {
      std::snprintf(name, sizeof name, "%05zu_%s.png", i, kind == 0 ? "hand" : "object");
      const std::string path = dir_ + "/" + video_id + "/" + name;
      cv::Mat m = cv::Mat::zeros(frames[i].size(), CV_8U);
      if (std::filesystem::exists(path)) {
        const cv::Mat read = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (read.empty()) throw std::runtime_error("mask " + path + ": cannot decode");
        if (read.size() != frames[i].size())
          throw std::runtime_error("mask " + path + ": " + std::to_string(read.cols) + "x" + std::to_string(read.rows) + ", frame is " +
                                   std::to_string(frames[i].cols) + "x" + std::to_string(frames[i].rows));
        m.setTo(255, read > 0);
      }
      (kind == 0 ? out[i].hand : out[i].object) = m;
    }
  }
  return out;
}

}  // namespace freehoi
