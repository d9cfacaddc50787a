#include "graphs/reconstruct.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_source.hpp"
#include "systems/caption/captions_system.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/contact/part_contacts.hpp"
#include "systems/recon/recon_sheet.hpp"
#include "systems/recon/recon_state.hpp"
#include "systems/render/previews.hpp"

namespace freehoi {

std::string ReconstructResult::report_table() const {
  std::ostringstream o;
  o << std::fixed << std::setprecision(1);
  o << "| category | clips | share |\n|---|---:|---:|\n";
  const double n = std::max<double>(1, static_cast<double>(written));
  o << "| reconstructed | " << reconstructed << " | "
    << 100.0 * static_cast<double>(reconstructed) / n << " % |\n";
  for (const auto& [cat, count] : failure_categories)
    o << "| " << cat << " | " << count << " | " << 100.0 * static_cast<double>(count) / n
      << " % |\n";
  return o.str();
}

std::shared_ptr<const HandModel> add_reconstruct_systems(Scheduler& graph,
                                                         const ReconstructStages& o) {
  std::shared_ptr<const ObjectMeshProvider> meshes;
  if (!o.meshes_dir.empty())
    meshes = std::make_shared<InstantMeshDirectory>(o.meshes_dir);
  else if (!o.mesh_library.empty())
    meshes = std::make_shared<MeshLibraryRetrieval>(o.mesh_library);
  else
    throw std::invalid_argument(
        "reconstruct: give --meshes DIR (InstantMesh) or --mesh-library STORE (stand-in)");
  auto model = std::make_shared<const HandModel>(load_hand_model(o.hand));
  graph.add(make_pair_images_system(o.depth_dir));
  graph.add(make_object_init_system(meshes, o.object));
  graph.add(make_elevation_system(o.elevation, o.object_scores, o.min_object_score));
  HandInitSettings hands = o.hand_init;
  hands.hamer_dir = o.hands_dir;
  hands.keypoints_dir = o.keypoints_dir;
  hands.focal_from_depth = o.hand_init.focal_from_depth && o.hand_object.depth_metric;
  graph.add(make_hand_init_system(model, hands));
  graph.add(make_camera_alignment_system(o.alignment));
  for (System& s : make_hand_object_systems(model, o.hand_object)) graph.add(std::move(s));
  graph.add(make_contact_map_system(o.contacts));
  graph.add(make_part_contacts_system(model));
  graph.add(make_captions_system(o.dsc_dir));
  if (!o.contact_sheets_dir.empty()) std::filesystem::create_directories(o.contact_sheets_dir);
  return model;
}

void use_synthetic_clip_adapters(ReconstructStages& o, const std::string& dir) {
  o.meshes_dir = dir + "/meshes";
  o.hands_dir = dir + "/hamer";
  o.keypoints_dir = dir + "/openpose";
  // The depth the clips' input profile wrote: metric, relative (a monocular network's), or none.
  o.depth_dir.clear();
  if (std::filesystem::is_directory(dir + "/depth")) {
    o.depth_dir = dir + "/depth";
  } else if (std::filesystem::is_directory(dir + "/depth-relative")) {
    o.depth_dir = dir + "/depth-relative";
    o.hand_object.depth_metric = false;
  }
}

void write_reconstruction_sheet(const EntityRecord& e, const ReconstructStages& o,
                                const HandModel& model) {
  if (o.contact_sheets_dir.empty()) return;
  if (const ClipMeta* meta = e.find<ClipMeta>(); meta && e.find<PairImages>())
    write_png(o.contact_sheets_dir + "/" + meta->video_id + ".png", reconstruction_sheet(e, model));
}

void ReconstructResult::count(const EntityRecord& e) {
  if (const Failure* f = e.find<Failure>())
    ++failure_categories[f->category.empty() ? kOtherFailure : f->category];
  else
    ++reconstructed;
}

void ReconstructResult::finish(const PipelineSummary& s, const std::string& store_dir) {
  read = s.entities + s.skipped;
  written = s.stored;
  failed = s.failed;
  skipped = s.skipped;
  duplicates = s.duplicates;
  interrupted = s.interrupted;
  nlohmann::json report{{"read", read},
                        {"written", written},
                        {"reconstructed", reconstructed},
                        {"failed", failed},
                        {"failure_categories", failure_categories},
                        {"failures_by_system", s.failures}};
  std::ofstream(store_dir + "/reconstruct_report.json") << report.dump(2);
  std::ofstream(store_dir + "/reconstruct_report.md") << report_table();
}

ReconstructResult reconstruct(const ReconstructOptions& o) {
  Scheduler graph;
  const auto model = add_reconstruct_systems(graph, o);
  StoreReader input(o.construct_store, component_catalog());
  StoreSource source(input);
  StoreWriter store(o.store_dir, component_catalog(), o.run);
  ReconstructResult r;
  PipelineOptions run = pipeline_options("reconstruct", o.run, 1);  // a clip: seconds of work
  run.on_entity = [&](EntityRecord& e) {
    write_reconstruction_sheet(e, o, *model);
    r.count(e);
  };
  r.finish(run_to_store(graph, source, store, run), o.store_dir);
  return r;
}

}  // namespace freehoi
