#include "engine/part.hpp"

#include <charconv>
#include <stdexcept>

namespace freehoi {

Part parse_part(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--part " + text + ": " + why + " (expected I/N, 0 <= I < N)");
  };
  if (slash == std::string::npos) throw bad("no '/'");
  Part p;
  const char* b = text.data();
  const auto r1 = std::from_chars(b, b + slash, p.index);
  const auto r2 = std::from_chars(b + slash + 1, b + text.size(), p.count);
  if (r1.ec != std::errc() || r1.ptr != b + slash || r2.ec != std::errc() ||
      r2.ptr != b + text.size())
    throw bad("not two integers");
  if (p.count < 1) throw bad("N must be at least 1");
  if (p.index < 0 || p.index >= p.count) throw bad("I out of range");
  return p;
}

}  // namespace freehoi
