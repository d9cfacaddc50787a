#include "systems/touch/loss_curve.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "systems/render/previews.hpp"

namespace freehoi {

void write_loss_curve_png(const std::vector<LossPoint>& points, const std::string& path) {
  const int w = 800, h = 480, left = 70, right = 20, top = 30, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, cv::Scalar(0, 0, 0), 1);
  std::vector<LossPoint> pts;
  for (const auto& p : points)
    if (p.loss > 0 && std::isfinite(p.loss)) pts.push_back(p);
  if (!pts.empty()) {
    double lo = 1e300, hi = -1e300;
    long s0 = pts.front().step, s1 = pts.front().step;
    for (const auto& p : pts) {
      lo = std::min(lo, std::log10(p.loss));
      hi = std::max(hi, std::log10(p.loss));
      s0 = std::min(s0, p.step);
      s1 = std::max(s1, p.step);
    }
    if (hi - lo < 1e-9) hi = lo + 1;
    if (s1 == s0) s1 = s0 + 1;
    const auto px = [&](const LossPoint& p) {
      const double x = left + (w - left - right) * double(p.step - s0) / double(s1 - s0);
      const double y = (h - bottom) - (h - top - bottom) * (std::log10(p.loss) - lo) / (hi - lo);
      return cv::Point(int(std::lround(x)), int(std::lround(y)));
    };
    const cv::Scalar colours[] = {{200, 80, 0}, {0, 120, 220}, {40, 160, 40}, {160, 0, 160}};
    std::map<std::string, std::vector<cv::Point>> lines;
    std::vector<std::string> order;
    for (const auto& p : pts) {
      if (!lines.count(p.stage)) order.push_back(p.stage);
      lines[p.stage].push_back(px(p));
    }
    for (std::size_t i = 0; i < order.size(); ++i) {
      const auto& line = lines[order[i]];
      cv::polylines(img, line, false, colours[i % 4], 1, cv::LINE_AA);
      cv::putText(img, order[i], {left + 10, top + 20 + 18 * int(i)}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  colours[i % 4], 1, cv::LINE_AA);
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", std::pow(10.0, hi));
    cv::putText(img, buf, {5, top + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "%.3g", std::pow(10.0, lo));
    cv::putText(img, buf, {5, h - bottom}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "step %ld", s0);
    cv::putText(img, buf, {left, h - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "step %ld", s1);
    cv::putText(img, buf, {w - right - 90, h - bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  cv::putText(img, "loss (log scale)", {w / 2 - 60, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              {0, 0, 0}, 1, cv::LINE_AA);
  write_png(path, img);
}

}  // namespace freehoi
