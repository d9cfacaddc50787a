// The reconstruction contact sheet of one clip (`reconstruct --contact-sheets DIR`): a picture
// a person can check stage by stage, also for clips that failed part way.
//
//   row 1: I_ref with M_ref (green)  | I_hoi with M_inpaint (yellow) | stage 1: the initial
//          hand over I_hoi, the elevation and its score
//   row 2: stage 2: the aligned object over I_hoi, its soft IoU | stage 3: the refined hand
//          and object over I_hoi | the failure, if any, in words
//   row 3: the sample from front, side and top with the hand's contacts in red (render_entity)
// Panels of stages the clip did not reach are grey. Reads the transient components of a
// reconstruct run (recon_state.hpp), so it is drawn while the entity is still in the graph.
#pragma once

#include <opencv2/core.hpp>

#include "engine/component_access.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

cv::Mat reconstruction_sheet(const ComponentAccess& entity, const HandModel& model);

}  // namespace freehoi
