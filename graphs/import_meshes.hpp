// The import-meshes graph: a directory of mesh files -> a store of ObjectMesh + ObjectPoints
// (+ Quality, Provenance, SourceFile), streamed with bounded memory.
//
//   MeshDirectorySource -> import_mesh -> sample_points -> store
//
// Each file's key is its path relative to the input directory as the folder spells it
// (symlinks are not resolved: 300 links to one mesh are 300 entities), and its entity id the
// hash of that key, so re-runs and resumed runs give every file the same id. Symlinked
// directories are followed (a directory reached twice is read once).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/run_settings.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/sample_points.hpp"

namespace freehoi {

struct ImportMeshesOptions {
  std::string input_dir;
  std::string store_dir;
  // run.resume: skip the files whose key the store already holds, and add the rest as new
  // shards; otherwise the store must be new.
  RunSettings run;
  MeshLoadSettings load;
  SamplePointsSettings sample;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("input_dir", s.input_dir, "directory of mesh files, searched recursively");
    v("store_dir", s.store_dir, "the store written");
    v("run", s.run, "");
    v("load", s.load, "");
    v("sample", s.sample, "");
  }
};

struct ImportMeshesResult {
  std::size_t found = 0;                // mesh files in the input directory
  std::size_t skipped = 0;              // already in the store (resume)
  std::size_t written = 0;              // entities written by this run
  std::size_t failed = 0;               // of those, with a Failure
  std::vector<std::string> duplicates;  // entities not stored: their id was already there
  bool interrupted = false;
};

ImportMeshesResult import_meshes(const ImportMeshesOptions& options);

}  // namespace freehoi
