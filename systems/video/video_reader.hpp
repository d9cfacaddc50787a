// Decoding a clip: a video file in any format OpenCV's FFmpeg backend reads (SSv2's VP9 .webm,
// .mp4, .avi, ...), or a folder of frames (sorted by name; .png/.jpg). Throws
// std::runtime_error naming the file and what is wrong (cannot open, no frames, frame sizes
// differ, fewer frames than the container claims).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace freehoi {

struct DecodedClip {
  std::vector<cv::Mat> frames;  // BGR, CV_8UC3
  double fps = 0;               // 0 when unknown (frame folders)
  int width = 0, height = 0;
};

DecodedClip decode_clip(const std::string& path, int max_frames = 100000);

// Width and height without decoding every frame (the filter's image size).
cv::Size clip_size(const std::string& path);

}  // namespace freehoi
