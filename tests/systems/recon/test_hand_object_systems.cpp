// Stage 3's systems (hand_object_systems.hpp): each reads only what stages 1-2 or an earlier
// step of the stage wrote, and together they record every setting of the stage in Provenance,
// each with the value the stage was given.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "engine/settings.hpp"
#include "systems/recon/hand_object_systems.hpp"
#include "systems/recon/recon_state.hpp"

namespace freehoi {
namespace {

TEST(HandObjectSystems, EachStepReadsWhatStagesOneAndTwoOrAnEarlierStepWrote) {
  const auto model = std::make_shared<const HandModel>(load_hand_model("builtin-right"));
  const std::vector<System> systems = make_hand_object_systems(model);
  ASSERT_EQ(systems.size(), 6u);
  std::set<ComponentTypeId> written = {
      component_info<CanonicalObject>().type, component_info<ObjectInCamera>().type,
      component_info<PairImages>().type, component_info<HandInCamera>().type,
      component_info<ObjectElevation>().type};
  std::set<ComponentTypeId> stage_outputs;
  for (const System& s : systems) {
    for (const ComponentInfo* r : s.reads)
      EXPECT_TRUE(written.count(r->type))
          << s.name << " reads " << r->name << ", which nothing before it writes";
    for (const ComponentInfo* w : s.writes) {
      EXPECT_FALSE(stage_outputs.count(w->type)) << w->name << " is written twice";
      written.insert(w->type), stage_outputs.insert(w->type);
    }
  }
  // The stored sample comes from the last step alone.
  EXPECT_EQ(systems.back().name, "object_world");
  EXPECT_EQ(systems.back().writes.size(), 8u);
}

TEST(HandObjectSystems, ProvenanceRecordsEverySettingWithItsValue) {
  const auto model = std::make_shared<const HandModel>(load_hand_model("builtin-right"));
  HandObjectSettings set;
  set.contact_m = 0.0123, set.zone_dilate_px = 3, set.final_pass_extra = 5;
  set.keypoint_min_confidence = 0.42, set.scale.near_px = 9, set.object_points = 777;
  const nlohmann::json all = settings_to_json(set);
  std::set<std::string> recorded;
  for (const System& s : make_hand_object_systems(model, set)) {
    EXPECT_EQ(s.settings.at("model"), model->name) << s.name;
    for (const auto& [key, value] : s.settings.items()) {
      if (key == "model") continue;
      ASSERT_TRUE(all.contains(key)) << s.name << " records " << key;
      EXPECT_EQ(value, all.at(key)) << s.name << " records " << key;
      recorded.insert(key);
    }
  }
  for (const auto& [key, value] : all.items())
    EXPECT_TRUE(recorded.count(key)) << "no step of stage 3 records " << key;
}

}  // namespace
}  // namespace freehoi
