#include "graphs/build_dataset.hpp"

#include "engine/process_memory.hpp"

namespace freehoi {

BuildDatasetResult build_dataset(const BuildDatasetOptions& o) {
  BuildDatasetResult r;
  ConstructOptions con;
  static_cast<ConstructStages&>(con) = o.construct;
  con.input_dir = o.input_dir;
  con.store_dir = o.run.part.whole() ? o.store_dir + ".unsplit" : o.store_dir;
  con.run = o.run;
  ConstructDownstream more;
  more.name = "build-dataset";
  std::shared_ptr<const HandModel> model;
  more.add_systems = [&](Scheduler& graph) {
    model = add_reconstruct_systems(graph, o.reconstruct);
  };
  more.on_entity = [&](EntityRecord& e) {
    write_reconstruction_sheet(e, o.reconstruct, *model);
    r.reconstruct.count(e);
  };
  more.on_summary = [&](const PipelineSummary& s) { r.reconstruct.finish(s, con.store_dir); };
  r.construct = construct(con, &more);
  r.streaming_peak_bytes = r.peak_bytes = peak_resident_bytes();
  if (r.construct.interrupted || !o.run.part.whole()) return r;  // a part: merge, then split
  SplitStoreOptions split;
  split.replace_output = o.run.resume;  // the split is made again from every sample
  split.input_store = con.store_dir;
  split.output_store = o.store_dir;
  split.split = o.split;
  split.run = o.run;
  r.split = split_store(split);
  r.peak_bytes = peak_resident_bytes();
  return r;
}

}  // namespace freehoi
