// The hand, render and evaluate commands as a user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/hoi_demo.hpp"
#include "product_util.hpp"

namespace freehoi {
namespace {

const std::string kBin = test::freehoi_bin();

TEST(Cli, HandRenderAndEvaluate) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::run_command(kBin + " hand --model " + test::right_hand_file() + " --parts-png " +
                                  (dir / "parts.png") + " --save " + (dir / "m.h5"),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("thumb pad"), std::string::npos);
  EXPECT_FALSE(cv::imread(dir / "parts.png").empty());
  EXPECT_NE(test::run_command(kBin + " hand --model nonsense 2>&1", &out), 0);
  EXPECT_NE(out.find("unknown hand model"), std::string::npos) << out;

  ASSERT_EQ(test::import_ball_store(dir, 0.04, 2, 800), 0u);
  HoiDemoOptions h;
  h.objects_store = dir / "objects";
  h.out_store = dir / "gt";
  h.hand = test::right_hand_file();
  h.run.progress = false;
  build_hoi_demo(h);
  h.out_store = dir / "pred";
  h.pose_noise_rad = 0.1;
  h.refine = false;  // the scripted placement alone penetrates: PD and PV are not 0
  build_hoi_demo(h);

  StoreReader reader(dir / "gt", component_catalog());
  const EntityId id = reader.ids().front();
  ASSERT_EQ(test::run_command(kBin + " render " + (dir / "gt") + " --id " + std::to_string(id) +
                                  " --out " + (dir / "s.png") + " --size 100",
                              &out),
            0)
      << out;
  const cv::Mat img = cv::imread(dir / "s.png");
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 300);
  EXPECT_NE(test::run_command(kBin + " render " + (dir / "gt") + " --id 12345 2>&1", &out), 0);
  EXPECT_NE(out.find("no entity 12345"), std::string::npos) << out;

  ASSERT_EQ(test::run_command(kBin + " evaluate --no-progress --pred " + (dir / "pred") + " --gt " +
                                  (dir / "gt") + " --format json --out " + (dir / "table.json") +
                                  " --per-sample " + (dir / "samples.csv"),
                              &out),
            0)
      << out;
  std::ifstream table(dir / "table.json");
  const auto j = nlohmann::json::parse(table);
  // The per-sample CSV, averaged by Python's csv module, is the table's overall row.
  ASSERT_EQ(
      test::run_command("/usr/bin/python3 -c \"import csv, json\n"
                        "rows = list(csv.DictReader(open('" +
                            (dir / "samples.csv") +
                            "')))\n"
                            "cols = ['p_iou', 'p_f1', 'mpvpe_mm', 'pd_cm', 'pv_cm3', 'contact']\n"
                            "print(json.dumps([len(rows)] + [sum(float(r[c]) for r in rows) / "
                            "len(rows) for c in cols]))\"",
                        &out),
      0)
      << out;
  const auto means = nlohmann::json::parse(out);
  EXPECT_EQ(means[0], 3);
  int k = 1;
  for (const char* c : {"p_iou", "p_f1", "mpvpe_mm", "pd_cm", "pv_cm3", "contact_ratio"})
    EXPECT_NEAR(means[k++].get<double>(), j["overall"][c].get<double>(), 1e-9) << c;
  EXPECT_GT(j["overall"]["pd_cm"].get<double>(), 0.0);
  EXPECT_EQ(j["matched"], 3);
  EXPECT_GT(j["overall"]["mpvpe_mm"].get<double>(), 0.5);
  EXPECT_EQ(j["per_verb"].size(), 3u);
  ASSERT_EQ(test::run_command(kBin + " evaluate --no-progress --pv grasptta --pred " +
                                  (dir / "pred") + " --gt " + (dir / "gt"),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("| Method | samples | P-IoU"), std::string::npos) << out;
  EXPECT_NE(out.find("grasptta"), std::string::npos) << out;

  // Several methods, one row each (Table 1's TOUCH / without TTA rows): each row is that
  // store's own evaluation; the ground truth against itself has MPVPE 0 and P-IoU 1.
  ASSERT_EQ(
      test::run_command(kBin + " evaluate --no-progress --format json --pred " + (dir / "pred") +
                            " --name noisy --pred " + (dir / "gt") + " --name truth --gt " +
                            (dir / "gt") + " --out " + (dir / "two.json"),
                        &out),
      0)
      << out;
  std::ifstream two_file(dir / "two.json");
  const auto two = nlohmann::json::parse(two_file);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0]["overall"]["name"], "noisy");
  for (const char* c : {"p_iou", "mpvpe_mm", "pd_cm", "pv_cm3"})
    EXPECT_DOUBLE_EQ(two[0]["overall"][c].get<double>(), j["overall"][c].get<double>()) << c;
  EXPECT_EQ(two[1]["overall"]["name"], "truth");
  EXPECT_DOUBLE_EQ(two[1]["overall"]["mpvpe_mm"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(two[1]["overall"]["p_iou"].get<double>(), 1.0);
  ASSERT_EQ(test::run_command(kBin + " evaluate --no-progress --pred " + (dir / "pred") +
                                  " --name noisy --pred " + (dir / "gt") + " --name truth --gt " +
                                  (dir / "gt"),
                              &out),
            0)
      << out;
  EXPECT_NE(out.find("| noisy | 3 |"), std::string::npos) << out;
  EXPECT_NE(out.find("| truth | 3 | 1.000 |"), std::string::npos) << out;
  EXPECT_NE(
      test::run_command(kBin + " evaluate --no-progress --pred " + (dir / "pred") + " --pred " +
                            (dir / "gt") + " --name one --gt " + (dir / "gt") + " 2>&1",
                        &out),
      0);
  EXPECT_NE(out.find("1 --name for 2 --pred"), std::string::npos) << out;
}

}  // namespace
}  // namespace freehoi
