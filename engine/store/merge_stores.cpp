#include "engine/store/merge_stores.hpp"

#include <cstdio>
#include <filesystem>
#include <unordered_map>

#include "engine/store/hdf5.hpp"
#include "engine/store/shard_file.hpp"
#include "engine/store/store_format.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"

namespace freehoi {

namespace fs = std::filesystem;
using h5::StoreError;

namespace {

std::string shard_name(std::size_t number) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%06zu%s", store_format::kShardPrefix, number,
                store_format::kShardSuffix);
  return buf;
}

// Copies `from` to DIR/NAME via NAME.tmp with its `shard` attribute set to `number`.
void copy_shard(const std::string& from, const std::string& dir, std::size_t number) {
  const std::string path = (fs::path(dir) / shard_name(number)).string();
  const std::string tmp = path + store_format::kTmpSuffix;
  try {
    std::error_code ec;
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) throw StoreError("copy " + from + " -> " + tmp + ": " + ec.message(), ec.value());
    {
      h5::Handle file(h5::check(H5Fopen(tmp.c_str(), H5F_ACC_RDWR, H5P_DEFAULT),
                                tmp + ": cannot open for writing"));
      h5::Handle attr(h5::check(H5Aopen(file, "shard", H5P_DEFAULT), tmp + ": no shard attribute"));
      const std::int64_t n = static_cast<std::int64_t>(number);
      h5::check_status(H5Awrite(attr, H5T_NATIVE_INT64, &n), tmp + ": writing its shard number");
    }
    fsync_path(tmp, false);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw StoreError("rename " + tmp + " -> " + path, errno);
    fsync_path(dir, true);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace

MergeResult merge_stores(const MergeOptions& o, const ComponentCatalog& catalog) {
  if (o.inputs.empty()) throw StoreError("merge: no input stores");
  MergeResult r;
  // Check every input and gather ids before writing anything.
  struct Seen {
    std::string key;
    std::size_t input;
  };
  std::unordered_map<EntityId, Seen> seen;
  std::vector<std::string> clashes;
  std::size_t clash_count = 0;
  std::vector<std::vector<std::string>> shards(o.inputs.size());
  for (std::size_t i = 0; i < o.inputs.size(); ++i) {
    StoreReader reader(o.inputs[i], catalog);
    if (o.verify) reader.verify();
    reader.for_each_index_row([&](EntityId id, const std::string& key) {
      const auto [it, fresh] = seen.emplace(id, Seen{key, i});
      if (fresh) return;
      if (++clash_count <= 10)
        clashes.push_back("entity " + std::to_string(id) + " (" + it->second.key + " in " +
                          o.inputs[it->second.input] + "; " + key + " in " + o.inputs[i] + ")");
    });
    shards[i] = reader.shard_paths();
    r.entities += reader.entities();
  }
  if (clash_count) {
    std::string msg = "merge: " + std::to_string(clash_count) +
                      " entity id(s) in more than one input store, nothing written:";
    for (const auto& c : clashes) msg += "\n  " + c;
    if (clash_count > clashes.size()) msg += "\n  ...";
    throw StoreError(msg);
  }
  {
    // Creates the output (marker and lock) and refuses one that holds anything.
    StoreWriter out(o.output, catalog, OpenMode::kCreate);
    for (std::size_t i = 0; i < shards.size(); ++i)
      for (const auto& from : shards[i]) copy_shard(from, o.output, r.shards++);
    out.close();
  }
  r.stores = o.inputs.size();
  return r;
}

}  // namespace freehoi
