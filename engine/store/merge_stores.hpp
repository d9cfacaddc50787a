// Merging stores: one store from the part stores of a scaled-out run (engine/part.hpp), or
// from any stores written with the same catalog.
//
// Shards are self-contained files, so merging copies them; nothing is decoded and re-encoded.
// Each input's shards are copied in name order, inputs in the order given, renumbered from 0;
// the copy's root attribute `shard` is set to its new number (the only byte that changes), and
// each file lands as NAME.tmp, fsynced, renamed, as the writer does. Before anything is
// written every input is opened (format and schemas checked), optionally verified (every row
// of every component read, Fletcher-32 checksums included), and its entity ids gathered: an
// id in more than one input refuses the merge, naming the ids and their source keys.
#pragma once

#include <string>
#include <vector>

#include "engine/catalog.hpp"

namespace freehoi {

struct MergeOptions {
  std::vector<std::string> inputs;  // store directories, at least one
  std::string output;               // must not exist, or be an empty directory
  bool verify = true;               // read every row of every input first

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("inputs", s.inputs, "store directories, at least one");
    v("output", s.output, "must not exist, or be an empty directory");
    v("verify", s.verify, "read every row of every input first");
  }
};

struct MergeResult {
  std::size_t stores = 0;
  std::size_t shards = 0;
  std::size_t entities = 0;
};

// Throws h5::StoreError (a bad input, duplicate ids, an output that is not empty, a write
// error); on a write error the output's finished shards stay and the .tmp is removed.
// The catalog must outlive the call.
MergeResult merge_stores(const MergeOptions& options, const ComponentCatalog& catalog);

}  // namespace freehoi
