#include "graphs/hoi_demo.hpp"

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_source.hpp"
#include "graphs/object_actions.hpp"
#include "systems/caption/captions_system.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/hand/perturb_pose.hpp"
#include "systems/hand/pose_hand_system.hpp"
#include "systems/hand/scripted_placement.hpp"

namespace freehoi {

HoiDemoResult build_hoi_demo(const HoiDemoOptions& o) {
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  const bool place = o.samples_store.empty();
  Scheduler graph;
  if (place) graph.add(make_scripted_placement_system(model));
  if (place && o.refine) graph.add(make_refine_hand_system(model, o.refinement));
  if (o.pose_noise_rad > 0 || o.translation_noise_m > 0)
    graph.add(make_perturb_pose_system(o.pose_noise_rad, o.translation_noise_m, o.seed));
  graph.add(make_pose_hand_system(model));
  graph.add(make_contact_map_system());
  graph.add(make_part_contacts_system(model));
  graph.add(make_captions_system());  // SSC and the rule-based DSC: what TOUCH trains on

  StoreReader reader(place ? o.objects_store : o.samples_store, component_catalog());
  ObjectActionsSource objects(reader, o.object_size_m);
  StoreSource samples(
      reader, {"SourceFile", "ClipMeta", "ObjectMesh", "ObjectPoints", "ManoParams", "Failure"});
  EntitySource& source = place ? static_cast<EntitySource&>(objects) : samples;
  StoreWriter store(o.out_store, component_catalog(), o.run);
  // One sample a message: refinement makes each ~0.5 s, spread them over the cores.
  const PipelineSummary s =
      run_to_store(graph, source, store, pipeline_options("hoi-demo", o.run, 1));
  return {s.stored, s.failed, s.interrupted};
}

}  // namespace freehoi
