#include "engine/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace freehoi {

Progress::Progress(std::string label, std::int64_t total, double interval_s, bool enabled)
    : label_(std::move(label)),
      total_(total),
      interval_s_(interval_s),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string Progress::line() const {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = s > 0 ? count_ / s : 0.0;
  char speed[48];
  if (rate > 0 && rate < 1)
    std::snprintf(speed, sizeof speed, "%.1f s each", 1.0 / rate);
  else
    std::snprintf(speed, sizeof speed, "%.1f/s", rate);
  char buf[200];
  if (total_ > 0 && rate > 0) {
    const long eta = static_cast<long>((total_ - count_) / rate);
    std::snprintf(buf, sizeof buf, "%s %lld/%lld %s ETA %ld:%02ld", label_.c_str(),
                  static_cast<long long>(count_), static_cast<long long>(total_), speed, eta / 60,
                  eta % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%s %lld %s", label_.c_str(), static_cast<long long>(count_),
                  speed);
  }
  return note_.empty() ? std::string(buf) : std::string(buf) + " " + note_;
}

void Progress::tick(std::int64_t n) {
  count_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", line().c_str());
}

void Progress::finish() {
  if (!enabled_) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done in %.1f s\n", tty_ ? "\r" : "", line().c_str(), s);
}

}  // namespace freehoi
