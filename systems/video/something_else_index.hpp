// Something-Else boxes, read per clip. The real annotation files hold every box of every
// video (gigabytes for the whole of SSv2); parsing one into memory would make a run's memory
// grow with its clip count. The index scans the file once and keeps, per video id, only where
// its entry lies; a clip's boxes are parsed from that byte range when asked for.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>

#include "systems/video/annotations.hpp"

namespace freehoi {

class SomethingElseIndex {
 public:
  // Scans `path` (a JSON object: video id -> list of frames). Throws std::runtime_error when
  // the file cannot be read or is not such an object (unbalanced brackets, an unterminated
  // string, a top level that is not an object). What an entry holds is checked only when it
  // is read, and a malformed entry is that clip's error, not the file's.
  explicit SomethingElseIndex(std::string path);

  // The boxes of `video_id` (their error set when the entry is malformed), or nothing when the
  // file has no entry for it. Thread-safe: each call reads its own byte range.
  std::optional<ClipBoxes> find(const std::string& video_id) const;
  bool contains(const std::string& video_id) const { return entries_.count(video_id) > 0; }
  std::size_t size() const { return entries_.size(); }
  const std::string& path() const { return path_; }

 private:
  struct Range {
    std::uint64_t begin = 0, end = 0;  // bytes of the entry's value, [begin, end)
  };
  std::string path_;
  std::unordered_map<std::string, Range>
      entries_;  // a repeated id: the last entry, as JSON parsers do
};

}  // namespace freehoi
