// The ContactGen-style baseline's hand placement (Table 1's contact-only row): from contact
// maps alone, put the hand where its contact vertices meet the object's contact points. The
// optimisation that follows it (refine_hand with the global placement free, towards the same
// maps) is contactgen_settings() in tta_system.hpp; together they are the "contact-only model
// with optimisation post-processing" the paper compares with. Not ContactGen itself (no part or
// direction maps, no its grasp optimiser): named `contactgen-style` in stores and docs.
//
// The placement, rigid (finger pose zero, shape zero):
//   H = the hand's rest vertices with hand_contact = 1 (all of them when none is), in metres
//   O = the object points with object_contact = 1 (all of them when none is), in metres
//   for each of 96 start rotations R_k (the cube group's 24, each also turned 45 degrees about
//   x, y and z):
//     R, t = R_k, centroid(O) - R_k centroid(H)
//     `icp_iterations` times: pair each R h + t with its nearest point of O (a k-d tree), then
//       R, t = the least-squares rigid transform of those pairs (Umeyama 1991, no scale)
//     score_k = mean distance of the pairs (metres)
//   keep the lowest score (ties: the first k): ManoParams with global_rot = log(R) (axis-angle)
//   and transl chosen so that the model's forward gives R v + t for every rest vertex v.
// Deterministic: no randomness.
#pragma once

#include <cstdint>
#include <vector>

#include "components/mano_params.hpp"
#include "engine/field.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

struct ContactFit {
  ManoParams hand;              // metres, radians; side from the model
  double mean_distance_m = 0;   // the kept rotation's ICP score
  bool hand_contacts = true;    // false: no vertex was predicted in contact (all were used)
  bool object_contacts = true;  // false: no object point was (all were used)
};

// object_m (N, 3) metres; object_contact (N,) and hand_contact (V,) 0/1. Throws
// std::invalid_argument for empty points or maps of the wrong sizes.
ContactFit fit_hand_to_contacts(const HandModel& model, const PointsXd& object_m,
                                const std::vector<std::uint8_t>& object_contact,
                                const std::vector<std::uint8_t>& hand_contact,
                                int icp_iterations = 20);

}  // namespace freehoi
