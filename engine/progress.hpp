// A progress line for long runs: count (of total when known), rate and ETA, written to stderr
// at most once per `interval_s`, and a final summary. Call tick() from one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace freehoi {

class Progress {
 public:
  Progress(std::string label, std::int64_t total = -1, double interval_s = 1.0,
           bool enabled = true);
  void tick(std::int64_t n = 1);
  // A short note the line ends with from now on (a training run's last loss); "" for none.
  void set_note(std::string note) { note_ = std::move(note); }
  void finish();
  std::int64_t count() const { return count_; }
  // "LABEL 123/1000 45.6/s ETA 0:19 NOTE" (no ETA when the total is unknown; rates under 1/s
  // as seconds each: "8.2 s each").
  std::string line() const;

 private:
  std::string label_, note_;
  std::int64_t total_, count_ = 0;
  double interval_s_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace freehoi
