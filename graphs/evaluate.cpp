#include "graphs/evaluate.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/failure.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/quality.hpp"
#include "engine/cancellation.hpp"
#include "engine/progress.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/eval/diversity.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/eval/point_features.hpp"

namespace freehoi {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ground-truth records of the entities in flight, shared with the metric workers.
class GroundTruthCache {
 public:
  void put(EntityId id, std::shared_ptr<const EntityRecord> r) {
    std::lock_guard<std::mutex> lock(mutex_);
    map_[id] = std::move(r);
  }
  std::shared_ptr<const EntityRecord> get(EntityId id) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = map_.find(id);
    return it == map_.end() ? nullptr : it->second;
  }
  void drop(EntityId id) {
    std::lock_guard<std::mutex> lock(mutex_);
    map_.erase(id);
  }

 private:
  mutable std::mutex mutex_;
  std::unordered_map<EntityId, std::shared_ptr<const EntityRecord>> map_;
};

class PredictionSource final : public EntitySource {
 public:
  PredictionSource(StoreReader& pred, StoreReader& gt, GroundTruthCache& cache, EvaluationReport& report)
      : pred_(pred), gt_(gt), cache_(cache), report_(report), ids_(pred.ids()) {}
  bool next(EntityRecord& out) override {
    if (next_ == ids_.size()) return false;
    const EntityId id = ids_[next_++];
    out.set_id(id);
    pred_.read(id, out);
    if (gt_.contains(id)) {
      auto g = std::make_shared<EntityRecord>(id);
      gt_.read(id, *g);
      cache_.put(id, std::move(g));
      ++report_.matched;
    }
    return true;
  }
  std::int64_t size_hint() const override { return static_cast<std::int64_t>(ids_.size()); }

 private:
  StoreReader &pred_, &gt_;
  GroundTruthCache& cache_;
  EvaluationReport& report_;
  std::vector<EntityId> ids_;
  std::size_t next_ = 0;
};

struct SampleResult {
  std::map<std::string, double> metrics;
  std::string verb;
  bool has_keypoints = false;
  Joints21f keypoints;
  Eigen::VectorXd pred_features, gt_features;
};

class MetricsSink final : public EntitySink {
 public:
  MetricsSink(GroundTruthCache& cache, const PointFeatureExtractor& features, EvaluationReport& report, Progress& progress)
      : cache_(cache), features_(features), report_(report), progress_(progress) {}
  void consume(EntityRecord& e) override {
    progress_.tick();
    ++report_.predictions;
    const auto gt = cache_.get(e.id());
    cache_.drop(e.id());
    const auto* failure = e.find<Failure>();
    const auto* quality = e.find<Quality>();
    if (failure || !quality) {
      ++report_.failed;
      report_.errors.push_back("entity " + std::to_string(e.id()) + ": " +
                               (failure ? failure->system + ": " + failure->message : "no HandVertices to evaluate"));
      return;
    }
    SampleResult r;
    for (std::size_t i = 0; i < quality->names.size(); ++i) r.metrics[quality->names[i]] = quality->values[i];
    const ClipMeta* meta = e.find<ClipMeta>();
    if ((!meta || meta->action_group.empty()) && gt) meta = gt->find<ClipMeta>();
    if (meta) r.verb = meta->action_group;
    if (const auto* k = e.find<Joints21>()) r.has_keypoints = true, r.keypoints = k->joints;
    try {
      r.pred_features = features_.features(e.id(), CloudRole::kPrediction, e.find<HandVertices>()->vertices.cast<double>());
      r.gt_features = features_.features(e.id(), CloudRole::kGroundTruth, gt->find<HandVertices>()->vertices.cast<double>());
    } catch (const std::exception& ex) {
      report_.errors.push_back("entity " + std::to_string(e.id()) + ": P-FID features: " + ex.what());
    }
    samples.push_back(std::move(r));
  }
  std::vector<SampleResult> samples;

 private:
  GroundTruthCache& cache_;
  const PointFeatureExtractor& features_;
  EvaluationReport& report_;
  Progress& progress_;
};

EvaluationRow aggregate(const std::string& name, const std::vector<const SampleResult*>& samples, int clusters, unsigned seed) {
  EvaluationRow row{name, samples.size(), kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  auto mean = [&](const char* key) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto* s : samples) {
      const auto it = s->metrics.find(key);
      if (it != s->metrics.end()) sum += it->second, ++n;
    }
    return n ? sum / static_cast<double>(n) : kNaN;
  };
  row.p_iou = mean("p_iou");
  row.p_f1 = mean("p_f1");
  row.mpvpe_mm = mean("mpvpe_mm");
  row.pd_cm = mean("pd_cm");
  row.pv_cm3 = mean("pv_cm3");
  row.contact_ratio = mean("contact");
  std::vector<Joints21f> kp;
  for (const auto* s : samples)
    if (s->has_keypoints) kp.push_back(s->keypoints);
  if (kp.size() >= 2) {
    const DiversityScores d = grasp_diversity(kp, clusters, seed);
    row.entropy = d.entropy;
    row.cluster_size_cm = d.cluster_size_cm;
  }
  std::vector<const SampleResult*> with;
  for (const auto* s : samples)
    if (s->pred_features.size() && s->gt_features.size()) with.push_back(s);
  if (with.size() >= 2) {
    const Eigen::Index dims = with[0]->pred_features.size();
    Eigen::MatrixXd a(static_cast<Eigen::Index>(with.size()), dims), b(static_cast<Eigen::Index>(with.size()), dims);
    for (std::size_t i = 0; i < with.size(); ++i) {
      a.row(static_cast<Eigen::Index>(i)) = with[i]->pred_features.transpose();
      b.row(static_cast<Eigen::Index>(i)) = with[i]->gt_features.transpose();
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
      {"P-IoU ↑", "p_iou", &EvaluationRow::p_iou, 3},           {"P-F1 ↑", "p_f1", &EvaluationRow::p_f1, 3},
      {"MPVPE (mm) ↓", "mpvpe_mm", &EvaluationRow::mpvpe_mm, 2}, {"PD (cm) ↓", "pd_cm", &EvaluationRow::pd_cm, 3},
      {"PV (cm³) ↓", "pv_cm3", &EvaluationRow::pv_cm3, 2},       {"Ent. ↑", "entropy", &EvaluationRow::entropy, 2},
      {"CS (cm) ↑", "cluster_size_cm", &EvaluationRow::cluster_size_cm, 2},
      {"P-FID ↓", "p_fid", &EvaluationRow::p_fid, 4},             {"contact ratio", "contact_ratio", &EvaluationRow::contact_ratio, 3}};
  return c;
}

}  // namespace

std::string EvaluationReport::markdown() const {
  std::ostringstream o;
  o << "| Method | samples |";
  for (const auto& c : columns()) o << " " << c.header << " |";
  o << "\n|---|---:|";
  for (std::size_t i = 0; i < columns().size(); ++i) o << "---:|";
  o << "\n| " << overall.name << " | " << overall.samples << " |";
  for (const auto& c : columns()) o << " " << fmt(overall.*c.field, c.digits) << " |";
  o << "\n";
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
  o << "\n" << predictions << " predictions, " << matched << " matched to ground truth, " << failed << " failed; P-FID features: "
    << features << "; settings " << settings_json << "\n";
  return o.str();
}

std::string EvaluationReport::csv() const {
  std::ostringstream o;
  o << "table,name,samples";
  for (const auto& c : columns()) o << "," << c.key;
  o << "\n";
  auto line = [&](const char* table, const EvaluationRow& r) {
    o << table << "," << r.name << "," << r.samples;
    for (const auto& c : columns()) o << "," << (std::isnan(r.*c.field) ? "" : fmt(r.*c.field, 6));
    o << "\n";
  };
  line("overall", overall);
  for (const auto& r : per_verb) line("verb", r);
  return o.str();
}

std::string EvaluationReport::json() const {
  auto row = [](const EvaluationRow& r) {
    nlohmann::json j{{"name", r.name}, {"samples", r.samples}};
    for (const auto& c : columns()) j[c.key] = std::isnan(r.*c.field) ? nlohmann::json(nullptr) : nlohmann::json(r.*c.field);
    return j;
  };
  nlohmann::json j{{"overall", row(overall)}, {"per_verb", nlohmann::json::array()}, {"predictions", predictions},
                   {"matched", matched}, {"failed", failed}, {"errors", errors}, {"features", features},
                   {"settings", nlohmann::json::parse(settings_json)}};
  for (const auto& r : per_verb) j["per_verb"].push_back(row(r));
  return j.dump(2);
}

EvaluationReport evaluate_stores(const EvaluateOptions& o) {
  EvaluationReport report;
  StoreReader pred(o.prediction_store, component_catalog());
  StoreReader gt(o.ground_truth_store, component_catalog());
  const auto features = make_feature_extractor(o.features);
  report.features = features->name();
  report.settings_json = nlohmann::json{{"metrics", nlohmann::json::parse(o.metrics.to_json())},
                                        {"clusters", o.clusters}, {"seed", o.seed}}
                             .dump();
  GroundTruthCache cache;
  PredictionSource source(pred, gt, cache, report);
  Progress progress("evaluate", source.size_hint(), 1.0, o.progress);
  MetricsSink sink(cache, *features, report, progress);
  Scheduler scheduler;
  scheduler.add(make_sample_metrics_system([&cache](EntityId id) { return cache.get(id); }, o.metrics));
  RunOptions run;
  run.threads = o.threads;
  run.record_provenance = false;
  run.should_stop = [] { return interrupted(); };
  scheduler.run_streaming(source, sink, run);
  progress.finish();
  report.interrupted = interrupted();
  std::vector<const SampleResult*> all;
  std::map<std::string, std::vector<const SampleResult*>> by_verb;
  for (const auto& s : sink.samples) {
    all.push_back(&s);
    if (!s.verb.empty()) by_verb[s.verb].push_back(&s);
  }
  report.overall = aggregate(o.method, all, o.clusters, o.seed);
  for (const auto& [verb, samples] : by_verb) report.per_verb.push_back(aggregate(verb, samples, o.clusters, o.seed));
  std::stable_sort(report.per_verb.begin(), report.per_verb.end(),
                   [](const EvaluationRow& a, const EvaluationRow& b) { return a.samples > b.samples; });
  return report;
}

}  // namespace freehoi
