#include "synthetic.hpp"

#include <cmath>
#include <string>

#include "components/catalog.hpp"

namespace freehoi::bench {

namespace {
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}
const char* kGroups[] = {"push",  "pull",    "grasp", "lift", "poke",  "rotate",
                         "slide", "squeeze", "tilt",  "wipe", "place", "throw"};
}  // namespace

void make_synthetic_entity(EntityRecord& e, std::uint64_t i, std::size_t bytes) {
  e.set_id(i);
  const int n = static_cast<int>(bytes / 24);
  ObjectPoints p;
  p.points.resize(n, 3);
  p.normals.resize(n, 3);
  const double phase = static_cast<double>(mix(i) % 1000) / 1000.0;
  for (int k = 0; k < n; ++k) {
    const double u = k * 0.013 + phase, v = k * 0.0071;
    p.points.row(k) << static_cast<float>(std::cos(u) * std::sin(v)),
        static_cast<float>(std::sin(u) * std::sin(v)), static_cast<float>(std::cos(v));
    p.normals.row(k) = p.points.row(k);
  }
  p.scale_m = 0.05f + static_cast<float>(phase) * 0.1f;
  e.emplace(std::move(p));
  ClipMeta clip;
  clip.video_id = std::to_string(i);
  clip.action_group = kGroups[mix(i) % 12];
  clip.object_noun = "object" + std::to_string(mix(i + 1) % 40);
  clip.template_label = "Pushing [something] from left to right";
  clip.num_frames = 48;
  clip.fps = 12;
  e.emplace(clip);
  Camera cam;
  cam.K << 300, 0, 160, 0, 300, 120, 0, 0, 1;
  cam.image_size = {320, 240};
  e.emplace(cam);
  ManoParams mano;
  for (int k = 0; k < 45; ++k)
    mano.hand_pose[k] = static_cast<float>((mix(i * 45 + k) % 1000) / 1000.0);
  e.emplace(mano);
  e.emplace(PartContacts{{}, static_cast<std::uint8_t>(mix(i + 2) % 128)});
  e.emplace(Split{static_cast<std::uint8_t>(1 + mix(i + 3) % 3)});
  e.emplace(SourceFile{"synthetic/" + std::to_string(i), "", ""});
}

void make_index_entity(EntityRecord& e, std::uint64_t i) {
  e.set_id(i);
  ClipMeta clip;
  clip.action_group = kGroups[mix(i) % 12];
  clip.object_noun = "object" + std::to_string(mix(i + 1) % 40);
  e.emplace(clip);
  e.emplace(PartContacts{{}, static_cast<std::uint8_t>(mix(i + 2) % 128)});
  e.emplace(Split{static_cast<std::uint8_t>(1 + mix(i + 3) % 3)});
}

}  // namespace freehoi::bench
