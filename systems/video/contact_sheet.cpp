#include "systems/video/contact_sheet.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace freehoi {

namespace {

cv::Mat overlay(const cv::Mat& frame, const cv::Mat& mask, const cv::Scalar& colour) {
  cv::Mat out = frame.clone(), tint(frame.size(), frame.type(), colour);
  cv::Mat blended;
  cv::addWeighted(frame, 0.45, tint, 0.55, 0, blended);
  blended.copyTo(out, mask);
  return out;
}

}  // namespace

void write_contact_sheet(const std::string& path, const FramePair& fp, const Masks& m) {
  const cv::Mat ref = cv::imdecode(fp.ref_png, cv::IMREAD_COLOR);
  const cv::Mat hoi = cv::imdecode(fp.hoi_png, cv::IMREAD_COLOR);
  const cv::Mat mref = cv::imdecode(m.ref_object_png, cv::IMREAD_GRAYSCALE);
  const cv::Mat mobj = cv::imdecode(m.hoi_object_png, cv::IMREAD_GRAYSCALE);
  const cv::Mat mhand = cv::imdecode(m.hoi_hand_png, cv::IMREAD_GRAYSCALE);
  const cv::Mat minp = cv::imdecode(m.inpaint_png, cv::IMREAD_GRAYSCALE);
  for (const cv::Mat* x : {&ref, &hoi, &mref, &mobj, &mhand, &minp})
    if (x->empty() || x->size() != ref.size())
      throw std::runtime_error("contact sheet " + path + ": an image or mask does not decode");
  std::vector<cv::Mat> tiles = {ref, hoi, overlay(ref, mref, {0, 200, 0}),
                                overlay(overlay(hoi, mobj, {0, 200, 0}), mhand, {0, 0, 220}),
                                overlay(hoi, minp, {220, 80, 0})};
  const std::vector<std::string> captions = {"ref " + std::to_string(fp.ref_frame),
                                             "hoi " + std::to_string(fp.hoi_frame), "M_ref",
                                             "masks at hoi", "M_inpaint"};
  for (std::size_t i = 0; i < tiles.size(); ++i)
    cv::putText(tiles[i], captions[i], {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1);
  cv::Mat sheet;
  cv::hconcat(tiles, sheet);
  if (!cv::imwrite(path, sheet)) throw std::runtime_error("cannot write " + path);
}

}  // namespace freehoi
