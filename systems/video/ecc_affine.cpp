#include "systems/video/ecc_affine.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace freehoi {

namespace {

cv::Mat grey_float(const cv::Mat& image) {
  cv::Mat grey, out;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  grey.convertTo(out, CV_32F);
  return out;
}

cv::Point2d centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

struct Alignment {
  cv::Mat W;        // 2x3 CV_32F, template (crop) pixels -> input pixels
  double rho = -1;  // the correlation reached (-1: ECC failed at its first step)
};

// One ECC step at a time, keeping the best warp: with a mask, OpenCV's iteration does not
// climb monotonically (the set of pixels it counts moves with the warp), and run to its end
// it drifts off a correct alignment on smooth shading (measured on the test's scene: rho
// 0.9998 after two steps, NaN after forty). A call returns the correlation of the warp it
// was given, then steps.
Alignment align_from(const cv::Mat& templ, const cv::Mat& input, const cv::Mat& input_mask,
                     cv::Mat W, int iterations) {
  const cv::TermCriteria one_step(cv::TermCriteria::COUNT, 1, 0);
  double rho = -1;
  for (const int motion : {cv::MOTION_EUCLIDEAN, cv::MOTION_AFFINE}) {
    cv::Mat best = W.clone();
    rho = -1;  // the stage's best (its first call measures the warp the last stage left)
    for (int i = 0; i < iterations; ++i) {
      const cv::Mat given = W.clone();
      double r = 0;
      try {
        r = cv::findTransformECC(templ, input, W, motion, one_step, input_mask, 5);
      } catch (const cv::Exception&) {
        break;  // "NaN encountered", "the algorithm stopped before its convergence"
      }
      if (!(r > rho + 1e-7)) break;
      rho = r;
      best = given;
    }
    W = best;
  }
  return {W, rho};
}

}  // namespace

cv::Point2d mask_fit_translation(const cv::Mat& ref_mask, const cv::Mat& mask,
                                 const cv::Mat& hand_mask) {
  const cv::Rect box = cv::boundingRect(ref_mask);
  cv::Mat score_map(mask.size(), CV_32F, cv::Scalar(-1));
  if (!hand_mask.empty()) score_map.setTo(0, hand_mask);
  score_map.setTo(1, mask);
  cv::Mat templ, score;
  cv::compare(ref_mask(box), 0, templ, cv::CMP_GT);
  templ.convertTo(templ, CV_32F, 1.0 / 255);
  cv::matchTemplate(score_map, templ, score, cv::TM_CCORR);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
  return {static_cast<double>(best.x - box.x), static_cast<double>(best.y - box.y)};
}

std::optional<EccAffine> ecc_affine(const cv::Mat& ref, const cv::Mat& ref_mask,
                                    const cv::Mat& image, const cv::Mat& mask,
                                    const EccAffineSettings& s, const cv::Mat& hand_mask) {
  if (cv::countNonZero(ref_mask) == 0 || cv::countNonZero(mask) == 0) return std::nullopt;
  const cv::Rect box = cv::boundingRect(ref_mask);
  const cv::Rect crop = cv::Rect(box.x - s.border_px, box.y - s.border_px,
                                 box.width + 2 * s.border_px, box.height + 2 * s.border_px) &
                        cv::Rect(0, 0, ref.cols, ref.rows);
  const cv::Mat templ = grey_float(ref)(crop).clone();
  const cv::Mat input = grey_float(image);
  cv::Mat input_mask;
  cv::compare(mask, 0, input_mask, cv::CMP_GT);
  // W maps template (crop) pixels to input pixels: x_crop -> x_ref = x_crop + tl.
  auto start = [&](const cv::Point2d& shift) -> cv::Mat {
    return (cv::Mat_<float>(2, 3) << 1, 0, crop.x + shift.x, 0, 1, crop.y + shift.y);
  };
  Alignment best = align_from(templ, input, input_mask, start(centroid(mask) - centroid(ref_mask)),
                              s.iterations);
  const Alignment fit =
      align_from(templ, input, input_mask, start(mask_fit_translation(ref_mask, mask, hand_mask)),
                 s.iterations);
  if (fit.rho > best.rho) best = fit;
  const cv::Mat& W = best.W;
  const double rho = best.rho;
  if (!(rho >= s.min_rho)) return std::nullopt;
  cv::Mat W64;
  W.convertTo(W64, CV_64F);
  cv::Mat L = W64(cv::Rect(0, 0, 2, 2));
  cv::Mat sv;
  cv::SVD::compute(L, sv, cv::SVD::NO_UV);
  if (sv.at<double>(0) > 2 || sv.at<double>(1) < 0.5) return std::nullopt;
  // x_ref -> W (x_ref - tl) = L x_ref + (w - L tl).
  EccAffine out;
  out.affine = W64.clone();
  const cv::Mat tl = (cv::Mat_<double>(2, 1) << crop.x, crop.y);
  out.affine.col(2) = W64.col(2) - L * tl;
  out.rho = rho;
  return out;
}

}  // namespace freehoi
