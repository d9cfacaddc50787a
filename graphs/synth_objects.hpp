// The synth-objects graph: parametric everyday objects (systems/synth/everyday_objects.hpp) ->
// a store like import-meshes writes (SourceFile with the category as the object noun,
// ObjectMesh, ObjectPoints with s_O, Quality, Provenance), streamed with bounded memory.
//
//   EverydayObjectSource -> everyday_object -> sample_points -> store
//
// Instance i is of category categories[i % categories.size()], keyed "CATEGORY/000i" (six
// digits), and its shape is drawn from the run seed and that key: the same seed gives the same
// store whatever the thread count, and --resume continues it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/run_settings.hpp"
#include "systems/mesh/sample_points.hpp"

namespace freehoi {

struct SynthObjectsOptions {
  std::string store_dir;
  int count = 100;                      // instances
  std::vector<std::string> categories;  // empty: every category
  std::uint64_t seed = 0;
  RunSettings run;
  SamplePointsSettings sample;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("store_dir", s.store_dir, "the store written");
    v("count", s.count, "objects to make");
    v("categories", s.categories, "the categories, in turn; empty = all");
    v("seed", s.seed, "the shapes' seed, mixed with each object's key");
    v("run", s.run, "");
    v("sample", s.sample, "");
  }
};

struct SynthObjectsResult {
  std::size_t made = 0;     // instances the source gave
  std::size_t skipped = 0;  // already in the store (resume)
  std::size_t written = 0;
  std::size_t failed = 0;
  bool interrupted = false;
};

// Throws std::invalid_argument for an unknown category or a count below 1.
SynthObjectsResult synth_objects(const SynthObjectsOptions& options);

}  // namespace freehoi
