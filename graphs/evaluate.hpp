// The evaluate graph: a store of predictions against a store of ground truth, matched by
// entity id, into the paper's Table 1 (and its per-verb table when samples carry action groups).
//
//   per sample, streaming:  PredictionSource (pred entity; its ground truth in a cache)
//                             -> sample_metrics  (MPVPE, P-IoU/F1, PD, PV, contact)
//                             -> hand_features   (P-FID features; independent, runs alongside)
//                             -> a registry of the results (heavy components dropped)
//   whole set, batch mode:  canonical_keypoints over the registry, then per group: means of
//                           the per-sample metrics, diversity (K-means of the canonical
//                           keypoints) and P-FID (Fréchet distance of the feature sets).
#pragma once

#include <string>
#include <vector>

#include "engine/run_settings.hpp"
#include "systems/eval/sample_metrics.hpp"

namespace freehoi {

struct EvaluateOptions {
  std::string prediction_store;
  std::string ground_truth_store;
  std::string method = "prediction";  // row name in the table
  SampleMetricsSettings metrics;
  std::string features = "geometric";  // P-FID features: "geometric" or an HDF5 features file
  int clusters = 20;
  unsigned seed = 0;
  RunSettings run;  // threads and progress

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("prediction_store", s.prediction_store, "store of predictions");
    v("ground_truth_store", s.ground_truth_store, "store of ground truth, matched by entity id");
    v("method", s.method, "the row's name in the table");
    v("metrics", s.metrics, "");
    v("features", s.features, "P-FID features: geometric (built-in D2) or an HDF5 file");
    v("clusters", s.clusters, "K-means clusters of the diversity metrics");
    v("seed", s.seed, "K-means seed");
    v("run", s.run, "");
  }
};

// One row of the table; NaN where a metric could not be computed (missing inputs).
struct EvaluationRow {
  std::string name;
  std::size_t samples = 0;
  double p_iou, p_f1, mpvpe_mm, pd_cm, pv_cm3, contact_ratio, entropy, cluster_size_cm, p_fid;
};

// One evaluated sample (`--per-sample`): NaN where a metric could not be computed.
struct SampleRow {
  EntityId id = 0;
  std::string source_key, action_group, object_category;
  double p_iou, p_f1, mpvpe_mm, pd_cm, pv_cm3, contact;
};

struct EvaluationReport {
  EvaluationRow overall;
  std::vector<EvaluationRow> per_verb;  // sorted by sample count, largest first
  std::vector<SampleRow> samples;       // the evaluated samples, in prediction-store order
  std::size_t predictions = 0, matched = 0, failed = 0;
  std::vector<std::string> errors;  // one line per failed sample (entity, component, what)
  nlohmann::json settings;
  std::string features;
  bool interrupted = false;

  std::string markdown() const;
  std::string csv() const;
  std::string json() const;
  // One line per sample: entity_id, source_key, action_group, object_category, then the
  // per-sample metrics of Table 1 with their units in the header (empty where NaN). The mean
  // of a column equals the overall row's value (diversity and P-FID are set metrics).
  std::string per_sample_csv() const;
};

EvaluationReport evaluate_stores(const EvaluateOptions& options);

// Table 1 with one row per method (each an EvaluationReport's overall row), in Markdown.
std::string table1_markdown(const std::vector<EvaluationRow>& rows);

}  // namespace freehoi
