// The reconstruct graph (paper §3.2-3.3): the O2HOI pairs of a construct store -> 3D
// hand-object samples, streaming, one clip per message.
//
//   StoreSource (construct store: ClipMeta, FramePair, Masks, ...)
//     -> pair_images -> object_init -> elevation_search -> hand_init -> camera_alignment
//     -> hand_fit -> metric_object -> hand_refine -> contact_closing -> hand_agreement
//     -> object_world (stage 3: hand_object_systems.hpp)
//     -> contact_map -> part_contacts -> captions -> store
//
// Clips that failed in construct pass through with their Failure. Adapters (the real tools'
// outputs) and built-in stand-ins: see recon_systems.hpp, object_source.hpp, hand_init.hpp.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/pipeline.hpp"
#include "engine/run_settings.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/recon/hand_object_systems.hpp"
#include "systems/recon/recon_systems.hpp"

namespace freehoi {

// What reconstruct does to each clip: the adapters (or stand-ins) and the stages' settings
// (build-dataset takes them as they are).
struct ReconstructStages {
  std::string meshes_dir;     // InstantMesh adapter, or:
  std::string mesh_library;   // the retrieval stand-in's library store
  std::string hands_dir;      // HaMeR adapter, or:
  std::string keypoints_dir;  // OpenPose adapter
  std::string depth_dir;      // optional depth maps
  std::string object_scores;  // optional score file instead of the stand-in score
  std::string dsc_dir;        // optional VLM answers (dsc.hpp); "" = the rule-based DSC
  std::string hand = "builtin-right";
  std::string contact_sheets_dir;  // "" = none; else one PNG per clip (recon_sheet.hpp)
  ObjectInitSettings object;
  ElevationSearchSettings elevation;
  double min_object_score = 0.5;  // with object_scores: below it, Geometric Failure
  HandInitSettings hand_init;     // its hamer_dir and keypoints_dir are hands_dir, keypoints_dir
  CameraAlignmentSystemSettings alignment;
  HandObjectSettings hand_object;
  ContactMapSettings contacts;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("meshes_dir", s.meshes_dir, "InstantMesh outputs: DIR/<video_id>.obj");
    v("mesh_library", s.mesh_library, "or: the retrieval stand-in's mesh store");
    v("hands_dir", s.hands_dir, "HaMeR outputs: DIR/<video_id>.json");
    v("keypoints_dir", s.keypoints_dir, "OpenPose JSON: DIR/<video_id>/*_keypoints.json");
    v("depth_dir", s.depth_dir, "depth maps: DIR/<video_id>/<frame>.png (mm) or .npy (m)");
    v("object_scores", s.object_scores, "JSON {video_id: score} instead of the stand-in score");
    v("dsc_dir", s.dsc_dir, "VLM answers to dsc-prompts: DIR/<video_id>.json");
    v("hand", s.hand, "hand model");
    v("contact_sheets_dir", s.contact_sheets_dir, "one PNG per clip here; \"\" = none");
    v("object", s.object, "");
    v("elevation", s.elevation, "");
    v("min_object_score", s.min_object_score, "with object_scores: below it, Geometric Failure");
    v("hand_init", s.hand_init, "");
    v("alignment", s.alignment, "");
    v("hand_object", s.hand_object, "");
    v("contacts", s.contacts, "");
  }
};

struct ReconstructOptions : ReconstructStages {
  std::string construct_store;  // input
  std::string store_dir;        // output
  // One clip a message; run.max_in_flight bounds the clips in the graph (a small bound makes
  // finished clips reach the store before new ones start).
  RunSettings run = clip_store_run_settings();

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("construct_store", s.construct_store, "the store freehoi construct wrote");
    v("store_dir", s.store_dir, "the store written");
    ReconstructStages::visit(s, v);
    v("run", s.run, "");
  }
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
                                                         const ReconstructStages& stages);

// A finished entity's sheet (recon_sheet.hpp) into stages.contact_sheets_dir, if that is set;
// on the writer's thread, while the entity still holds the stages' transient components.
void write_reconstruction_sheet(const EntityRecord& finished, const ReconstructStages& stages,
                                const HandModel& model);

// The adapter inputs `freehoi synth-clips` writes under clips_dir (meshes/, hamer/, openpose/,
// and depth/ (metric) or depth-relative/ (relative: hand_object.depth_metric off) where the
// clips' input profile wrote depth) as reconstruct's adapters.
void use_synthetic_clip_adapters(ReconstructStages& stages, const std::string& clips_dir);

}  // namespace freehoi
