// freehoi_store_bench: the store's figures, as a command whose JSON output bench/run sets
// beside its baselines (write()+fsync here; h5py in bench/python/).
//
//   freehoi_store_bench ingest DIR [entities] [bytes] [deflate] [threads] [shard MiB]
//   freehoi_store_bench make-read-store DIR [entities]      then  read DIR
//   freehoi_store_bench make-query-store DIR [entities]     then  query DIR EXPR
//   freehoi_store_bench stream DIR [entities] [bytes]
#include <fcntl.h>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "components/catalog.hpp"
#include "engine/query.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "synthetic.hpp"

using namespace freehoi;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::size_t arg(int argc, char** argv, int i, std::size_t def) {
  return argc > i ? std::stoull(argv[i]) : def;
}

// The bytes an entity's components occupy in the store's columns.
std::vector<std::byte> packed_bytes(const EntityRecord& e) {
  std::vector<std::byte> out;
  for (std::size_t k = 0; k < component_catalog().size(); ++k) {
    const ComponentInfo* info = &component_catalog().at(k);
    const void* c = e.find(info->type);
    if (!c) continue;
    std::vector<FieldColumn> cols(info->schema.fields.size());
    info->pack(c, cols);
    for (auto& col : cols) {
      out.insert(out.end(), col.data.begin(), col.data.end());
      const auto* o = reinterpret_cast<const std::byte*>(col.offsets.data());
      out.insert(out.end(), o + 8, o + 8 * col.offsets.size());
    }
    out.resize(out.size() + 8);  // entity_id
  }
  return out;
}

int ingest(const std::string& dir, std::size_t n, std::size_t bytes, int deflate, int threads,
           std::size_t shard_mb) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<EntityRecord> entities(n);
  for (std::size_t i = 0; i < n; ++i) bench::make_synthetic_entity(entities[i], i, bytes);
  std::size_t total = 0;
  std::vector<std::vector<std::byte>> packed;
  for (auto& e : entities) {
    packed.push_back(packed_bytes(e));
    total += packed.back().size();
  }
  double best_store = 1e30, best_raw = 1e30;
  auto run_raw = [&] {
    const auto t0 = Clock::now();
    const std::string raw = dir + "/raw.bin";
    const int fd = ::open(raw.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    for (auto& p : packed)
      if (::write(fd, p.data(), p.size()) != static_cast<ssize_t>(p.size())) std::abort();
    ::fsync(fd);
    ::close(fd);
    best_raw = std::min(best_raw, seconds_since(t0));
    fs::remove(raw);
  };
  auto run_store = [&] {
    fs::remove_all(dir + "/store");
    WriteOptions wo;
    wo.deflate_level = deflate;
    wo.shard_bytes = shard_mb << 20;
    const auto t0 = Clock::now();
    StoreWriter w(dir + "/store", component_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
    w.close();
    best_store = std::min(best_store, seconds_since(t0));
  };
  // Best of 5 each (this machine's disk is noisy), alternating which goes first.
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (int rep = 0; rep < 5; ++rep) {
    if (rep % 2) {
      run_store();
      run_raw();
    } else {
      run_raw();
      run_store();
    }
  }
  std::uint64_t on_disk = 0;
  for (auto& f : fs::directory_iterator(dir + "/store")) on_disk += fs::file_size(f.path());
  nlohmann::json j{{"bench", "ingest"},
                   {"entities", n},
                   {"payload_bytes", total},
                   {"deflate", deflate},
                   {"threads", threads},
                   {"store_s", best_store},
                   {"raw_s", best_raw},
                   {"store_MBps", total / best_store / 1e6},
                   {"raw_MBps", total / best_raw / 1e6},
                   {"on_disk_bytes", on_disk}};
  std::printf("%s\n", j.dump().c_str());
  fs::remove_all(dir);
  return 0;
}

int make_store(const std::string& dir, std::size_t n, bool index_only) {
  fs::remove_all(dir);
  WriteOptions wo;
  wo.shard_entities = index_only ? 65536 : 4096;
  StoreWriter w(dir, component_catalog(), OpenMode::kCreate, wo);
  EntityRecord e;
  for (std::size_t i = 0; i < n; ++i) {
    e.clear();
    if (index_only)
      bench::make_index_entity(e, i);
    else
      bench::make_synthetic_entity(e, i, 10000);
    w.add(e);
  }
  w.close();
  // The ids a read benchmark asks for, shared with the h5py baseline.
  std::mt19937_64 rng(12345);
  std::ofstream ids(dir + "/../" + fs::path(dir).filename().string() + ".ids");
  for (int k = 0; k < 2000; ++k) ids << rng() % n << "\n";
  return 0;
}

int read_random(const std::string& dir) {
  std::vector<EntityId> ids;
  std::ifstream in(dir + "/../" + fs::path(dir).filename().string() + ".ids");
  for (EntityId id; in >> id;) ids.push_back(id);
  StoreReader r(dir, component_catalog());
  EntityRecord e;
  // Warm-up: open every dataset once (h5py's baseline opens them up front too).
  r.read(ids[0], e);
  std::vector<double> us;
  std::size_t components = 0;
  for (EntityId id : ids) {
    const auto t0 = Clock::now();
    r.read(id, e);
    us.push_back(seconds_since(t0) * 1e6);
    components += e.find<ObjectPoints>() != nullptr;
  }
  std::sort(us.begin(), us.end());
  nlohmann::json j{{"bench", "read"},
                   {"reads", ids.size()},
                   {"median_us", us[us.size() / 2]},
                   {"p90_us", us[us.size() * 9 / 10]},
                   {"with_points", components}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int query(const std::string& dir, const std::string& expr) {
  std::vector<double> ms;
  std::size_t matches = 0;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = Clock::now();
    const Query q(expr, component_catalog());
    StoreReader r(dir, component_catalog());
    const IndexTable t = r.load_index(q.columns());
    matches = q.select(t).size();
    ms.push_back(seconds_since(t0) * 1e3);
  }
  std::sort(ms.begin(), ms.end());
  nlohmann::json j{{"bench", "query"}, {"expr", expr}, {"matches", matches}, {"median_ms", ms[3]}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

class CountingSource final : public EntitySource {
 public:
  explicit CountingSource(std::size_t n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    out.set_id(i_++);
    return true;
  }

 private:
  std::size_t n_, i_ = 0;
};

class WriterSink final : public EntitySink {
 public:
  explicit WriterSink(StoreWriter& w) : w_(w) {}
  void consume(EntityRecord& e) override { w_.add(e); }

 private:
  StoreWriter& w_;
};

int stream(const std::string& dir, std::size_t n, std::size_t bytes) {
  fs::remove_all(dir);
  const auto t0 = Clock::now();
  {
    StoreWriter w(dir, component_catalog(), OpenMode::kCreate);
    Scheduler s;
    // The payload is made inside the graph, as a real stage would decode or compute it.
    struct Seed {};
    s.add(make_system("synthesize", [bytes](EntityId id, ObjectPoints& out) {
      EntityRecord tmp;
      bench::make_synthetic_entity(tmp, id, bytes);
      out = std::move(*tmp.find<ObjectPoints>());
    }));
    CountingSource src(n);
    WriterSink sink(w);
    s.run_streaming(src, sink);
    w.close();
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::uint64_t on_disk = 0;
  for (auto& f : fs::directory_iterator(dir)) on_disk += fs::file_size(f.path());
  nlohmann::json j{{"bench", "stream"},
                   {"entities", n},
                   {"entity_bytes", bytes},
                   {"seconds", seconds_since(t0)},
                   {"peak_rss_MB", ru.ru_maxrss / 1024.0},
                   {"on_disk_MB", on_disk / 1e6}};
  std::printf("%s\n", j.dump().c_str());
  fs::remove_all(dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: see the comment at the top of bench/store_bench.cpp\n");
    return 2;
  }
  const std::string cmd = argv[1], dir = argv[2];
  try {
    if (cmd == "ingest")
      return ingest(dir, arg(argc, argv, 3, 2000), arg(argc, argv, 4, 100000),
                    static_cast<int>(arg(argc, argv, 5, 0)),
                    static_cast<int>(arg(argc, argv, 6, 2)),
                    arg(argc, argv, 7, WriteOptions{}.shard_bytes >> 20));
    if (cmd == "make-read-store") return make_store(dir, arg(argc, argv, 3, 20000), false);
    if (cmd == "make-query-store") return make_store(dir, arg(argc, argv, 3, 1000000), true);
    if (cmd == "read") return read_random(dir);
    if (cmd == "query") return query(dir, argc > 3 ? argv[3] : "group=push and label:3");
    if (cmd == "stream") return stream(dir, arg(argc, argv, 3, 100000), arg(argc, argv, 4, 100000));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "freehoi_store_bench: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "unknown bench %s\n", cmd.c_str());
  return 2;
}
