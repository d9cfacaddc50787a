// Parametric everyday objects for TOUCH's training data (`freehoi synth-objects`): graspable
// things at real sizes, each instance's dimensions drawn uniformly from its category's ranges.
//
// Frame and units: metres, y up, the object resting on y = 0 (its lowest point), centred on the
// y axis (x and z of its bounding box centred on 0). Faces counter-clockwise seen from outside.
//
// Every shape is built from closed surfaces of a sphere's topology (a surface of revolution of a
// profile running from the axis back to the axis, a superquadric, a tube swept along a curve
// with its ends closed to points), so each part is watertight by construction: every edge is
// shared by exactly two faces, in opposite directions, and V - E + F = 2 per part. Objects with
// a handle, a blade or a head are two parts that overlap where they join (the join is not
// remeshed: a parity inside-test counts the small overlap as outside).
//
// Categories and their parameter ranges (metres; all dimensions uniform in the range):
//   mug           body radius 0.035-0.045, height 0.08-0.105, wall 0.003-0.006, base 0.005-0.01;
//                 handle tube radius 0.005-0.008 reaching 0.022-0.032 out from the wall, over
//                 0.5-0.7 of the height (the handle's ends sink into the wall)
//   cup           top radius 0.035-0.045, bottom 0.6-0.85 of it, height 0.08-0.12,
//                 wall 0.002-0.004, base 0.004-0.008 (no handle)
//   bottle        body radius 0.03-0.045, height 0.18-0.30, shoulder at 0.55-0.75 of the height,
//                 neck radius 0.011-0.016 (closed: the cap is part of it)
//   can           radius 0.026-0.034, height 0.09-0.17, rims bevelled by 0.002-0.004
//   bowl          rim radius 0.06-0.10, depth 0.04-0.08, wall 0.003-0.006, foot 0.4-0.6 of the rim
//   plate         radius 0.09-0.14, rim height 0.015-0.03, thickness 0.003-0.006, flat centre
//                 0.55-0.7 of the radius
//   box           width 0.08-0.30, height 0.05-0.20, depth 0.08-0.30, edge exponent 0.15-0.3
//   book          width 0.13-0.22, thickness 0.01-0.05 (lying flat), length 0.18-0.30
//   phone         width 0.065-0.08, thickness 0.007-0.01 (lying flat), length 0.14-0.17
//   remote        width 0.04-0.055, thickness 0.015-0.025 (lying flat), length 0.15-0.22
//   ball          radius 0.03-0.12
//   apple         radius 0.035-0.045, height 0.85-1.0 of the width, dimples 0.1-0.2 of the radius
//   banana        length along its arc 0.15-0.22, radius 0.016-0.02, bend radius 0.12-0.2
//                 (lying on its side)
//   knife         blade 0.10-0.20 long, 0.015-0.035 high, 0.002-0.003 thick; handle 0.09-0.12
//                 long, 0.01-0.013 thick (lying flat)
//   spoon         length 0.14-0.20; bowl 0.04-0.06 long, half-width 0.018-0.025; handle
//                 half-width 0.005-0.008, 0.003-0.005 thick (lying flat)
//   spray_bottle  body radius 0.03-0.04, height 0.15-0.22; head 0.05-0.07 long, 0.03-0.04 high
//                 and 0.025-0.035 wide on top, reaching forward over the body
// The ranges are everyday sizes (a 250-350 ml mug, a 0.5-1.5 l bottle, a 330-500 ml can, a
// dinner plate, a paperback to a hardback, a smartphone), not measured from a dataset.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "components/object_mesh.hpp"
#include "engine/system.hpp"

namespace freehoi {

// The category names, in the order above.
const std::vector<std::string>& everyday_categories();

// One instance of `category` drawn from `seed` (the same seed gives the same mesh on every
// platform: the draws use the generator's raw bits, not std::uniform_real_distribution).
// Throws std::invalid_argument for an unknown category.
ObjectMesh make_everyday_object(const std::string& category, std::uint64_t seed);

// The seed of instance `key` (e.g. "mug/000017") of a run seeded `run_seed`.
std::uint64_t everyday_instance_seed(std::uint64_t run_seed, const std::string& key);

// System: SourceFile (category; key, whose instance seed it is) -> ObjectMesh.
System make_everyday_object_system(std::uint64_t run_seed);

}  // namespace freehoi
