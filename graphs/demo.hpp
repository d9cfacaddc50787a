// The demo graph (`freehoi demo`, `scripts/demo`): the main job on bundled open data.
//   1. import-meshes: the open meshes (data directory's open/meshes) -> STORE
//   2. the built-in hand placed by script on each object (poke, push, lift) -> STORE-hoi-placed,
//      and the same refined with the physical losses -> STORE-hoi (the ground truth)
//   3. a noisy copy of the refined samples (+-0.15 rad pose, +-4 mm translation) -> STORE-hoi-noisy
//   4. PNGs of every refined sample and of the hand's 17 parts -> STORE-png/
//   5. evaluation: penetration of the placed and of the refined samples (each against itself),
//      and the noisy copy against the refined ground truth (Table 1)
#pragma once

#include <string>

#include "graphs/evaluate.hpp"
#include "graphs/hoi_demo.hpp"
#include "graphs/import_meshes.hpp"

namespace freehoi {

struct DemoOptions {
  std::string meshes_dir;  // "" = the data directory's open/meshes
  // The object store; the other stores and the PNG folder are named after it.
  std::string store_dir = "out/demo-store";
  RunSettings run;
  MeshLoadSettings load;
  SamplePointsSettings sample;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("meshes_dir", s.meshes_dir, "mesh directory; \"\" = open/meshes of the data directory");
    v("store_dir", s.store_dir, "the object store (-hoi, -hoi-placed, -hoi-noisy, -png beside)");
    v("run", s.run, "");
    v("load", s.load, "");
    v("sample", s.sample, "");
  }
};

struct DemoResult {
  std::string objects, placed, hoi, noisy, png;  // the stores and the picture folder it made
  ImportMeshesResult import;
  HoiDemoResult placed_result, hoi_result, noisy_result;
  EvaluationReport placed_physics, refined_physics;  // PD/PV before and after refinement
  EvaluationReport evaluation;                       // the noisy copy against the ground truth
  int rendered = 0;
  bool interrupted = false;
};

// Removes and rewrites the stores it makes (STORE = options.store_dir).
DemoResult run_demo(const DemoOptions& options);

}  // namespace freehoi
