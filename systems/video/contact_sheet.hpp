// A picture of one O2HOI pair for a person to check: reference frame | chosen frame |
// reference with its object mask | chosen frame with hand (red) and object (green) masks |
// chosen frame with M_inpaint (blue), each captioned.
#pragma once

#include <string>

#include "components/frame_pair.hpp"
#include "components/masks.hpp"

namespace freehoi {

// Writes the sheet as PNG; throws std::runtime_error when the images cannot be decoded.
void write_contact_sheet(const std::string& path, const FramePair& pair, const Masks& masks);

}  // namespace freehoi
