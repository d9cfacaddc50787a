#include "systems/video/pair_o2hoi.hpp"

#include <opencv2/imgcodecs.hpp>

#include "components/clip_meta.hpp"
#include "components/failure_categories.hpp"
#include "components/frame_pair.hpp"
#include "components/masks.hpp"
#include "components/quality.hpp"
#include "engine/source_file.hpp"
#include "systems/video/video_reader.hpp"

namespace freehoi {

namespace {

std::vector<std::uint8_t> png(const cv::Mat& m) {
  std::vector<std::uint8_t> out;
  cv::imencode(".png", m, out);
  return out;
}

}  // namespace

System make_pair_o2hoi_system(std::shared_ptr<const SomethingElseIndex> boxes,
                              std::shared_ptr<const MaskProvider> masks,
                              std::shared_ptr<const CorrespondenceProvider> matcher,
                              const PairingSettings& pairing) {
  System s = make_system("pair_o2hoi", [boxes, masks, matcher, pairing](
                                           const SourceFile& src, const ClipMeta& meta,
                                           const Quality&, FramePair& fp, Masks& out) {
    DecodedClip clip;
    try {
      clip = decode_clip(src.path);
    } catch (const std::exception& e) {
      throw ComponentError("SourceFile", e.what(), {}, kOtherFailure);  // an unreadable video
    }
    const std::optional<ClipBoxes> b = boxes->find(meta.video_id);
    if (b && !b->frames.empty() && b->frames.back().index >= static_cast<int>(clip.frames.size()))
      throw ComponentError(
          "ClipMeta",
          "boxes annotate frame " + std::to_string(b->frames.back().index + 1) +
              ", the video has " + std::to_string(clip.frames.size()) + " frames",
          {{"annotated_frames", b->frames.back().index + 1}, {"video_frames", clip.frames.size()}},
          kOtherFailure);
    ClipMasks m(*masks, meta.video_id, clip.frames, b ? &*b : nullptr);
    PairingResult r;
    try {
      r = pair_frames(meta.video_id, clip.frames, m, *matcher, pairing);
    } catch (const std::runtime_error& e) {
      throw ComponentError("Masks", e.what(), {}, kOtherFailure);  // an unreadable mask file
    }
    if (!r.ok) throw ComponentError("FramePair", r.reason, {}, kNoO2hoiPair);
    fp.ref_frame = r.ref_frame;
    fp.hoi_frame = r.hoi_frame;
    fp.ref_png = png(clip.frames[static_cast<std::size_t>(r.ref_frame)]);
    fp.hoi_png = png(clip.frames[static_cast<std::size_t>(r.hoi_frame)]);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j)
        fp.affine_hoi(i, j) = static_cast<float>(r.affine_hoi.at<double>(i, j));
    fp.candidate_frames.assign(r.candidates.begin(), r.candidates.end());
    fp.angle_deg.assign(r.angle_deg.begin(), r.angle_deg.end());
    fp.iou.assign(r.iou.begin(), r.iou.end());
    out.ref_object_png = png(m.object(r.ref_frame));
    out.hoi_object_png = png(m.object(r.hoi_frame));
    out.hoi_hand_png = png(m.hand(r.hoi_frame));
    out.inpaint_png = png(r.inpaint_mask);
  });
  s.settings = {{"pairing", settings_to_json(pairing)},
                {"masks", masks->name()},
                {"matches", matcher->name()}};
  return s;
}

}  // namespace freehoi
