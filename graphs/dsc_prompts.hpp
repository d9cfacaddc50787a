// freehoi dsc-prompts: the appendix's DSC prompt for every reconstructed sample of a store,
// with the pictures a VLM is shown, for a user's own VLM (paper §3.3; no VLM runs here).
//
// Writes, per sample with ClipMeta and PartContacts (failed samples are left out):
//   OUT/<video_id>/prompt.txt    the prompt (dsc_prompt), UTF-8
//   OUT/<video_id>/hoi.png       the interaction frame I_hoi (FramePair), when stored
//   OUT/<video_id>/render.png    the reconstructed hand and object (front, side, top)
//   OUT/prompts.jsonl            one JSON line per sample: {"video_id", "prompt", "images",
//                                "answer"}, "answer" being where `--dsc OUT/answers` looks:
//                                OUT/answers/<video_id>.json, the VLM's raw reply
#pragma once

#include <cstddef>
#include <string>

namespace freehoi {

struct DscPromptsResult {
  std::size_t written = 0, skipped = 0;  // skipped: failed or without part contacts
};

DscPromptsResult write_dsc_prompts(const std::string& store_dir, const std::string& out_dir);

}  // namespace freehoi
