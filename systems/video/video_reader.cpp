#include "systems/video/video_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace freehoi {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> frame_files(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One FFmpeg decoding thread per clip: runs parallelize over clips, and FFmpeg's own threads
// would oversubscribe the cores (OpenCV reads this variable when a capture opens).
void one_decoder_thread() {
  static std::once_flag once;
  std::call_once(once, [] { setenv("OPENCV_FFMPEG_CAPTURE_OPTIONS", "threads;1", 0); });
}

}  // namespace

DecodedClip decode_clip(const std::string& path, int max_frames) {
  DecodedClip c;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    for (const auto& f : frame_files(path)) {
      if (static_cast<int>(c.frames.size()) >= max_frames) break;
      cv::Mat m = cv::imread(f, cv::IMREAD_COLOR);
      if (m.empty()) throw std::runtime_error("frame " + f + ": cannot decode");
      c.frames.push_back(m);
    }
  } else {
    if (!fs::exists(path, ec)) throw std::runtime_error("video " + path + ": no such file");
    one_decoder_thread();
    cv::VideoCapture cap(path, cv::CAP_FFMPEG);
    if (!cap.isOpened()) throw std::runtime_error("video " + path + ": cannot open (not a format FFmpeg decodes, or corrupt)");
    c.fps = cap.get(cv::CAP_PROP_FPS);
    const double claimed = cap.get(cv::CAP_PROP_FRAME_COUNT);
    cv::Mat f;
    while (static_cast<int>(c.frames.size()) < max_frames && cap.read(f)) c.frames.push_back(f.clone());
    // Containers estimate their frame count; a large shortfall means a truncated file.
    if (claimed > 0 && static_cast<int>(c.frames.size()) < max_frames && c.frames.size() + 2 < 0.9 * claimed)
      throw std::runtime_error("video " + path + ": decoded " + std::to_string(c.frames.size()) + " of " +
                               std::to_string(static_cast<long long>(claimed)) + " frames (truncated?)");
  }
  if (c.frames.empty()) throw std::runtime_error("clip " + path + ": no frames decoded");
  c.width = c.frames[0].cols;
  c.height = c.frames[0].rows;
  for (std::size_t i = 1; i < c.frames.size(); ++i)
    if (c.frames[i].size() != c.frames[0].size())
      throw std::runtime_error("clip " + path + ": frame " + std::to_string(i) + " is " + std::to_string(c.frames[i].cols) + "x" +
                               std::to_string(c.frames[i].rows) + ", frame 0 " + std::to_string(c.width) + "x" + std::to_string(c.height));
  return c;
}

cv::Size clip_size(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const auto files = frame_files(path);
    if (files.empty()) throw std::runtime_error("clip " + path + ": no frames");
    const cv::Mat m = cv::imread(files[0]);
    if (m.empty()) throw std::runtime_error("frame " + files[0] + ": cannot decode");
    return m.size();
  }
  cv::VideoCapture cap(path, cv::CAP_FFMPEG);
  if (!cap.isOpened()) throw std::runtime_error("video " + path + ": cannot open (not a format FFmpeg decodes, or corrupt)");
  const cv::Size s(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)));
  if (s.width <= 0 || s.height <= 0) throw std::runtime_error("video " + path + ": no frame size");
  return s;
}

}  // namespace freehoi
