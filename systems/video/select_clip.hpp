// The clip filter as a system: SourceFile + ClipMeta (+ the clip's Something-Else boxes) ->
// Quality{filter_steps_passed}. A clip the filter stops fails with
//   component "ClipMeta", category kClipFiltered, detail {"step": S, "step_name": "...",
//   "passed": S - 1}
// (S is the 1-based step that rejected it; a video that cannot be opened stops at step 1 with
// component "SourceFile"), so reports count the steps from fields, never from message text.
#pragma once

#include <memory>

#include "engine/failure.hpp"
#include "engine/system.hpp"
#include "systems/video/clip_filter.hpp"
#include "systems/video/something_else_index.hpp"

namespace freehoi {

// `boxes` is shared by the workers (read-only).
System make_select_clip_system(std::shared_ptr<const SomethingElseIndex> boxes,
                               const ClipFilterSettings& settings = {});

// Filter steps a clip passed, from its Failure (kClipFilterSteps when it is not the filter's).
int filter_steps_passed(const Failure* failure);

}  // namespace freehoi
