#include "graphs/demo.hpp"

#include <filesystem>
#include <fstream>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/render/previews.hpp"

namespace freehoi {

DemoResult run_demo(const DemoOptions& o) {
  DemoResult r;
  ImportMeshesOptions imp;
  imp.input_dir = o.meshes_dir.empty() ? data_path("open/meshes") : o.meshes_dir;
  imp.store_dir = o.store_dir;
  imp.run = o.run;
  imp.run.resume = false;  // the demo makes its stores anew
  imp.load = o.load;
  imp.sample = o.sample;
  r.objects = imp.store_dir;
  r.placed = imp.store_dir + "-hoi-placed";
  r.hoi = imp.store_dir + "-hoi";
  r.noisy = imp.store_dir + "-hoi-noisy";
  r.png = imp.store_dir + "-png";
  std::error_code ec;
  for (const auto& d : {r.objects, r.placed, r.hoi, r.noisy, r.png})
    std::filesystem::remove_all(d, ec);

  r.import = import_meshes(imp);
  if ((r.interrupted = r.import.interrupted)) return r;

  HoiDemoOptions h;
  h.objects_store = r.objects;
  h.run = imp.run;
  h.out_store = r.placed;
  h.refine = false;
  r.placed_result = build_hoi_demo(h);
  h.out_store = r.hoi;
  h.refine = true;
  r.hoi_result = build_hoi_demo(h);
  h.out_store = r.noisy;
  h.samples_store = r.hoi;
  h.pose_noise_rad = 0.15;
  h.translation_noise_m = 0.004;
  h.seed = 1;
  r.noisy_result = build_hoi_demo(h);
  if ((r.interrupted =
           r.placed_result.interrupted || r.hoi_result.interrupted || r.noisy_result.interrupted))
    return r;

  std::filesystem::create_directories(r.png);
  write_png(r.png + "/hand_parts.png", render_hand_parts(load_hand_model("builtin-right")));
  StoreReader reader(r.hoi, component_catalog());
  for (EntityId id : reader.ids()) {
    EntityRecord e(id);
    reader.read(id, e);
    if (e.find<Failure>()) continue;
    std::string name = e.find<SourceFile>() ? e.find<SourceFile>()->key : std::to_string(id);
    for (auto& c : name)
      if (c == '/' || c == '#' || c == ' ') c = '_';
    write_png(r.png + "/" + name + ".png", render_entity(e, 320));
    ++r.rendered;
  }

  EvaluateOptions ev;
  ev.run = imp.run;
  ev.prediction_store = ev.ground_truth_store = r.placed;
  ev.method = "scripted placement";
  r.placed_physics = evaluate_stores(ev);
  ev.prediction_store = ev.ground_truth_store = r.hoi;
  ev.method = "placement + refine_hand";
  r.refined_physics = evaluate_stores(ev);
  ev.prediction_store = r.noisy;
  ev.method = "noisy scripted poses";
  r.evaluation = evaluate_stores(ev);
  std::ofstream(r.png + "/evaluation.md") << r.evaluation.markdown();
  r.interrupted = r.evaluation.interrupted;
  return r;
}

}  // namespace freehoi
