// freehoi: the command-line front end. Each subcommand is a thin layer over a graph or the
// store; see README.md for the tour.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli/allocator.hpp"
#include "components/catalog.hpp"
#include "engine/cancellation.hpp"
#include "engine/entity_json.hpp"
#include "engine/query.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/merge_stores.hpp"
#include "engine/store/review_shards.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/build_dataset.hpp"
#include "graphs/construct.hpp"
#include "graphs/contacts.hpp"
#include "graphs/demo.hpp"
#include "graphs/dsc_prompts.hpp"
#include "graphs/evaluate.hpp"
#include "graphs/generate.hpp"
#include "graphs/import_meshes.hpp"
#include "graphs/reconstruct.hpp"
#include "graphs/split_store.hpp"
#include "graphs/synth_hoi.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/export_mesh.hpp"
#include "systems/mesh/pcd_file.hpp"
#include "systems/render/previews.hpp"
#include "systems/review/review_server.hpp"
#include "systems/scale/slurm_script.hpp"
#include "systems/synth/recovery.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "systems/touch/touch_train.hpp"

using namespace freehoi;

namespace {

constexpr int kExitInterrupted = 130;

std::string human_bytes(std::uint64_t b) {
  char buf[32];
  if (b >= (1ull << 30))
    std::snprintf(buf, sizeof buf, "%.2f GiB", b / double(1ull << 30));
  else if (b >= (1ull << 20))
    std::snprintf(buf, sizeof buf, "%.2f MiB", b / double(1ull << 20));
  else if (b >= (1ull << 10))
    std::snprintf(buf, sizeof buf, "%.1f KiB", b / double(1ull << 10));
  else
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(b));
  return buf;
}

int cmd_info(const std::string& store, bool json, bool verify, nlohmann::json* json_out = nullptr,
             StoreInfo* totals = nullptr) {
  StoreReader reader(store, component_catalog());
  if (verify) reader.verify();
  const StoreInfo info = reader.info();
  if (totals) {
    totals->entities += info.entities;
    totals->failed += info.failed;
    totals->shards += info.shards;
    totals->file_bytes += info.file_bytes;
  }
  if (json) {
    nlohmann::json j;
    j["store"] = store;
    j["entities"] = info.entities;
    j["failed"] = info.failed;
    j["shards"] = info.shards;
    j["file_bytes"] = info.file_bytes;
    for (const auto& c : info.components) {
      if (!c.entities) continue;
      j["components"][c.name] = {{"entities", c.entities},
                                 {"schema_version", c.schema_version},
                                 {"stored_bytes", c.stored_bytes},
                                 {"raw_bytes", c.raw_bytes},
                                 {"schema", nlohmann::json::parse(c.schema->to_json())}};
    }
    if (json_out)
      *json_out = std::move(j);
    else
      std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("store      %s\n", store.c_str());
  std::printf("entities   %zu (%zu failed)\n", info.entities, info.failed);
  std::printf("shards     %zu, %s on disk%s\n", info.shards, human_bytes(info.file_bytes).c_str(),
              verify ? ", every row verified" : "");
  std::printf("\n%-14s %9s %7s %12s %12s  fields\n", "component", "entities", "schema", "stored",
              "raw");
  for (const auto& c : info.components) {
    if (!c.entities) continue;
    std::string fields;
    for (const auto& f : c.schema->fields) {
      std::string type;
      if (f.kind == FieldKind::kString) {
        type = "str";
      } else if (f.kind == FieldKind::kStringList) {
        type = "str[*]";
      } else {
        std::string shape;
        for (auto d : f.shape)
          shape += (shape.empty() ? "" : ",") + (d < 0 ? std::string("*") : std::to_string(d));
        type = std::string(dtype_name(f.dtype)) + (shape.empty() ? "" : "[" + shape + "]");
      }
      fields += (fields.empty() ? "" : " ") + f.name + ":" + type +
                (f.unit.empty() || f.kind == FieldKind::kString || f.kind == FieldKind::kStringList
                     ? ""
                     : "(" + f.unit + ")");
    }
    std::printf("%-14s %9zu %7d %12s %12s  %s\n", c.name.c_str(), c.entities, c.schema_version,
                human_bytes(c.stored_bytes).c_str(), human_bytes(c.raw_bytes).c_str(),
                fields.c_str());
  }
  // The reasons of the first few failures, since that is what a user looks for first.
  const IndexTable index = reader.load_index(kIndexStatus);
  int shown = 0;
  EntityRecord rec;
  const std::vector<std::string> only{"Failure", "SourceFile"};
  for (std::size_t i = 0; i < index.size() && shown < 10; ++i) {
    if (!index.status[i]) continue;
    if (shown++ == 0) std::printf("\nfailures:\n");
    reader.read(index.entity_id[i], rec, &only);
    const auto* src = rec.find<SourceFile>();
    if (const auto* f = rec.find<Failure>())
      std::printf("  %s\n", failure_line(rec.id(), src ? src->key : "", *f).c_str());
  }
  return 0;
}

// Several stores (the parts of a scaled-out run): each in turn, then the totals; with --json
// a JSON array of the stores' objects.
int cmd_info_stores(const std::vector<std::string>& stores, bool json, bool verify) {
  if (stores.size() == 1) return cmd_info(stores[0], json, verify);
  nlohmann::json all = nlohmann::json::array();
  StoreInfo totals;
  for (std::size_t i = 0; i < stores.size(); ++i) {
    if (!json && i) std::printf("\n");
    nlohmann::json j;
    if (int rc = cmd_info(stores[i], json, verify, json ? &j : nullptr, &totals)) return rc;
    if (json) all.push_back(std::move(j));
  }
  if (json) {
    std::cout << all.dump(2) << "\n";
  } else {
    std::printf("\ntotal      %zu stores: %zu entities (%zu failed), %zu shards, %s on disk\n",
                stores.size(), totals.entities, totals.failed, totals.shards,
                human_bytes(totals.file_bytes).c_str());
  }
  return 0;
}

int cmd_query(const std::string& store, const std::string& where, bool json,
              bool name_store = false) {
  const Query q(where, component_catalog());
  StoreReader reader(store, component_catalog());
  const IndexTable index = reader.load_index(json ? kIndexAll : q.columns());
  const auto mask = q.evaluate(index);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    if (!json) {
      std::printf("%llu\n", static_cast<unsigned long long>(index.entity_id[i]));
      continue;
    }
    nlohmann::json j;
    j["id"] = std::to_string(index.entity_id[i]);  // string: ids exceed JSON's safe integers
    if (name_store) j["store"] = store;
    for (const auto& c : index.columns) {
      if (c.def->kind == IndexColumn::Kind::kBits)
        j[c.def->name] = c.values[i];
      else
        j[c.def->name] = c.text(i);
    }
    j["status"] = index.status[i] ? "failed" : "ok";
    j["review"] = review_verdict_name(static_cast<ReviewVerdict>(index.review[i]));
    std::vector<std::string> has;
    for (std::size_t c = 0; c < index.component_names.size(); ++c)
      if (index.presence[i] >> c & 1) has.push_back(index.component_names[c]);
    j["components"] = has;
    std::cout << j.dump() << "\n";
  }
  return 0;
}

// An entity's point cloud as PCD (metres, world frame): ObjectPoints (with the faces' normals)
// or ContactZone (with its estimated normals).
int export_pcd(const EntityRecord& rec, std::uint64_t id, const std::string& cloud,
               std::string out) {
  PointCloudData data;
  if (cloud == "object") {
    const auto* p = rec.find<ObjectPoints>();
    if (!p) {
      std::fprintf(stderr, "freehoi: entity %llu has no ObjectPoints\n",
                   static_cast<unsigned long long>(id));
      return 1;
    }
    data.points = (p->points * p->scale_m).rowwise() + p->centre_m.transpose();
    data.normals = p->normals;
  } else {
    const auto* z = rec.find<ContactZone>();
    if (!z) {
      std::fprintf(stderr, "freehoi: entity %llu has no ContactZone (reconstruct writes it)\n",
                   static_cast<unsigned long long>(id));
      return 1;
    }
    data.points = z->points_m;
    data.normals = z->normals;
  }
  if (out.empty()) out = std::to_string(id) + "." + cloud + ".pcd";
  write_pcd(out, data);
  std::printf("wrote %s (%lld points, metres)\n", out.c_str(),
              static_cast<long long>(data.points.rows()));
  return 0;
}

int cmd_export(const std::string& store, std::uint64_t id, const std::string& format,
               const std::string& cloud, std::string out) {
  StoreReader reader(store, component_catalog());
  EntityRecord rec;
  reader.read(id, rec);
  if (format == "pcd") return export_pcd(rec, id, cloud, out);
  const auto* mesh = rec.find<ObjectMesh>();
  if (!mesh) {
    std::fprintf(stderr, "freehoi: entity %llu has no ObjectMesh%s\n",
                 static_cast<unsigned long long>(id),
                 rec.find<Failure>()
                     ? (" (it failed: " + failure_line(id, "", *rec.find<Failure>()) + ")").c_str()
                     : "");
    return 1;
  }
  if (out.empty()) out = std::to_string(id) + "." + format;
  export_mesh_file(*mesh, out, format);
  std::printf("wrote %s (%lld vertices, %lld faces)\n", out.c_str(),
              static_cast<long long>(mesh->vertices.rows()),
              static_cast<long long>(mesh->faces.rows()));
  return 0;
}

// Long arrays become {"rows": N, "first": [...3 rows]} unless --full.
nlohmann::json abbreviate(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = abbreviate(it.value());
    return out;
  }
  if (j.is_array() && j.size() > 6)
    return {{"rows", j.size()},
            {"first", nlohmann::json(std::vector<nlohmann::json>(j.begin(), j.begin() + 3))}};
  return j;
}

int cmd_show(const std::string& store, std::uint64_t id, bool full) {
  StoreReader reader(store, component_catalog());
  EntityRecord rec;
  reader.read(id, rec);
  const nlohmann::json j = entity_to_json(rec, component_catalog());
  std::cout << (full ? j : abbreviate(j)).dump(2) << "\n";
  return 0;
}

void report_duplicates(const std::vector<std::string>& duplicates) {
  for (const auto& d : duplicates) std::printf("not stored: %s\n", d.c_str());
}

int report_import(const ImportMeshesResult& r, const std::string& store) {
  std::printf(
      "import-meshes: %zu mesh files, %zu already in the store, %zu written (%zu failed)%s\n",
      r.found, r.skipped, r.written, r.failed, r.interrupted ? ", INTERRUPTED" : "");
  report_duplicates(r.duplicates);
  if (r.interrupted) {
    std::fprintf(stderr,
                 "freehoi: interrupted; the store %s is closed and consistent, "
                 "run again with --resume to finish\n",
                 store.c_str());
    return kExitInterrupted;
  }
  return 0;
}

}  // namespace

int cmd_hand(const std::string& model_name, const std::string& parts_png, const std::string& save) {
  const HandModel model = load_hand_model(model_name);
  const std::vector<int> labels = label_hand_parts(model);
  std::array<int, kHandParts> count{};
  for (int l : labels) ++count[static_cast<std::size_t>(l)];
  std::printf("hand model  %s (%s)\n", model.name.c_str(),
              model.side == HandSide::kLeft ? "left" : "right");
  std::printf("vertices    %lld, faces %lld, pose blend shapes %s\n",
              static_cast<long long>(model.num_vertices()),
              static_cast<long long>(model.faces.rows()), model.pose_dirs.size() ? "yes" : "none");
  std::printf("fingertips  vertices %d %d %d %d %d\n", model.tip_vertices[0], model.tip_vertices[1],
              model.tip_vertices[2], model.tip_vertices[3], model.tip_vertices[4]);
  std::printf("\n%-16s %8s  category (7-bit label bit)\n", "part", "vertices");
  for (int p = 0; p < kHandParts; ++p)
    std::printf("%-16s %8d  %s (bit %d)\n", kHandPartNames[static_cast<std::size_t>(p)],
                count[static_cast<std::size_t>(p)],
                kHandCategoryNames[static_cast<std::size_t>(hand_part_category(p))],
                hand_part_category(p));
  if (!parts_png.empty()) {
    write_png(parts_png, render_hand_parts(model));
    std::printf("\nwrote %s (palmar and dorsal views coloured by part)\n", parts_png.c_str());
  }
  if (!save.empty()) {
    save_hand_model(model, save);
    std::printf("wrote %s (HDF5 hand-model file)\n", save.c_str());
  }
  return 0;
}

int cmd_evaluate(const EvaluateOptions& o, const std::string& format, const std::string& out,
                 const std::string& per_sample);

// Several --pred: one evaluation each against the same ground truth, one table row each.
int cmd_evaluate_methods(EvaluateOptions o, const std::vector<std::string>& preds,
                         const std::vector<std::string>& names, const std::string& format,
                         const std::string& out) {
  std::vector<EvaluationReport> reports;
  std::vector<EvaluationRow> rows;
  for (std::size_t i = 0; i < preds.size(); ++i) {
    o.prediction_store = preds[i];
    o.method = names.empty() ? preds[i] : names[i];
    reports.push_back(evaluate_stores(o));
    rows.push_back(reports.back().overall);
    if (reports.back().interrupted) return kExitInterrupted;
  }
  std::string text;
  if (format == "json") {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : reports) j.push_back(nlohmann::json::parse(r.json()));
    text = j.dump(2) + "\n";
  } else if (format == "csv") {
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const std::string c = reports[i].csv();
      text += i == 0 ? c : c.substr(c.find('\n') + 1);  // one header
    }
  } else {
    text = table1_markdown(rows) + "\n";
    for (const auto& r : reports)
      text += r.overall.name + ": " + std::to_string(r.predictions) + " predictions, " +
              std::to_string(r.matched) + " matched, " + std::to_string(r.failed) + " failed\n";
    text += "P-FID features: " + reports.front().features +
            "; per action group: evaluate one --pred at a time\n";
  }
  if (out.empty()) {
    std::cout << text;
  } else {
    std::ofstream(out) << text;
    std::printf("wrote %s\n", out.c_str());
  }
  bool matched = true;
  for (const auto& r : reports) {
    for (const auto& e : r.errors)
      std::fprintf(stderr, "freehoi evaluate (%s): %s\n", r.overall.name.c_str(), e.c_str());
    matched = matched && r.matched > 0;
  }
  return matched ? 0 : 1;
}

int cmd_evaluate(const EvaluateOptions& o, const std::string& format, const std::string& out,
                 const std::string& per_sample) {
  const EvaluationReport r = evaluate_stores(o);
  if (!per_sample.empty()) {
    std::ofstream f(per_sample);
    f << r.per_sample_csv();
    if (!f.flush()) throw std::runtime_error("cannot write " + per_sample);
    std::printf("wrote %s (%zu samples)\n", per_sample.c_str(), r.samples.size());
  }
  const std::string text = format == "json" ? r.json() : format == "csv" ? r.csv() : r.markdown();
  if (out.empty()) {
    std::cout << text;
  } else {
    std::ofstream(out) << text;
    std::printf("wrote %s\n", out.c_str());
  }
  for (const auto& e : r.errors) std::fprintf(stderr, "freehoi evaluate: %s\n", e.c_str());
  if (r.interrupted) return kExitInterrupted;
  return r.matched == 0 ? 1 : 0;
}

int cmd_render(const std::string& store, std::uint64_t id, const std::string& out, int size) {
  StoreReader reader(store, component_catalog());
  if (!reader.contains(id))
    throw std::runtime_error("store " + store + " has no entity " + std::to_string(id));
  EntityRecord e(id);
  reader.read(id, e);
  const std::string path = out.empty() ? std::to_string(id) + ".png" : out;
  write_png(path, render_entity(e, size));
  std::printf(
      "wrote %s (front, side, top; hand contacts in red, contact heat within 10 mm shaded to "
      "red)\n",
      path.c_str());
  return 0;
}

void print_physics(const char* what, const EvaluationReport& r) {
  std::printf("  %-34s PD %.3f cm, PV %.3f cm3, contact ratio %.3f (%zu samples)\n", what,
              r.overall.pd_cm, r.overall.pv_cm3, r.overall.contact_ratio, r.overall.samples);
}

int cmd_demo(const DemoOptions& o) {
  const DemoResult r = run_demo(o);
  if (int rc = report_import(r.import, r.objects)) return rc;
  std::printf("\n");
  if (int rc = cmd_info(r.objects, false, true)) return rc;
  std::printf(
      "\n%s: %zu samples (built-in WebXR hand placed by script: poke, push, lift), %zu failed\n",
      r.placed.c_str(), r.placed_result.written, r.placed_result.failed);
  std::printf("%s: the same refined with the physical losses (refine_hand), %zu failed\n",
              r.hoi.c_str(), r.hoi_result.failed);
  std::printf(
      "%s: %zu samples (the refined ones with +-0.15 rad pose and +-4 mm translation noise)\n",
      r.noisy.c_str(), r.noisy_result.written);
  if (r.interrupted) return kExitInterrupted;
  std::printf("\npenetration of the scripted samples (freehoi evaluate --pred S --gt S):\n");
  print_physics("scripted placement", r.placed_physics);
  print_physics("placement + refine_hand", r.refined_physics);
  std::printf(
      "\nfreehoi evaluate --pred %s --gt %s\n\n%s\nrendered %d samples and the hand parts to %s/\n",
      r.noisy.c_str(), r.hoi.c_str(), r.evaluation.markdown().c_str(), r.rendered, r.png.c_str());
  return r.evaluation.matched ? 0 : 1;
}

void add_construct_inputs(CLI::App* cmd, ConstructOptions& con) {
  cmd->add_option("--masks", con.masks,
                  "grabcut (default, stand-in for SAM2), files (DIR/masks) or a mask directory");
  cmd->add_option("--matches", con.matches,
                  "sift (default, stand-in for RoMa) or a directory of correspondence files");
  cmd->add_option("--contact-sheets", con.contact_sheets_dir, "write one PNG per paired clip here");
  cmd->add_option("--action-groups", con.action_groups,
                  "action-group table (default: the data directory's action_groups.json)");
  cmd->add_option("--min-object-px", con.filter.min_object_side_px,
                  "filter step 4: shorter box side, px (default 24)");
  cmd->add_option("--max-object-frac", con.filter.max_object_area_frac,
                  "filter step 5: box area / image area (default 0.5)");
  cmd->add_option("--dt-iou", con.pairing.dt_iou_thres, "DT_IOU_THRES (default 0.02)");
  cmd->add_option("--period-relative", con.pairing.period_relative,
                  "interaction period: frames whose dilated hand-object mask IoU exceeds this "
                  "fraction of the clip's largest (default 0.5; 0 = the absolute 0.01 alone, "
                  "which takes in the frame before the hand touches)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("!--reference-closest", con.pairing.reference_before,
                "the reference frame is the object-only frame closest to the period on either "
                "side (the paper's words), not the closest one before it (default)");
  cmd->add_flag("!--no-ecc", con.pairing.ecc_fallback,
                "no dense fallback: a clip whose frames of contact all have too few "
                "correspondences fails, instead of being aligned by ECC (OpenCV's "
                "findTransformECC; not the paper's, which matches densely with RoMa)");
}

void add_reconstruct_inputs(CLI::App* cmd, ReconstructOptions& rec) {
  cmd->add_option("--recon-sheets", rec.contact_sheets_dir,
                  "write one PNG per clip here: I_ref, I_hoi, each stage's overlay, contacts");
  cmd->add_option("--meshes", rec.meshes_dir,
                  "InstantMesh outputs: DIR/<video_id>.obj (canonical frame, docs)");
  cmd->add_option("--mesh-library", rec.mesh_library,
                  "stand-in: retrieve the best-matching mesh of this store");
  cmd->add_option("--hands", rec.hands_dir,
                  "HaMeR outputs: DIR/<video_id>.json (scripts/hamer-to-freehoi)");
  cmd->add_option("--keypoints", rec.keypoints_dir,
                  "OpenPose JSON: DIR/<video_id>/*_<frame>_keypoints.json");
  cmd->add_option("--focal-px", rec.focal_px,
                  "the camera's focal length, pixels: replaces HaMeR's scaled_focal_length "
                  "(its crop convention, 5000/256 * max(W, H), not the camera's; the hand is "
                  "moved to keep its image) and the keypoint fit's max(W, H). Camera alignment "
                  "starts from the focal and barely moves it. Without it, a file whose focal "
                  "is that convention is refocused to the focal measured from the hand with "
                  "metric --depth (the hand at the map's depth sized as its keypoints are; "
                  "Quality focal_from_hand_depth), else to max(W, H), a guess (Quality "
                  "hamer_focal_convention_replaced)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("!--no-focal-from-depth", rec.focal_from_depth,
                "without --focal-px, refocus a HaMeR-convention file's hand (or fit the "
                "keypoints-only hand) at max(W, H) even with metric depth, instead of the focal "
                "measured from the hand");
  cmd->add_option("--depth", rec.depth_dir,
                  "optional metric depth maps: DIR/<video_id>/<frame>.png (16-bit mm) or .npy "
                  "(metres); they fix the object's metric scale and the hand's distance");
  cmd->add_flag("!--depth-relative", rec.hand_object.depth_metric,
                "the depth maps are relative (a monocular estimator): use them only in the "
                "scale-invariant L_depth of camera alignment");
  cmd->add_flag("!--no-hand-depth", rec.hand_object.hand_depth,
                "with metric depth, leave the hand's distance to the contact zone (L_icp), as "
                "the paper's stage 3 does, instead of the depth map (freehoi's addition)");
  cmd->add_flag("!--no-contact-closing", rec.hand_object.closing.enabled,
                "leave a hand that stops 2-10 mm short of the object there, instead of pulling "
                "it on with L_phy's contact term (contact_closing.hpp)");
  cmd->add_option("--object-scores", rec.object_scores,
                  "JSON {video_id: score} (e.g. CLIP) instead of the stand-in score");
  cmd->add_option(
      "--dsc", rec.dsc_dir,
      "VLM answers to dsc-prompts: DIR/<video_id>.json, validated; without one (or refused) the "
      "DSC is the rule-based default from the part contacts, not a VLM");
  cmd->add_option("--hand-model", rec.hand, "hand model (default builtin-right)");
}

int main(int argc, char** argv) {
  run_on_chosen_allocator(argc, argv);  // train and generate: again, on tcmalloc
  CLI::App app{
      "freehoi: build, store and use 3D hand-object interaction datasets.\n"
      "Stores are directories of HDF5 shards (docs/store-format.md)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    return std::string("freehoi 0.1.0\nallocator: ") + allocator_in_use() +
           " (train and generate run on tcmalloc, the rest on glibc; FREEHOI_ALLOCATOR "
           "overrides: cli/allocator.hpp)";
  });

  std::string store, where, format = "obj", cloud = "object", out, input;
  std::vector<std::string> stores;  // info, query and merge take several
  bool json = false, verify = false;
  std::uint64_t id = 0;
  ImportMeshesOptions imp;

  auto* info = app.add_subcommand("info", "entities, components, sizes and schemas of a store");
  info->add_option("STORE", stores, "store directories (several: each, then the totals)")
      ->required();
  info->add_flag("--json", json, "print JSON");
  info->add_flag("--verify", verify, "read and check every row of every component");

  auto* query = app.add_subcommand("query", "ids of the entities matching an expression");
  query->add_option("STORE", stores, "store directories (several: the matches of each in turn)")
      ->required();
  query
      ->add_option("--where", where,
                   "e.g. 'group=push and label:0', 'object=bunny', 'status=failed', "
                   "'has:ObjectPoints', 'split=train', 'label=0b0000011'")
      ->required();
  query->add_flag("--json", json, "one JSON object per line instead of bare ids");

  ReviewServerOptions rvw;
  std::string review_store;
  auto* review_cmd = app.add_subcommand(
      "review",
      "serve a local review page of a store: grid of renders, captions, metrics and failure "
      "reasons, filters (the query language), accept / reject / note by keyboard; decisions go "
      "to append-only review shards that query sees (review=accepted)");
  review_cmd->add_option("STORE", review_store, "the store")->required();
  review_cmd->add_option("--port", rvw.port, "port (default: any free port)");
  review_cmd->add_option("--host", rvw.host,
                         "address to listen on (default 127.0.0.1, this machine only; any "
                         "other address serves the network, with a warning)");
  review_cmd->add_option("--token", rvw.token,
                         "the access token (default: 32 random hex digits, printed in the URL)");

  SlurmScriptOptions slm;
  auto* slurm_cmd = app.add_subcommand(
      "slurm-script",
      "write sbatch scripts for a run in N parts: a job array (one task a part, --resume on "
      "requeue), a merge job after it, and submit.sh; then edit them and run submit.sh");
  slurm_cmd->add_option("--parts", slm.parts, "N: array tasks (parts)")->required();
  slurm_cmd->add_option("--store", slm.out, "the merged store the merge job writes")->required();
  slurm_cmd->add_option("--dir", slm.dir, "where the scripts go (default .)");
  slurm_cmd->add_option("--cpus", slm.cpus_per_task, "CPUs (and --threads) per task, default 2");
  slurm_cmd->add_option("--time", slm.time_limit, "time limit per task, default 24:00:00");
  slurm_cmd->add_option("--job-name", slm.job_name, "default freehoi");
  slurm_cmd->add_option("--partition", slm.partition, "Slurm partition (default: the cluster's)");
  slurm_cmd->add_option("--freehoi", slm.freehoi,
                        "the freehoi binary the tasks run (default: this one)");
  slurm_cmd
      ->add_option("COMMAND", slm.command,
                   "after --: the freehoi command and its arguments, without --out and "
                   "--part (e.g. -- reconstruct CON --meshes M --hands H)")
      ->required();
  MergeOptions mrg;
  auto* merge_cmd =
      app.add_subcommand("merge",
                         "one store from several (the parts of --part I/N runs): shards copied and "
                         "renumbered, not rewritten; duplicate entity ids refused");
  merge_cmd->add_option("STORE", mrg.inputs, "input store directories")->required();
  merge_cmd->add_option("--out", mrg.output, "output store (must not exist, or be empty)")
      ->required();
  merge_cmd->add_flag("!--no-verify", mrg.verify,
                      "skip reading every row of the inputs (checksums) before merging");

  auto* exp = app.add_subcommand(
      "export", "write an entity's object mesh (assimp) or a point cloud as PCD (PCL)");
  exp->add_option("STORE", store, "store directory")->required();
  exp->add_option("--id", id, "entity id (from query)")->required();
  exp->add_option("--format", format, "obj, ply, glb (the mesh) or pcd (a point cloud)")
      ->check(CLI::IsMember({"obj", "ply", "glb", "pcd"}));
  exp->add_option("--cloud", cloud,
                  "with --format pcd: object (ObjectPoints) or zone "
                  "(ContactZone), metres; default object")
      ->check(CLI::IsMember({"object", "zone"}));
  exp->add_option("--out", out, "output file (default ID.FORMAT)");

  // --part I/N on every construction command (engine/part.hpp).
  auto add_part_option = [&](CLI::App* c, Part& part) {
    c->add_option_function<std::string>(
         "--part",
         [&part](const std::string& text) {
           try {
             part = parse_part(text);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError(e.what());
           }
         },
         "I/N: only the entities of part I of N (0 <= I < N, by a hash of the source key), for "
         "N array tasks that each write their own store; join them with merge")
        ->type_name("I/N");
  };
  // When a shard is closed (engine/store/write_options.hpp); the defaults are the struct's.
  auto add_shard_options = [](CLI::App* c, WriteOptions& w) {
    c->add_option("--shard-entities", w.shard_entities,
                  "entities per shard (default " + std::to_string(w.shard_entities) + ")");
    c->add_option_function<double>(
         "--shard-mib",
         [&w](double mib) { w.shard_bytes = static_cast<std::size_t>(mib * (1 << 20)); },
         "a shard also closes at this many MiB of column data (default " +
             std::to_string(w.shard_bytes >> 20) +
             "); the writer holds two shards' buffers, one filling and one being written")
        ->check(CLI::PositiveNumber);
  };
  auto add_import_options = [&](CLI::App* c) {
    c->add_option("--threads", imp.threads, "worker threads (default: all cores)");
    c->add_option("--points", imp.sample.num_points,
                  "N_O surface points per object (default 3000)");
    c->add_option("--seed", imp.sample.seed, "sampling seed (default 0)");
    c->add_option("--unit-scale", imp.load.unit_scale_m, "metres per file unit (default 1)");
    c->add_flag("--drop-degenerate", imp.load.drop_degenerate_faces,
                "drop zero-area faces instead of failing the mesh");
    c->add_option("--deflate", imp.write.deflate_level,
                  "zlib level 1-9, 0 = uncompressed (default 1)");
    add_shard_options(c, imp.write);
    c->add_option("--max-in-flight", imp.max_in_flight,
                  "entities in memory at once (default 4 x threads)");
    c->add_flag("!--no-progress", imp.progress, "no progress line");
  };
  auto* import = app.add_subcommand("import-meshes",
                                    "import mesh files (OBJ PLY STL GLB/glTF FBX 3DS OFF DAE) "
                                    "into a store: validate, sample N_O points, normalize");
  import->add_option("DIR", imp.input_dir, "directory searched recursively")->required();
  import->add_option("--out", imp.store_dir, "store directory")->required();
  add_part_option(import, imp.part);
  import->add_flag("--resume", imp.resume, "continue a store: skip files it already holds");
  add_import_options(import);

  auto* demo = app.add_subcommand(
      "demo",
      "the main job on the bundled open meshes: import them, place the built-in hand by script "
      "(poke, push, lift) and refine it with the physical losses, evaluate a noisy copy, render "
      "PNGs");
  DemoOptions dem;
  std::string demo_data, demo_out = "out/demo-store";
  demo->add_option("--data", demo_data,
                   "mesh directory (default: open/meshes of the data directory)");
  demo->add_option(
      "--out", demo_out,
      "store directory (default out/demo-store; -hoi, -hoi-placed, -hoi-noisy, -png beside it)");
  add_import_options(demo);

  bool full = false;
  auto* show = app.add_subcommand("show", "print one entity's components as JSON");
  show->add_option("STORE", store, "store directory")->required();
  show->add_option("--id", id, "entity id")->required();
  show->add_flag("--full", full, "print whole arrays (default: row count and first rows)");

  auto* schema = app.add_subcommand("schema", "print every component's schema as JSON");

  std::string hand_model = "builtin-right", parts_png, save_model;
  auto* hand = app.add_subcommand(
      "hand",
      "describe a hand model and its 17 parts; render them to PNG. The default is the "
      "built-in WebXR hand (MIT, not MANO: geometric shape space, no pose blend shapes); "
      "mano-right/mano-left need your own MANO files converted by scripts/convert-mano");
  hand->add_option("--model", hand_model,
                   "builtin-right, builtin-left, mano-right, mano-left, or a .h5/.glb file");
  hand->add_option("--parts-png", parts_png, "write palmar and dorsal views coloured by part");
  hand->add_option("--save", save_model, "write the model as an HDF5 hand-model file");

  EvaluateOptions ev;
  std::string ev_format = "md", ev_out, pv = "halo";
  double pitch_mm = 0;
  std::string per_sample;
  auto* evaluate = app.add_subcommand(
      "evaluate",
      "the paper's Table 1 (P-IoU, P-F1, MPVPE, PD, PV, entropy, cluster size, P-FID, "
      "contact ratio; per action group when present) for a prediction store against a "
      "ground-truth store, matched by entity id");
  std::vector<std::string> ev_preds, ev_names;
  evaluate
      ->add_option("--pred", ev_preds,
                   "store of predictions (HandVertices, Joints21, PartContacts or ContactMaps); "
                   "repeat it (with --name each) for one table row per method, e.g. TOUCH and "
                   "TOUCH without TTA")
      ->required();
  evaluate
      ->add_option("--gt", ev.ground_truth_store,
                   "store of ground truth (HandVertices, PartContacts or ContactMaps, ObjectMesh)")
      ->required();
  evaluate->add_option("--name", ev_names, "method name for the table row (one per --pred)");
  evaluate->add_option("--format", ev_format, "md, csv or json")
      ->check(CLI::IsMember({"md", "csv", "json"}));
  evaluate->add_option("--out", ev_out, "write the table to this file");
  evaluate
      ->add_option("--pv", pv,
                   "penetration-volume convention: halo (grid over the boxes' intersection, 1 mm) "
                   "or grasptta (object surface voxels, 5 mm)")
      ->check(CLI::IsMember({"halo", "grasptta"}));
  evaluate->add_option("--pv-pitch-mm", pitch_mm, "grid pitch (default: the convention's)");
  evaluate->add_option(
      "--features", ev.features,
      "P-FID features: 'geometric' (built-in D2 shape distribution, NOT Point-E's PointNet++, "
      "not comparable to the paper) or an HDF5 file of features computed outside");
  evaluate->add_option(
      "--per-sample", per_sample,
      "also write one CSV line per sample (id, source key, action group, object category, "
      "P-IoU, P-F1, MPVPE mm, PD cm, PV cm3, contact)");
  evaluate->add_option("--threads", ev.threads, "worker threads (default: all cores)");
  evaluate->add_flag("!--no-progress", ev.progress, "no progress line");

  int render_size = 400;
  auto* render_cmd =
      app.add_subcommand("render",
                         "PNG of one entity: object and hand from three views, hand contacts in "
                         "red, contact heat (within 10 mm) shaded to red");
  render_cmd->add_option("STORE", store, "store directory")->required();
  render_cmd->add_option("--id", id, "entity id")->required();
  render_cmd->add_option("--out", out, "PNG file (default ID.png)");
  render_cmd->add_option("--size", render_size, "pixels per view (default 400)");

  ConstructOptions con;
  auto* construct_cmd = app.add_subcommand(
      "construct",
      "WildO2 front end: SSv2 clips -> six-step filter -> masks -> O2HOI frame pairs, into a "
      "store. "
      "Built-in stand-ins: GrabCut masks from the boxes (not SAM2), SIFT matches (not RoMa)");
  construct_cmd
      ->add_option("DIR", con.input_dir,
                   "labels.json (SSv2), boxes.json (Something-Else), videos/, optional masks/")
      ->required();
  construct_cmd->add_option("--out", con.store_dir, "store directory")->required();
  add_part_option(construct_cmd, con.part);
  construct_cmd->add_flag("--resume", con.resume, "continue a store: skip clips it already holds");
  add_construct_inputs(construct_cmd, con);
  construct_cmd->add_option("--threads", con.threads, "worker threads (default: all cores)");
  construct_cmd->add_option("--max-in-flight", con.max_in_flight,
                            "clips in memory at once (default 4 x threads)");
  add_shard_options(construct_cmd, con.write);
  construct_cmd->add_flag("!--no-progress", con.progress, "no progress line");

  SyntheticDatasetOptions syn;
  syn.out_dir = "out/synthetic-clips";
  auto* synth_cmd = app.add_subcommand(
      "synth-clips",
      "render synthetic SSv2-style clips with ground truth (the built-in hand poking, pushing, "
      "lifting, "
      "spinning the bundled meshes on a tiled table in front of OpenCV's sample photos)");
  synth_cmd->add_option("--out", syn.out_dir, "output directory (default out/synthetic-clips)");
  synth_cmd->add_option("--clips", syn.clips, "number of clips (default 12)");
  synth_cmd
      ->add_option("--first", syn.first_clip,
                   "index of the first clip (default 0): clip i is the same whatever the "
                   "first, so shards of one dataset can be written apart")
      ->check(CLI::NonNegativeNumber);
  synth_cmd->add_option("--frames", syn.clip.frames, "frames per clip (default 48, 4 s at 12 fps)");
  synth_cmd->add_option(
      "--meshes", syn.mesh_files,
      "mesh files (default: bunny_viz, cat, horse from the data directory's open/meshes)");
  synth_cmd->add_option("--backgrounds", syn.background_files,
                        "background photos (default: OpenCV samples in open/images)");
  synth_cmd->add_option("--format", syn.video_extension, ".webm (VP9, default), .mp4 or .avi");

  ReconstructOptions rec;
  auto* reconstruct_cmd = app.add_subcommand(
      "reconstruct",
      "WildO2 3D stages on a construct store's O2HOI pairs: object mesh, elevation search, camera "
      "alignment, hand refinement, contact maps and part contacts. Built-in stand-ins: "
      "mesh-library "
      "retrieval (not InstantMesh), OpenPose-keypoint fit (not HaMeR), silhouette score (not "
      "CLIP)");
  reconstruct_cmd
      ->add_option("CONSTRUCT_STORE", rec.construct_store, "the store freehoi construct wrote")
      ->required();
  reconstruct_cmd->add_option("--out", rec.store_dir, "output store")->required();
  add_part_option(reconstruct_cmd, rec.part);
  reconstruct_cmd->add_flag("--resume", rec.resume, "continue the output store");
  add_reconstruct_inputs(reconstruct_cmd, rec);
  add_shard_options(reconstruct_cmd, rec.write);
  reconstruct_cmd->add_option("--threads", rec.threads, "worker threads (default: all cores)");
  reconstruct_cmd->add_option("--max-in-flight", rec.max_in_flight,
                              "clips in memory at once (default 4 x threads)");
  reconstruct_cmd->add_flag("!--no-progress", rec.progress, "no progress line");

  BuildDatasetOptions bld;
  auto* build_cmd = app.add_subcommand(
      "build-dataset",
      "clips -> WildO2-style dataset in one streaming graph (construct + reconstruct), then the "
      "split; the same stand-ins as construct and reconstruct");
  build_cmd->add_option("DIR", bld.construct.input_dir, "as construct's DIR")->required();
  build_cmd->add_option("--out", bld.store_dir, "the dataset store (STORE.unsplit kept beside)")
      ->required();
  add_part_option(build_cmd, bld.part);
  build_cmd->add_flag("--resume", bld.resume, "continue STORE.unsplit, then split again");
  add_construct_inputs(build_cmd, bld.construct);
  add_reconstruct_inputs(build_cmd, bld.reconstruct);
  build_cmd->add_option("--seed", bld.split.seed, "split seed (default 0)");
  build_cmd->add_option("--threads", bld.threads, "worker threads (default: all cores)");
  add_shard_options(build_cmd, bld.construct.write);  // the unsplit store and the split's
  build_cmd->add_flag("!--no-progress", bld.progress, "no progress line");

  std::string recovery_clips, recovery_format = "markdown";
  auto* recovery_cmd = app.add_subcommand(
      "recovery",
      "how well a reconstructed store recovers the ground truth of the synth-clips it was made "
      "from: elevation, camera rotation and translation, MPVPE, contact IoU, PD, PV");
  recovery_cmd->add_option("STORE", store, "a store reconstruct or build-dataset wrote")
      ->required();
  recovery_cmd->add_option("--clips", recovery_clips, "the synth-clips directory")->required();
  recovery_cmd->add_option("--format", recovery_format, "markdown (default) or json");

  std::string prompts_out;
  auto* prompts_cmd = app.add_subcommand(
      "dsc-prompts",
      "write the appendix's DSC prompt and images per sample for your VLM; put its raw replies "
      "in OUT/answers/<video_id>.json and pass --dsc OUT/answers to reconstruct");
  prompts_cmd->add_option("STORE", store, "a reconstructed store")->required();
  prompts_cmd->add_option("--out", prompts_out, "output folder")->required();

  SynthHoiOptions shoi;
  auto* synth_hoi_cmd = app.add_subcommand(
      "synth-hoi",
      "a TOUCH training set without licensed data: scripted interactions (poke, push, lift; "
      "randomised approach direction, finger, depth, roll, curl) on the objects of a store, "
      "refined with the physical losses, with contact maps, part contacts, SSC, the rule-based "
      "DSC and the 4:1 split. Scripted poses, not captured ones");
  synth_hoi_cmd->add_option("--objects", shoi.objects_store, "an import-meshes store")->required();
  synth_hoi_cmd->add_option("--out", shoi.out_store, "output store (OUT.unsplit kept beside)")
      ->required();
  synth_hoi_cmd->add_option("--samples", shoi.samples, "number of samples (default 300)");
  synth_hoi_cmd->add_option("--seed", shoi.seed, "placement seed (default 0)");
  synth_hoi_cmd->add_option("--split-seed", shoi.split.seed, "split seed (default 0)");
  synth_hoi_cmd->add_option("--hand", shoi.hand, "hand model (default builtin-right)");
  synth_hoi_cmd->add_option("--object-size-m", shoi.object_size_m,
                            "longest side of each object, metres (default 0.12)");
  synth_hoi_cmd->add_option("--iterations", shoi.refinement.iterations,
                            "refinement iterations at most (default 100)");
  synth_hoi_cmd->add_option("--max-pd-cm", shoi.max_pd_cm,
                            "refined samples deeper than this fail (default 0.5 cm)");
  add_part_option(synth_hoi_cmd, shoi.part);
  synth_hoi_cmd->add_flag("--resume", shoi.resume,
                          "continue OUT.unsplit (a larger --samples adds the rest), split again");
  synth_hoi_cmd->add_option("--threads", shoi.threads, "worker threads (default: all cores)");
  synth_hoi_cmd->add_flag("!--no-progress", shoi.progress, "no progress line");

  SplitStoreOptions spl;
  auto* split_cmd = app.add_subcommand(
      "split",
      "copy a store with the 4:1 train/test split per 7-bit part-contact label (rare labels "
      "pooled) and weights for resampling by unique label");
  split_cmd->add_option("STORE", spl.input_store, "input store (reconstructed)")->required();
  split_cmd->add_option("--out", spl.output_store, "output store")->required();
  split_cmd->add_option("--seed", spl.split.seed, "seed (default 0)");
  split_cmd->add_option("--test-fraction", spl.split.test_fraction, "default 0.2 (4:1)");
  split_cmd->add_option("--min-category", spl.split.min_category,
                        "labels with fewer samples are pooled (default 5)");
  split_cmd->add_option("--threads", spl.threads, "worker threads (default: all cores)");
  add_shard_options(split_cmd, spl.write);
  split_cmd->add_flag("!--no-progress", spl.progress, "no progress line");

  TouchTrainOptions tr;
  auto* train_cmd = app.add_subcommand(
      "train",
      "train TOUCH (paper §4) on a sample store with libtorch on the CPU: the contact CVAEs "
      "(stage cvae), then the multi-level diffusion transformer (stage diffusion), then the "
      "refiner on the frozen diffusion's output with the physical losses (stage refiner); "
      "checkpoints every K steps, --resume continues the run. Text features come from the "
      "built-in hashed-n-gram encoder (not Qwen-7B) unless --text-features gives them");
  train_cmd
      ->add_option("--data", tr.data_store,
                   "store of samples (ObjectPoints, ManoParams, "
                   "ContactMaps, Captions; the train split when it has Split)")
      ->required();
  train_cmd->add_option("--out", tr.run_dir, "run directory (checkpoints, loss.csv, loss.png)")
      ->required();
  train_cmd
      ->add_option("--stage", tr.stage,
                   "cvae, diffusion, refiner (with --from) or all (default all: the three)")
      ->check(CLI::IsMember({"cvae", "diffusion", "refiner", "all"}));
  train_cmd->add_option("--from", tr.init_from,
                        "start a new run from the latest model of this run (and its model "
                        "config), e.g. --stage refiner on a run whose diffusion is trained");
  train_cmd
      ->add_option("--baseline", tr.baseline,
                   "text2hoi: Table 1's Text2HOI-style baseline, the same transformer without the "
                   "multi-level conditioning (every block the global condition of the first "
                   "level, no local contact features); with --from RUN --stage diffusion it "
                   "keeps RUN's text encoder and contact CVAEs. Not Text2HOI itself")
      ->check(CLI::IsMember({"text2hoi"}));
  train_cmd->add_option("--epochs", tr.epochs, "epochs per stage (default 10)");
  train_cmd->add_option("--batch", tr.batch, "samples per step (default 32)");
  train_cmd
      ->add_option(
          "--micro-batches", tr.micro_batches,
          "each step's batch cut into this many micro-batches computed side by side, one core "
          "each (default 2; best equal to --threads); above 1, the results follow from "
          "it and the seed, not from --threads")
      ->check(CLI::PositiveNumber);
  train_cmd->add_option("--lr", tr.lr, "Adam learning rate (default 1e-4)");
  train_cmd->add_option("--refiner-lr", tr.refiner_lr,
                        "the refiner stage's learning rate (default: --lr); it starts from the "
                        "trained diffusion, which a high rate undoes");
  train_cmd->add_option(
      "--text-features", tr.text_features,
      "HDF5 file of caption features computed outside (e.g. Qwen-7B's 4096-d): ssc/ids, "
      "ssc/features (N, D), dsc/ids, dsc/features by entity id; projected to 512 by the paper's "
      "MLP + GELU + LayerNorm instead of the built-in hashed-n-gram encoder. Token features "
      "(BERT / MPNet's 768-d per token): features (N, L, D) with lengths (N,), pooled by "
      "attention (a learned query) instead");
  train_cmd->add_option("--refiner-physics", tr.config.refiner_physics,
                        "weight of L_refiner (the physical losses at the paper's weights) in "
                        "the refiner's loss (default 0.1, measured; 1 is the paper's table "
                        "read literally)");
  train_cmd->add_option("--seed", tr.seed, "seed of weights, batches, noise (default 0)");
  train_cmd->add_option("--threads", tr.threads, "libtorch and oneTBB threads (default 1)");
  train_cmd->add_option("--checkpoint-every", tr.checkpoint_every, "steps (default 100)");
  train_cmd->add_option("--hand", tr.hand, "hand model (default builtin-right)");
  train_cmd->add_option("--latent", tr.config.latent, "transformer width (default 512)");
  train_cmd->add_option("--layers", tr.config.layers, "transformer blocks (default 8)");
  train_cmd->add_option("--first-local-block", tr.config.first_local_block,
                        "first block with the local condition (default 4)");
  train_cmd->add_option("--points", tr.config.object_points, "N_O object points (default 3000)");
  train_cmd->add_flag("--resume", tr.resume, "continue the run in --out from its last checkpoint");
  train_cmd->add_flag("!--no-progress", tr.progress, "no progress line");

  GenerateOptions gen;
  auto* generate_cmd = app.add_subcommand(
      "generate",
      "hands for objects and captions with a trained TOUCH run: contact maps from the CVAEs, "
      "then DDPM sampling of the diffusion transformer, the refiner's pass (when the run "
      "trained it), then test-time adaptation; the hands get contact maps and part contacts, "
      "ready for `freehoi evaluate`");
  generate_cmd->add_option("--model", gen.model_run, "run directory of `freehoi train`")
      ->required();
  generate_cmd->add_option("--checkpoint", gen.checkpoint,
                           "a folder of RUN/checkpoints (default: RUN/latest)");
  generate_cmd->add_option("--captions", gen.captions_store,
                           "store of samples (ObjectPoints, Captions): their objects and captions");
  generate_cmd
      ->add_option("--split", gen.split, "with --captions: train, test or all (default test)")
      ->check(CLI::IsMember({"train", "test", "all"}));
  generate_cmd->add_option("--objects", gen.objects_store,
                           "or: a store of objects (ObjectPoints) ...");
  generate_cmd->add_option("--text", gen.text, "... and one caption for all of them");
  generate_cmd->add_option("--text-features", gen.text_features,
                           "for a run trained with --text-features: the same kind of file, with "
                           "rows for the --captions store's samples");
  generate_cmd->add_option("--samples", gen.samples, "generations per input (default 1)");
  generate_cmd->add_flag("!--no-refiner", gen.refiner,
                         "leave out the refiner's pass (Table 1's \"w/o refiner\" row)");
  generate_cmd->add_flag("!--no-tta", gen.tta,
                         "no test-time adaptation (by default each hand's pose is optimised "
                         "against L_phy + 10 L_cyc towards the contact CVAEs' maps)");
  generate_cmd
      ->add_option("--baseline", gen.baseline,
                   "contactgen: Table 1's ContactGen-style contact-only baseline from the same "
                   "run: the contact CVAEs' maps, the hand placed on them by rigid ICP from 96 "
                   "start rotations, then optimised (pose, rotation and translation) against "
                   "L_phy + 10 L_cyc towards the maps; no diffusion, no refiner, no separate "
                   "TTA. Not ContactGen itself")
      ->check(CLI::IsMember({"contactgen"}));
  generate_cmd->add_option("--tta-iterations", gen.tta_iterations,
                           "test-time adaptation iterations (default 500, Adam, lr 1e-2 rad)");
  generate_cmd->add_option("--out", gen.out_store, "store to write")->required();
  generate_cmd->add_option("--seed", gen.seed, "seed (default 0)");
  generate_cmd->add_option("--hand", gen.hand, "hand model (default builtin-right)");
  generate_cmd->add_option("--threads", gen.threads, "worker threads (default: all cores)");
  generate_cmd->add_flag("!--no-progress", gen.progress, "no progress line");

  auto* data_dir_cmd = app.add_subcommand(
      "data-dir",
      "print the data directory in use: $FREEHOI_DATA_DIR, else ../share/freehoi beside the "
      "binary (an installed freehoi), else the source tree's data/");

  ContactsOptions cts;
  auto* contacts_cmd = app.add_subcommand(
      "contacts",
      "contact maps (the paper's algorithm) and the 17 part contacts with the 7-bit label for "
      "every "
      "sample with ObjectPoints and HandVertices, into a new store (other samples are copied)");
  contacts_cmd->add_option("STORE", cts.input_store, "input store")->required();
  contacts_cmd->add_option("--out", cts.out_store, "output store")->required();
  contacts_cmd->add_flag("--resume", cts.resume,
                         "continue the output store: skip samples it already holds");
  contacts_cmd->add_option("--alpha", cts.settings.alpha,
                           "upper vote quantile kept as candidates (default 0.4)");
  contacts_cmd->add_option("--beta", cts.settings.beta, "distance quantile (default 0.2)");
  contacts_cmd->add_option("--gamma", cts.settings.gamma,
                           "expansion radius in mean k-NN distances (default 0.2)");
  contacts_cmd->add_option("--threads", cts.threads, "worker threads (default: all cores)");
  contacts_cmd->add_flag("!--no-progress", cts.progress, "no progress line");

  CLI11_PARSE(app, argc, argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep stdout and stderr lines in order
  install_interrupt_handlers();
  try {
    if (*info) return cmd_info_stores(stores, json, verify);
    if (*query) {
      for (const auto& st : stores)
        if (int rc = cmd_query(st, where, json, stores.size() > 1)) return rc;
      return 0;
    }
    if (*review_cmd) {
      ReviewServer server(review_store, rvw);
      if (server.exposed())
        std::fprintf(stderr,
                     "freehoi review: warning: --host %s is not a loopback address: every "
                     "machine that reaches this one can connect, and anyone with the URL (its "
                     "token) can read the store and record decisions\n",
                     rvw.host.c_str());
      std::printf(
          "freehoi review: serving %s\n  %s\n(Ctrl-C stops; decisions are saved as "
          "they are made)\n",
          review_store.c_str(), server.url().c_str());
      std::fflush(stdout);
      std::thread watch([&] {
        while (!interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        server.stop();
      });
      server.run();
      request_interrupt();
      watch.join();
      return 0;
    }
    if (*slurm_cmd) {
      if (slm.freehoi.empty() || slm.freehoi == "freehoi") {
        std::error_code ec;
        const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
        slm.freehoi = ec ? argv[0] : self.string();
      }
      const SlurmScripts w = write_slurm_scripts(slm);
      std::printf("wrote %s, %s and %s\nsubmit with: bash %s\n", w.array_script.c_str(),
                  w.merge_script.c_str(), w.submit_script.c_str(), w.submit_script.c_str());
      return 0;
    }
    if (*merge_cmd) {
      const MergeResult r = merge_stores(mrg, component_catalog());
      std::printf("merge: %zu stores, %zu shards, %zu entities -> %s%s\n", r.stores, r.shards,
                  r.entities, mrg.output.c_str(), mrg.verify ? " (inputs verified)" : "");
      return 0;
    }
    if (*exp) return cmd_export(store, id, format, cloud, out);
    if (*show) return cmd_show(store, id, full);
    if (*import) return report_import(import_meshes(imp), imp.store_dir);
    if (*demo) {
      dem.import = imp;
      dem.import.input_dir = demo_data;
      dem.import.store_dir = demo_out;
      dem.threads = imp.threads;
      dem.progress = imp.progress;
      return cmd_demo(dem);
    }
    if (*reconstruct_cmd) {
      const ReconstructResult r = reconstruct(rec);
      std::printf(
          "reconstruct: %zu samples read, %zu already in the output, %zu written, %zu "
          "reconstructed%s\n\n%s",
          r.read, r.skipped, r.written, r.reconstructed, r.interrupted ? ", INTERRUPTED" : "",
          r.report_table().c_str());
      report_duplicates(r.duplicates);
      return r.interrupted ? kExitInterrupted : 0;
    }
    if (*build_cmd) {
      const BuildDatasetResult r = build_dataset(bld);
      std::printf("build-dataset: %zu labelled clips, %zu paired, %zu reconstructed%s\n\n%s\n%s",
                  r.construct.labelled, r.construct.paired, r.reconstruct.reconstructed,
                  r.construct.interrupted ? ", INTERRUPTED" : "",
                  r.construct.filter_table().c_str(), r.reconstruct.report_table().c_str());
      if (r.construct.interrupted) return kExitInterrupted;
      std::printf("\nsplit into %s: %zu train, %zu test\n", bld.store_dir.c_str(), r.split.train,
                  r.split.test);
      std::printf(
          "peak resident memory: %.0f MiB after the streaming graph, %.0f MiB with the "
          "split\n",
          r.streaming_peak_bytes / 1048576.0, r.peak_bytes / 1048576.0);
      report_duplicates(r.construct.duplicates);
      return 0;
    }
    if (*recovery_cmd) {
      const RecoveryTable t =
          recovery_table(store, recovery_clips, load_hand_model("builtin-right"));
      std::printf("%s\n",
                  recovery_format == "json" ? t.json().dump(2).c_str() : t.markdown().c_str());
      return t.samples.empty() ? 1 : 0;
    }
    if (*prompts_cmd) {
      const DscPromptsResult r = write_dsc_prompts(store, prompts_out);
      std::printf(
          "dsc-prompts: %zu prompts in %s (prompts.jsonl), %zu samples without part contacts left "
          "out\n",
          r.written, prompts_out.c_str(), r.skipped);
      return 0;
    }
    if (*generate_cmd) {
      const GenerateResult r = generate_store(gen);
      if (gen.baseline == "contactgen")
        std::printf(
            "generate: %zu samples written (%zu failed) to %s; ContactGen-style baseline: the "
            "contact maps, the hand placed on them and optimised (no diffusion, no refiner)\n",
            r.written, r.failed, gen.out_store.c_str());
      else
        std::printf(
            "generate: %zu samples written (%zu failed) to %s; refiner %s, test-time "
            "adaptation %s\n",
            r.written, r.failed, gen.out_store.c_str(),
            r.refined ? "applied" : (gen.refiner ? "not trained in this run" : "off"),
            gen.tta ? "on" : "off");
      return r.interrupted ? kExitInterrupted : 0;
    }
    if (*train_cmd) {
      // Which of the run's settings (config.json's keys) were given: --resume refuses a
      // changed one instead of ignoring it.
      const std::pair<const char*, const char*> run_settings[] = {
          {"--data", "data"},
          {"--stage", "stage"},
          {"--from", "init_from"},
          {"--baseline", "baseline"},
          {"--epochs", "epochs"},
          {"--batch", "batch"},
          {"--micro-batches", "micro_batches"},
          {"--lr", "lr"},
          {"--refiner-lr", "refiner_lr"},
          {"--text-features", "text_features"},
          {"--refiner-physics", "model/refiner_physics"},
          {"--seed", "seed"},
          {"--hand", "hand"},
          {"--latent", "model/latent"},
          {"--layers", "model/layers"},
          {"--first-local-block", "model/first_local_block"},
          {"--points", "model/object_points"}};
      for (const auto& [flag, key] : run_settings)
        if (train_cmd->get_option(flag)->count() > 0) tr.given.push_back(key);
      const TouchTrainResult r = train_touch(tr);
      std::printf("train: %lld/%lld steps on %zu samples (%zu skipped)%s\n",
                  static_cast<long long>(r.steps_done), static_cast<long long>(r.total_steps),
                  r.samples, r.skipped, r.finished ? "" : ", not finished");
      std::string stages;  // "read_batch | collate | train_step, checkpoint": stages apart overlap
      for (const auto& stage : r.graph) {
        stages += stages.empty() ? "" : " | ";
        for (std::size_t i = 0; i < stage.size(); ++i) stages += (i ? ", " : "") + stage[i];
      }
      if (!stages.empty()) std::printf("train: graph %s\n", stages.c_str());
      if (!r.curve.empty())
        std::printf("train: first loss %.6g, last loss %.6g (%s); curve in %s/loss.png\n",
                    r.curve.front().loss, r.curve.back().loss, r.curve.back().stage.c_str(),
                    tr.run_dir.c_str());
      return 0;
    }
    if (*synth_hoi_cmd) {
      const SynthHoiResult r = synth_hoi(shoi);
      std::printf(
          "synth-hoi: %zu samples written to %s%s, %zu failed, %zu already there, %zu left "
          "to other parts%s\n",
          r.written, shoi.out_store.c_str(), shoi.part.whole() ? ".unsplit" : "", r.failed,
          r.skipped, r.other_parts, r.interrupted ? ", INTERRUPTED" : "");
      for (const auto& [why, n] : r.failures) std::printf("  failed in %s: %zu\n", why.c_str(), n);
      if (r.interrupted) return kExitInterrupted;
      std::printf(
          "\n| %zu plausible samples | PD mean (cm) | PD max (cm) | PV mean (cm^3) | in contact "
          "|\n|---|---:|---:|---:|---:|\n",
          r.refined.samples);
      for (const auto* row : {&r.placed, &r.refined})
        std::printf("| %s | %.3f | %.3f | %.3f | %.0f %% |\n",
                    row == &r.placed ? "placed" : "refined", row->pd_cm, row->max_pd_cm,
                    row->pv_cm3, 100 * row->contact);
      if (!shoi.part.whole()) {
        std::printf("\npart %s: freehoi merge the parts' stores, then freehoi split\n",
                    shoi.part.to_string().c_str());
        return 0;
      }
      std::printf("\nsplit into %s: %zu train, %zu test (%zu labels, %zu pooled)\n",
                  shoi.out_store.c_str(), r.split.train, r.split.test, r.split.by_label.size(),
                  r.split.pooled_labels);
      return 0;
    }
    if (*split_cmd) {
      const SplitStoreResult r = split_store(spl);
      std::printf(
          "split: %zu train, %zu test, %zu failed samples copied without a split; %zu rare labels "
          "pooled\n\n",
          r.train, r.test, r.failed, r.pooled_labels);
      std::printf("| label7 | train | test |\n|---:|---:|---:|\n");
      for (const auto& [label, n] : r.by_label)
        std::printf("| %d | %zu | %zu |\n", label, n.first, n.second);
      return r.interrupted ? kExitInterrupted : 0;
    }
    if (*data_dir_cmd) {
      std::printf("%s\n", data_dir().c_str());
      return 0;
    }
    if (*contacts_cmd) {
      const ContactsResult r = compute_contacts(cts);
      std::printf(
          "contacts: %zu samples read, %zu already in the output, %zu written, %zu with contact "
          "maps, %zu failed%s\n",
          r.read, r.skipped, r.written, r.with_contacts, r.failed,
          r.interrupted ? ", INTERRUPTED" : "");
      report_duplicates(r.duplicates);
      return r.interrupted ? kExitInterrupted : 0;
    }
    if (*hand) return cmd_hand(hand_model, parts_png, save_model);
    if (*evaluate) {
      ev.metrics.pv_convention = pv == "halo" ? PvConvention::kHalo : PvConvention::kGraspTta;
      ev.metrics.pv_pitch_m = pitch_mm * 1e-3;
      if (!ev_names.empty() && ev_names.size() != ev_preds.size())
        throw std::invalid_argument("evaluate: " + std::to_string(ev_names.size()) +
                                    " --name for " + std::to_string(ev_preds.size()) +
                                    " --pred (give one name per prediction store, or none)");
      if (ev_preds.size() > 1) {
        if (!per_sample.empty())
          throw std::invalid_argument("evaluate: --per-sample takes a single --pred");
        return cmd_evaluate_methods(ev, ev_preds, ev_names, ev_format, ev_out);
      }
      ev.prediction_store = ev_preds.front();
      if (!ev_names.empty()) ev.method = ev_names.front();
      return cmd_evaluate(ev, ev_format, ev_out, per_sample);
    }
    if (*render_cmd) return cmd_render(store, id, out, render_size);
    if (*construct_cmd) {
      const ConstructResult r = construct(con);
      std::printf(
          "construct: %zu labelled clips, %zu already in the store, %zu written, %zu paired, %zu "
          "failed or filtered\n\n%s",
          r.labelled, r.skipped, r.written, r.paired, r.failed, r.filter_table().c_str());
      for (const auto& t : r.unknown_templates)
        std::printf("unknown template (no action group): %s\n", t.c_str());
      for (const auto& e : r.label_errors) std::printf("labels.json %s\n", e.c_str());
      report_duplicates(r.duplicates);
      std::printf(
          "\nwhy clips stopped: freehoi query %s --where status=failed --json; freehoi info %s\n",
          con.store_dir.c_str(), con.store_dir.c_str());
      return r.interrupted ? kExitInterrupted : 0;
    }
    if (*synth_cmd) {
      if (syn.mesh_files.empty()) syn.mesh_files = open_clip_meshes();
      if (syn.background_files.empty())
        for (const char* b : {"building.jpg", "home.jpg", "board.jpg", "fruits.jpg"})
          syn.background_files.push_back(data_path(std::string("open/images/") + b));
      const auto ids = write_synthetic_dataset(syn);
      std::printf(
          "synth-clips: %zu clips in %s (videos/, labels.json, boxes.json, masks/, gt/; adapter "
          "inputs: meshes/, hamer/, openpose/, depth/)\n",
          ids.size(), syn.out_dir.c_str());
      return 0;
    }
    if (*schema) {
      nlohmann::json j = nlohmann::json::array();
      for (std::size_t c = 0; c < component_catalog().size(); ++c)
        j.push_back(nlohmann::json::parse(component_catalog().at(c).schema.to_json()));
      std::cout << j.dump(2) << "\n";
      return 0;
    }
  } catch (const QueryError& e) {
    std::fprintf(stderr, "freehoi: bad --where expression: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "freehoi: %s\n", e.what());
    return 1;
  }
  return 0;
}
