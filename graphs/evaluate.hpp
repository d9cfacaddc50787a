// The evaluate graph: a store of predictions against a store of ground truth, matched by
// entity id, into the paper's Table 1 (and its per-verb table when samples carry action groups).
//
//   PredictionSource (pred entity + its ground truth) -> sample_metrics -> MetricsSink
//
// then, over all samples: means of the per-sample metrics, diversity (K-means on canonical
// keypoints) of the predictions, and P-FID between predicted and ground-truth hand clouds.
#pragma once

#include <string>
#include <vector>

#include "systems/eval/sample_metrics.hpp"

namespace freehoi {

struct EvaluateOptions {
  std::string prediction_store, ground_truth_store;
  std::string method = "prediction";  // row name in the table
  SampleMetricsSettings metrics;
  std::string features = "geometric";  // P-FID features: "geometric" or an HDF5 features file
  int clusters = 20;
  unsigned seed = 0;
  int threads = 0;
  bool progress = true;
};

// One row of the table; NaN where a metric could not be computed (missing inputs).
struct EvaluationRow {
  std::string name;
  std::size_t samples = 0;
  double p_iou, p_f1, mpvpe_mm, pd_cm, pv_cm3, contact_ratio, entropy, cluster_size_cm, p_fid;
};

struct EvaluationReport {
  EvaluationRow overall;
  std::vector<EvaluationRow> per_verb;  // sorted by sample count, largest first
  std::size_t predictions = 0, matched = 0, failed = 0;
  std::vector<std::string> errors;  // one line per failed sample (entity, component, what)
  std::string settings_json, features;
  bool interrupted = false;

  std::string markdown() const;
  std::string csv() const;
  std::string json() const;
};

EvaluationReport evaluate_stores(const EvaluateOptions& options);

}  // namespace freehoi
