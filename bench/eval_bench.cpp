// Evaluation scaling (engine issue): `evaluate` over N prediction/ground-truth pairs, N = 200
// and 2000, time per sample. The samples are the demo's (the open meshes with the built-in
// hand placed by script and refined; the prediction a noisy copy), copied under new keys to
// reach N. Usage:
//   freehoi_eval_bench make DIR     the 21 base samples (import, hoi demo, noisy copy)
//   freehoi_eval_bench run DIR N    copy to N and evaluate; prints JSON
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/evaluate.hpp"
#include "graphs/hoi_demo.hpp"
#include "graphs/import_meshes.hpp"
#include "systems/data/data_dir.hpp"

using namespace freehoi;

namespace {

// Writes n entities into `out`: the samples of `in`, round robin, under keys "copy-i/KEY".
void replicate(const std::string& in, const std::string& out, std::size_t n) {
  StoreReader r(in, component_catalog());
  const auto ids = r.ids();
  StoreWriter w(out, component_catalog(), OpenMode::kCreate);
  EntityRecord e;
  for (std::size_t i = 0; i < n; ++i) {
    r.read(ids[i % ids.size()], e);
    auto* src = e.find<SourceFile>();
    src->key = "copy-" + std::to_string(i / ids.size()) + "/" + src->key;
    e.set_id(entity_id_from_key(src->key));
    w.add(e);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: freehoi_eval_bench make DIR | run DIR N\n");
    return 2;
  }
  const std::string mode = argv[1], dir = argv[2];
  namespace fs = std::filesystem;
  if (mode == "make") {
    fs::remove_all(dir);
    ImportMeshesOptions imp;
    imp.input_dir = data_path("open/meshes");
    imp.store_dir = dir + "/objects";
    imp.run.progress = false;
    import_meshes(imp);
    HoiDemoOptions h;
    h.objects_store = imp.store_dir;
    h.out_store = dir + "/gt";
    h.run.progress = false;
    build_hoi_demo(h);
    h.samples_store = dir + "/gt";
    h.out_store = dir + "/pred";
    h.pose_noise_rad = 0.15;
    h.translation_noise_m = 0.004;
    h.seed = 1;
    build_hoi_demo(h);
    return 0;
  }
  const std::size_t n = std::stoull(argv[3]);
  const std::string pred = dir + "/pred-" + std::to_string(n),
                    gt = dir + "/gt-" + std::to_string(n);
  fs::remove_all(pred);
  fs::remove_all(gt);
  replicate(dir + "/pred", pred, n);
  replicate(dir + "/gt", gt, n);
  EvaluateOptions o;
  o.prediction_store = pred;
  o.ground_truth_store = gt;
  o.run.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const EvaluationReport r = evaluate_stores(o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s\n", nlohmann::json{{"samples", n},
                                     {"evaluated", r.overall.samples},
                                     {"seconds", s},
                                     {"ms_per_sample", 1e3 * s / static_cast<double>(n)}}
                          .dump()
                          .c_str());
  fs::remove_all(pred);
  fs::remove_all(gt);
  return 0;
}
