// The loss curve of a training run as a PNG: loss (log scale) against step, one colour per
// stage, with the stage names and the first and last values written on it.
#pragma once

#include <string>
#include <vector>

namespace freehoi {

struct LossPoint {
  long step;
  std::string stage;
  double loss;
};

// Throws std::runtime_error naming the file when it cannot be written.
void write_loss_curve_png(const std::vector<LossPoint>& points, const std::string& path);

}  // namespace freehoi
