#include "systems/hand/perturb_pose.hpp"

#include <random>

#include "components/mano_params.hpp"

namespace freehoi {

System make_perturb_pose_system(double pose_rad, double transl_m, std::uint64_t seed) {
  System s = make_system("perturb_pose", [=](EntityId id, ManoParams& p) {
    std::mt19937_64 rng(id ^ seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& a : p.hand_pose) a += static_cast<float>(pose_rad * u(rng));
    for (auto& t : p.transl) t += static_cast<float>(transl_m * u(rng));
  });
  s.settings = {{"pose_rad", pose_rad}, {"transl_m", transl_m}, {"seed", seed}};
  return s;
}

}  // namespace freehoi
