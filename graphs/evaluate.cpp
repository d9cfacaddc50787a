#include "graphs/evaluate.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "components/catalog.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/eval/diversity.hpp"
#include "systems/eval/hand_features.hpp"
#include "systems/eval/metrics.hpp"

namespace freehoi {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each prediction with its ground truth attached (GroundTruth, when the ground-truth store has
// the id). A prediction without HandVertices has nothing to evaluate: it comes out of the
// source failed, and says why. Keeps references to the readers and the report, which must
// outlive it.
class PredictionSource final : public EntitySource {
 public:
  PredictionSource(StoreReader& pred, StoreReader& gt, EvaluationReport& report)
      : pred_(pred), gt_(gt), report_(report), ids_(pred.ids()) {}
  bool next(EntityRecord& out) override {
    if (next_ == ids_.size()) return false;
    const EntityId id = ids_[next_++];
    pred_.read(id, out);
    if (gt_.contains(id)) {
      auto g = std::make_shared<EntityRecord>(id);
      gt_.read(id, *g);
      out.emplace(GroundTruth{std::move(g)});
      ++report_.matched;
    }
    if (!out.find<HandVertices>() && !out.find<Failure>())
      out.emplace(
          Failure{"evaluate", "HandVertices", "the prediction has none to evaluate", "", "{}"});
    return true;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(ids_.size()); }

 private:
  StoreReader &pred_, &gt_;
  EvaluationReport& report_;
  std::vector<EntityId> ids_;
  std::size_t next_ = 0;
};

// Transient: a sample's keypoints in HALO's canonical frame (cm), for diversity.
struct CanonicalKeypoints {
  Eigen::Matrix<double, 21, 3, Eigen::RowMajor> cm;
};

double metric(const Quality* q, const char* name) {
  if (!q) return kNaN;
  for (std::size_t i = 0; i < q->names.size(); ++i)
    if (q->names[i] == name) return q->values[i];
  return kNaN;
}

EvaluationRow aggregate(const std::string& name, Registry& reg, const std::vector<EntityId>& ids,
                        int clusters, unsigned seed) {
  EvaluationRow row{name, ids.size(), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  auto mean = [&](const char* key) {
    double sum = 0;
    std::size_t n = 0;
    for (EntityId id : ids)
      if (const double v = metric(reg.find<Quality>(id), key); !std::isnan(v)) sum += v, ++n;
    return n ? sum / static_cast<double>(n) : kNaN;
  };
  row.p_iou = mean("p_iou");
  row.p_f1 = mean("p_f1");
  row.mpvpe_mm = mean("mpvpe_mm");
  row.pd_cm = mean("pd_cm");
  row.pv_cm3 = mean("pv_cm3");
  row.contact_ratio = mean("contact");
  std::vector<const CanonicalKeypoints*> kp;
  for (EntityId id : ids)
    if (const auto* k = reg.find<CanonicalKeypoints>(id)) kp.push_back(k);
  if (kp.size() >= 2) {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(kp.size()), 63);
    for (std::size_t i = 0; i < kp.size(); ++i)
      X.row(static_cast<Eigen::Index>(i)) =
          Eigen::Map<const Eigen::RowVectorXd>(kp[i]->cm.data(), 63);
    const DiversityScores d = kmeans_diversity(X, clusters, seed);
    row.entropy = d.entropy;
    row.cluster_size_cm = d.cluster_size_cm;
  }
  std::vector<const HandFeatures*> with;
  for (EntityId id : ids)
    if (const auto* f = reg.find<HandFeatures>(id); f && f->error.empty()) with.push_back(f);
  if (with.size() >= 2) {
    const Eigen::Index dims = with[0]->pred.size();
    Eigen::MatrixXd a(static_cast<Eigen::Index>(with.size()), dims),
        b(static_cast<Eigen::Index>(with.size()), dims);
    for (std::size_t i = 0; i < with.size(); ++i) {
      a.row(static_cast<Eigen::Index>(i)) = with[i]->pred.transpose();
      b.row(static_cast<Eigen::Index>(i)) = with[i]->gt.transpose();
    }
    row.p_fid = frechet_distance(a, b);
  }
  return row;
}

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "-";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

struct Column {
  const char* header;
  const char* key;
  double EvaluationRow::*field;
  int digits;
};
const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"P-IoU ↑", "p_iou", &EvaluationRow::p_iou, 3},
      {"P-F1 ↑", "p_f1", &EvaluationRow::p_f1, 3},
      {"MPVPE (mm) ↓", "mpvpe_mm", &EvaluationRow::mpvpe_mm, 2},
      {"PD (cm) ↓", "pd_cm", &EvaluationRow::pd_cm, 3},
      {"PV (cm³) ↓", "pv_cm3", &EvaluationRow::pv_cm3, 2},
      {"Ent. ↑", "entropy", &EvaluationRow::entropy, 2},
      {"CS (cm) ↑", "cluster_size_cm", &EvaluationRow::cluster_size_cm, 2},
      {"P-FID ↓", "p_fid", &EvaluationRow::p_fid, 4},
      {"contact ratio", "contact_ratio", &EvaluationRow::contact_ratio, 3}};
  return c;
}

// Quotes a CSV field when it needs it (RFC 4180).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string table1_markdown(const std::vector<EvaluationRow>& rows) {
  std::ostringstream o;
  o << "| Method | samples |";
  for (const auto& c : columns()) o << " " << c.header << " |";
  o << "\n|---|---:|";
  for (std::size_t i = 0; i < columns().size(); ++i) o << "---:|";
  o << "\n";
  for (const auto& r : rows) {
    o << "| " << r.name << " | " << r.samples << " |";
    for (const auto& c : columns()) o << " " << fmt(r.*c.field, c.digits) << " |";
    o << "\n";
  }
  return o.str();
}

std::string EvaluationReport::markdown() const {
  std::ostringstream o;
  o << table1_markdown({overall});
  if (!per_verb.empty()) {
    o << "\nPer action group (the paper's per-verb table):\n\n| metric |";
    for (const auto& r : per_verb) o << " " << r.name << " |";
    o << "\n|---|";
    for (std::size_t i = 0; i < per_verb.size(); ++i) o << "---:|";
    o << "\n| samples |";
    for (const auto& r : per_verb) o << " " << r.samples << " |";
    o << "\n";
    for (const auto& c : columns()) {
      o << "| " << c.header << " |";
      for (const auto& r : per_verb) o << " " << fmt(r.*c.field, c.digits) << " |";
      o << "\n";
    }
  }
  o << "\n"
    << predictions << " predictions, " << matched << " matched to ground truth, " << failed
    << " failed; P-FID features: " << features << "; settings " << settings.dump() << "\n";
  return o.str();
}

std::string EvaluationReport::csv() const {
  std::ostringstream o;
  o << "table,name,samples";
  for (const auto& c : columns()) o << "," << c.key;
  o << "\n";
  auto line = [&](const char* table, const EvaluationRow& r) {
    o << table << "," << csv_field(r.name) << "," << r.samples;
    for (const auto& c : columns()) o << "," << (std::isnan(r.*c.field) ? "" : fmt(r.*c.field, 6));
    o << "\n";
  };
  line("overall", overall);
  for (const auto& r : per_verb) line("verb", r);
  return o.str();
}

std::string EvaluationReport::per_sample_csv() const {
  std::ostringstream o;
  o << "entity_id,source_key,action_group,object_category,p_iou,p_f1,mpvpe_mm,pd_cm,pv_cm3,"
       "contact\n";
  auto num = [](double v) {
    if (std::isnan(v)) return std::string();
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  };
  for (const SampleRow& s : samples)
    o << s.id << "," << csv_field(s.source_key) << "," << csv_field(s.action_group) << ","
      << csv_field(s.object_category) << "," << num(s.p_iou) << "," << num(s.p_f1) << ","
      << num(s.mpvpe_mm) << "," << num(s.pd_cm) << "," << num(s.pv_cm3) << "," << num(s.contact)
      << "\n";
  return o.str();
}

std::string EvaluationReport::json() const {
  auto row = [](const EvaluationRow& r) {
    nlohmann::json j{{"name", r.name}, {"samples", r.samples}};
    for (const auto& c : columns())
      j[c.key] = std::isnan(r.*c.field) ? nlohmann::json(nullptr) : nlohmann::json(r.*c.field);
    return j;
  };
  nlohmann::json j{{"overall", row(overall)},    {"per_verb", nlohmann::json::array()},
                   {"predictions", predictions}, {"matched", matched},
                   {"failed", failed},           {"errors", errors},
                   {"features", features},       {"settings", settings}};
  for (const auto& r : per_verb) j["per_verb"].push_back(row(r));
  return j.dump(2);
}

EvaluationReport evaluate_stores(const EvaluateOptions& o) {
  EvaluationReport report;
  StoreReader pred(o.prediction_store, component_catalog());
  StoreReader gt(o.ground_truth_store, component_catalog());
  const std::shared_ptr<const PointFeatureExtractor> features = make_feature_extractor(o.features);
  report.features = features->name();
  report.settings = {
      {"metrics", settings_to_json(o.metrics)}, {"clusters", o.clusters}, {"seed", o.seed}};

  // Per sample, streaming: the two metric systems are independent and run side by side.
  Scheduler per_sample;
  per_sample.add(make_sample_metrics_system(o.metrics));
  per_sample.add(make_hand_features_system(features));
  PredictionSource source(pred, gt, report);
  Registry results;
  PipelineOptions run = pipeline_options("evaluate", o.run);
  run.run.record_provenance = false;
  // What the whole-set stage needs stays; meshes and the ground truth are dropped.
  const std::vector<ComponentTypeId> keep = {
      component_type_id<SourceFile>(), component_type_id<ClipMeta>(),
      component_type_id<Joints21>(),   component_type_id<Quality>(),
      component_type_id<Failure>(),    component_type_id<HandFeatures>()};
  const IndexColumn& category =
      component_catalog()
          .index_columns()[static_cast<std::size_t>(component_catalog().find_column("object"))];
  std::unordered_map<EntityId, std::string> categories;
  run.on_entity = [&](EntityRecord& e) {
    const GroundTruth* g = e.find<GroundTruth>();
    const std::shared_ptr<const EntityRecord> truth = g ? g->record : nullptr;
    // The action group and object category come from the prediction, else its ground truth.
    if (truth && (!e.find<ClipMeta>() || e.find<ClipMeta>()->action_group.empty()))
      if (const auto* meta = truth->find<ClipMeta>()) e.emplace(*meta);
    std::string cat = category.name_of(e);
    if (cat.empty() && truth) cat = category.name_of(*truth);
    categories[e.id()] = cat;
    for (const auto& box : e.boxes())
      if (box && std::find(keep.begin(), keep.end(), box->info->type) == keep.end())
        e.remove(box->info->type);
  };
  const PipelineSummary s = run_to_registry(per_sample, source, results, run);
  report.predictions = s.entities;
  report.interrupted = s.interrupted;

  // Whole set, batch mode over the registry.
  Scheduler whole_set;
  whole_set.add(make_system("canonical_keypoints", [](const Joints21& j, CanonicalKeypoints& out) {
    out.cm = canonical_keypoints_cm(j.joints);
  }));
  RunOptions batch;
  batch.threads = o.run.threads;
  batch.record_provenance = false;
  whole_set.run_batch(results, batch);

  std::vector<EntityId> all;
  std::map<std::string, std::vector<EntityId>> by_verb;
  for (EntityId id : pred.ids()) {
    if (!results.valid(id)) continue;  // interrupted before it
    if (const Failure* f = results.find<Failure>(id)) {
      ++report.failed;
      const auto* src = results.find<SourceFile>(id);
      report.errors.push_back(failure_line(id, src ? src->key : "", *f));
      continue;
    }
    all.push_back(id);
    const auto* meta = results.find<ClipMeta>(id);
    if (meta && !meta->action_group.empty()) by_verb[meta->action_group].push_back(id);
    if (const auto* f = results.find<HandFeatures>(id); f && !f->error.empty())
      report.errors.push_back("entity " + std::to_string(id) + ": P-FID features: " + f->error);
    const Quality* q = results.find<Quality>(id);
    const auto* src = results.find<SourceFile>(id);
    report.samples.push_back({id, src ? src->key : "", meta ? meta->action_group : "",
                              categories[id], metric(q, "p_iou"), metric(q, "p_f1"),
                              metric(q, "mpvpe_mm"), metric(q, "pd_cm"), metric(q, "pv_cm3"),
                              metric(q, "contact")});
  }
  report.overall = aggregate(o.method, results, all, o.clusters, o.seed);
  for (const auto& [verb, ids] : by_verb)
    report.per_verb.push_back(aggregate(verb, results, ids, o.clusters, o.seed));
  std::stable_sort(
      report.per_verb.begin(), report.per_verb.end(),
      [](const EvaluationRow& a, const EvaluationRow& b) { return a.samples > b.samples; });
  return report;
}

}  // namespace freehoi
