#include "graphs/import_meshes.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "systems/mesh/import_mesh.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

// The mesh files under a directory, sorted by key so the store's row order does not depend on
// the directory listing order.
class MeshDirectorySource final : public EntitySource {
 public:
  MeshDirectorySource(const std::string& dir, ImportMeshesResult& result) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw std::invalid_argument(dir + " is not a directory");
    std::set<fs::path> visited{fs::canonical(dir, ec)};  // directories, to stop symlink loops
    const auto& known = mesh_file_extensions();
    for (auto it = fs::recursive_directory_iterator(
             dir, fs::directory_options::follow_directory_symlink, ec);
         it != fs::end(it); it.increment(ec)) {
      if (ec) break;
      if (it->is_directory(ec)) {
        if (!visited.insert(fs::canonical(it->path(), ec)).second) it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file(ec)) continue;  // follows file symlinks; dangling ones are skipped
      std::string ext = it->path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (std::find(known.begin(), known.end(), ext) == known.end()) continue;
      // The path as the user's folder spells it: fs::relative would resolve symlinks.
      const std::string key = it->path().lexically_relative(dir).generic_string();
      files_.push_back({key, fs::absolute(it->path()).string(), it->path().stem().string()});
    }
    if (ec) throw std::runtime_error("listing " + dir + ": " + ec.message());
    std::sort(files_.begin(), files_.end(),
              [](const SourceFile& a, const SourceFile& b) { return a.key < b.key; });
    result.found = files_.size();
  }
  bool next(EntityRecord& out) override {
    if (next_ == files_.size()) return false;
    const SourceFile& f = files_[next_++];
    out.set_id(entity_id_from_key(f.key));
    out.emplace(f);
    return true;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(files_.size()); }

 private:
  std::vector<SourceFile> files_;
  std::size_t next_ = 0;
};

}  // namespace

ImportMeshesResult import_meshes(const ImportMeshesOptions& o) {
  ImportMeshesResult result;
  Scheduler graph;
  graph.add(make_import_mesh_system(o.load));
  graph.add(make_sample_points_system(o.sample));
  MeshDirectorySource source(o.input_dir, result);
  StoreWriter store(o.store_dir, component_catalog(), o.run);
  const PipelineSummary s =
      run_to_store(graph, source, store, pipeline_options("import-meshes", o.run));
  result.skipped = s.skipped;
  result.written = s.stored;
  result.failed = s.failed;
  result.duplicates = s.duplicates;
  result.interrupted = s.interrupted;
  return result;
}

}  // namespace freehoi
