#include "graphs/synth_hoi.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "components/catalog.hpp"
#include "components/quality.hpp"
#include "engine/failure.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/object_actions.hpp"
#include "systems/caption/captions_system.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/eval/penetration_quality.hpp"
#include "systems/hand/pose_hand_system.hpp"
#include "systems/hand/scripted_placement.hpp"
#include "systems/recon/recon_systems.hpp"

namespace freehoi {

namespace {

System make_plausible_system(double max_pd_cm) {
  // Declares ManoParams written (it is left as it is) so that the systems after it, which read
  // ManoParams, run only on the samples it passed.
  System s = make_system("plausible", [max_pd_cm](const Quality& q, ManoParams&) {
    const double pd = q.get("refined_pd_cm"), contact = q.get("refined_contact");
    if (!(pd <= max_pd_cm))
      throw ComponentError("ManoParams", "the refined hand is still inside the object",
                           {{"pd_cm", pd}, {"max_pd_cm", max_pd_cm}}, kPoseFailure);
    if (contact != 1.0)
      throw ComponentError("ManoParams", "the refined hand does not touch the object",
                           {{"pd_cm", pd}}, kNonInteractive);
  });
  s.settings = {{"max_pd_cm", max_pd_cm}};
  return s;
}

}  // namespace

SynthHoiResult synth_hoi(const SynthHoiOptions& o) {
  if (o.samples <= 0) throw std::invalid_argument("synth-hoi: --samples must be positive");
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  Scheduler graph;
  graph.add(make_varied_placement_system(model, o.seed));
  graph.add(make_penetration_quality_system(model, "placed_"));
  graph.add(make_refine_hand_system(model, o.refinement));
  graph.add(make_penetration_quality_system(model, "refined_"));
  graph.add(make_plausible_system(o.max_pd_cm));
  graph.add(make_pose_hand_system(model));
  graph.add(make_contact_map_system());
  graph.add(make_part_contacts_system(model));
  graph.add(make_captions_system());

  const std::string unsplit = o.run.part.whole() ? o.out_store + ".unsplit" : o.out_store;
  SynthHoiResult r;
  {
    StoreReader objects(o.objects_store, component_catalog());
    ObjectActionsSource source(objects, o.object_size_m, o.samples);
    StoreWriter store(unsplit, component_catalog(), o.run);
    // One sample a message: each is a refinement (0.1-1 s), spread them over the cores.
    const PipelineSummary s =
        run_to_store(graph, source, store, pipeline_options("synth-hoi", o.run, 1));
    r.written = s.stored;
    r.failed = s.failed;
    r.skipped = s.skipped;
    r.other_parts = s.other_parts;
    r.failures = s.failures;
    r.interrupted = s.interrupted;
  }
  if (r.interrupted) return r;

  r.placed = summarize_penetration(unsplit, "placed_");
  r.refined = summarize_penetration(unsplit, "refined_");
  if (!o.run.part.whole()) return r;  // a part: merge the parts, then split

  SplitStoreOptions split;
  split.replace_output = o.run.resume;  // the split is made again from every sample
  split.input_store = unsplit;
  split.output_store = o.out_store;
  split.split = o.split;
  split.run = o.run;
  r.split = split_store(split);
  r.interrupted = r.split.interrupted;
  return r;
}

}  // namespace freehoi
