// The reconstruct graph (paper §3.2-3.3): the O2HOI pairs of a construct store -> 3D
// hand-object samples, streaming, one clip per message.
//
//   StoreSource (construct store: ClipMeta, FramePair, Masks, ...)
//     -> pair_images -> object_init -> elevation_search -> hand_init -> camera_alignment
//     -> hand_object (scale, hand refinement, object-centric world)
//     -> contact_map -> part_contacts -> captions -> store
//
// Clips that failed in construct pass through with their Failure. Adapters (the real tools'
// outputs) and built-in stand-ins: see recon_systems.hpp, object_source.hpp, hand_init.hpp.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/part.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/write_options.hpp"
#include "systems/recon/recon_systems.hpp"

namespace freehoi {

struct ReconstructOptions {
  std::string construct_store;  // input
  std::string store_dir;        // output
  bool resume = false;
  Part part;                  // only the entities of this part (engine/part.hpp)
  std::string meshes_dir;     // InstantMesh adapter, or:
  std::string mesh_library;   // the retrieval stand-in's library store
  std::string hands_dir;      // HaMeR adapter, or:
  std::string keypoints_dir;  // OpenPose adapter
  std::string depth_dir;      // optional depth maps
  double focal_px = 0;        // > 0: the camera's focal length, pixels (HandInitSettings)
  // HandInitSettings: a HaMeR file's crop-convention focal taken as unknown.
  bool replace_hamer_convention = true;
  // HandInitSettings: with metric depth, that focal measured from the hand.
  bool focal_from_depth = true;
  std::string object_scores;  // optional score file instead of the stand-in score
  std::string dsc_dir;        // optional VLM answers (dsc.hpp); "" = the rule-based DSC
  std::string hand = "builtin-right";
  std::string contact_sheets_dir;  // "" = none; else one PNG per clip (recon_sheet.hpp)
  ElevationSearchSettings elevation;
  CameraAlignmentSystemSettings alignment;
  HandObjectSettings hand_object;
  int threads = 0;
  // Clips in the graph at once (0 = 4 x threads); a small bound makes finished clips reach
  // the store before new ones start.
  std::size_t max_in_flight = 0;
  bool progress = true;
  WriteOptions write = clip_store_write_options();  // engine/store/write_options.hpp
};

struct ReconstructResult {
  std::size_t read = 0, written = 0, reconstructed = 0, failed = 0, skipped = 0;
  std::map<std::string, std::size_t> failure_categories;  // the appendix's table
  std::vector<std::string> duplicates;
  bool interrupted = false;
  std::string report_table() const;          // markdown, failure categories with shares
  void count(const EntityRecord& finished);  // one finished entity into the counts
  // The run's summary into the counts; writes STORE/reconstruct_report.{json,md}.
  void finish(const PipelineSummary& summary, const std::string& store_dir);
};

ReconstructResult reconstruct(const ReconstructOptions& options);

// The reconstruct systems added to `graph` (build_dataset runs them after construct's); returns
// the hand model they use. Throws std::invalid_argument when no object mesh source is given.
std::shared_ptr<const HandModel> add_reconstruct_systems(Scheduler& graph,
                                                         const ReconstructOptions& options);

// A finished entity's sheet (recon_sheet.hpp) into options.contact_sheets_dir, if that is set;
// on the writer's thread, while the entity still holds the stages' transient components.
void write_reconstruction_sheet(const EntityRecord& finished, const ReconstructOptions& options,
                                const HandModel& model);

// The adapter inputs `freehoi synth-clips` writes under clips_dir (meshes/, hamer/, openpose/,
// depth/) as reconstruct's adapters.
void use_synthetic_clip_adapters(ReconstructOptions& options, const std::string& clips_dir);

}  // namespace freehoi
