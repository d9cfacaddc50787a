#include "graphs/import_meshes.hpp"

#include <algorithm>
#include <filesystem>

#include "components/catalog.hpp"
#include "engine/cancellation.hpp"
#include "engine/progress.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_writer.hpp"
#include "systems/mesh/import_mesh.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

class MeshDirectorySource final : public EntitySource {
 public:
  MeshDirectorySource(const std::string& dir, const std::unordered_set<std::string>& done,
                      ImportMeshesResult* result) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw std::invalid_argument(dir + " is not a directory");
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::end(it); ++it) {
      if (!it->is_regular_file()) continue;
      std::string ext = it->path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      const auto& known = mesh_file_extensions();
      if (std::find(known.begin(), known.end(), ext) == known.end()) continue;
      const std::string key = fs::relative(it->path(), dir).generic_string();
      ++result->found;
      if (done.count(key)) {
        ++result->skipped;
        continue;
      }
      files_.push_back({key, fs::absolute(it->path()).string(), it->path().stem().string()});
    }
    // Sorted, so the store's row order does not depend on the directory listing order.
    std::sort(files_.begin(), files_.end(),
              [](const SourceFile& a, const SourceFile& b) { return a.key < b.key; });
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

class StoreSink final : public EntitySink {
 public:
  StoreSink(StoreWriter& w, Progress& p) : writer_(w), progress_(p) {}
  void consume(EntityRecord& e) override {
    writer_.add(e);
    progress_.tick();
  }

 private:
  StoreWriter& writer_;
  Progress& progress_;
};

}  // namespace

ImportMeshesResult import_meshes(const ImportMeshesOptions& o) {
  ImportMeshesResult result;
  StoreWriter writer(o.store_dir, component_catalog(),
                     o.resume ? OpenMode::kAppend : OpenMode::kCreate, o.write);
  MeshDirectorySource source(o.input_dir, writer.finished_keys(), &result);

  Scheduler scheduler;
  scheduler.add(make_import_mesh_system(o.load));
  scheduler.add(make_sample_points_system(o.sample));

  Progress progress("import-meshes", source.size_hint(), 1.0, o.progress);
  StoreSink sink(writer, progress);
  RunOptions run;
  run.threads = o.threads;
  run.max_in_flight = o.max_in_flight;
  run.should_stop = [] { return interrupted(); };
  const RunStats stats = scheduler.run_streaming(source, sink, run);
  writer.close();
  progress.finish();
  result.written = stats.entities;
  result.failed = stats.failed;
  result.interrupted = stats.cancelled;
  return result;
}

}  // namespace freehoi
