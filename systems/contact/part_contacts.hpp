// System: ContactMaps (hand side) + HandVertices -> PartContacts (17 parts and the 7-bit
// label), with the part labels of the hand model the vertices came from: `model` when given
// (vertices of another model are an error), else the model each HandVertices names
// (labelled_hand), so one run can hold several hand models.
#pragma once

#include <memory>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

System make_part_contacts_system(std::shared_ptr<const HandModel> model, int min_vertices = 1);

}  // namespace freehoi
