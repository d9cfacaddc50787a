// freehoi evaluate --pred STORE... --gt STORE: the paper's Table 1.
#include "graphs/evaluate.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/command.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

void write_text(const std::string& text, const std::string& out) {
  if (out.empty()) {
    std::cout << text;
    return;
  }
  std::ofstream f(out);
  f << text;
  if (!f.flush()) throw std::runtime_error("cannot write " + out);
  std::printf("wrote %s\n", out.c_str());
}

class Evaluate : public Command {
 public:
  std::string name() const override { return "evaluate"; }
  std::string help() const override {
    return "the paper's Table 1 (P-IoU, P-F1, MPVPE, PD, PV, entropy, cluster size, P-FID, "
           "contact ratio; per action group when present) for a prediction store against a "
           "ground-truth store, matched by entity id";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("--pred", preds_,
                         "store of predictions (HandVertices, Joints21, PartContacts or "
                         "ContactMaps); repeat it (with --name each) for one table row per "
                         "method, e.g. TOUCH and TOUCH without TTA"));
    require(c.add_option("--gt", o_.ground_truth_store,
                         "store of ground truth (HandVertices, PartContacts or ContactMaps, "
                         "ObjectMesh)"),
            "/ground_truth_store");
    c.add_option("--name", names_, "method name for the table row (one per --pred)");
    c.add_option("--format", format_, "md, csv or json")
        ->check(CLI::IsMember({"md", "csv", "json"}));
    c.add_option("--out", out_, "write the table to this file");
    c.add_option("--pv", o_.metrics.pv_convention,
                 "penetration-volume convention: halo (grid over the boxes' intersection, 1 mm) "
                 "or grasptta (object surface voxels, 5 mm)")
        ->transform(CLI::CheckedTransformer(std::map<std::string, PvConvention>{
            {"halo", PvConvention::kHalo}, {"grasptta", PvConvention::kGraspTta}}));
    c.add_option_function<double>(
        "--pv-pitch-mm", [this](double mm) { o_.metrics.pv_pitch_m = mm * 1e-3; },
        "grid pitch in mm (0: the convention's)");
    c.add_option("--features", o_.features,
                 "P-FID features: 'geometric' (built-in D2 shape distribution, NOT Point-E's "
                 "PointNet++, not comparable to the paper) or an HDF5 file of features computed "
                 "outside");
    c.add_option("--per-sample", per_sample_,
                 "also write one CSV line per sample (id, source key, action group, object "
                 "category, P-IoU, P-F1, MPVPE mm, PD cm, PV cm3, contact)");
    add_run_flags(c, o_.run, kRunFlags);
  }
  int run() override {
    if (!names_.empty() && names_.size() != preds_.size())
      throw std::invalid_argument(std::to_string(names_.size()) + " --name for " +
                                  std::to_string(preds_.size()) +
                                  " --pred (give one name per prediction store, or none)");
    if (preds_.size() > 1 && !per_sample_.empty())
      throw std::invalid_argument("--per-sample takes a single --pred");
    std::vector<EvaluationReport> reports;
    for (std::size_t i = 0; i < preds_.size(); ++i) {
      EvaluateOptions o = o_;
      o.prediction_store = preds_[i];
      o.method = names_.empty() ? (preds_.size() > 1 ? preds_[i] : o_.method) : names_[i];
      reports.push_back(evaluate_stores(o));
      if (reports.back().interrupted) return kExitInterrupted;
    }
    if (!per_sample_.empty()) {
      write_text(reports[0].per_sample_csv(), per_sample_);
    }
    write_text(format(reports), out_);
    bool matched = true;
    for (const auto& r : reports) {
      for (const auto& e : r.errors)
        std::fprintf(stderr, "freehoi evaluate (%s): %s\n", r.overall.name.c_str(), e.c_str());
      matched = matched && r.matched > 0;
    }
    return matched ? 0 : 1;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  std::string format(const std::vector<EvaluationReport>& reports) const {
    if (reports.size() == 1)
      return format_ == "json"  ? reports[0].json()
             : format_ == "csv" ? reports[0].csv()
                                : reports[0].markdown();
    std::string text;
    if (format_ == "json") {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& r : reports) j.push_back(nlohmann::json::parse(r.json()));
      return j.dump(2) + "\n";
    }
    if (format_ == "csv") {
      for (std::size_t i = 0; i < reports.size(); ++i) {
        const std::string c = reports[i].csv();
        text += i == 0 ? c : c.substr(c.find('\n') + 1);  // one header
      }
      return text;
    }
    std::vector<EvaluationRow> rows;
    for (const auto& r : reports) rows.push_back(r.overall);
    text = table1_markdown(rows) + "\n";
    for (const auto& r : reports)
      text += r.overall.name + ": " + std::to_string(r.predictions) + " predictions, " +
              std::to_string(r.matched) + " matched, " + std::to_string(r.failed) + " failed\n";
    return text + "P-FID features: " + reports.front().features +
           "; per action group: evaluate one --pred at a time\n";
  }

  EvaluateOptions o_;
  SettingsOf<EvaluateOptions> settings_{o_, ""};
  std::vector<std::string> preds_, names_;
  std::string format_ = "md", out_, per_sample_;
};

}  // namespace

std::unique_ptr<Command> make_evaluate_command() { return std::make_unique<Evaluate>(); }

}  // namespace freehoi
