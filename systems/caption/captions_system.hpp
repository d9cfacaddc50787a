// System: ClipMeta + PartContacts -> Captions (paper §3.3): the SSC from the SSv2 label, and
// the DSC from a VLM answer file when one is given and valid, else the rule-based default
// (dsc.hpp). Answers: <dsc_dir>/<video_id>.json, the VLM's raw reply to the prompt
// `freehoi dsc-prompts` wrote. A refused answer keeps the sample, with the rule-based DSC and
// the reason in Captions.dsc_rejection.
#pragma once

#include <string>

#include "engine/system.hpp"

namespace freehoi {

System make_captions_system(const std::string& dsc_dir = "");

}  // namespace freehoi
