// run_to_store / run_to_registry: resume, duplicate keys, interruption and the summary.
#include <gtest/gtest.h>

#include "engine/cancellation.hpp"
#include "engine/pipeline.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

using test::test_catalog;

// Keys key/0 .. key/(n-1); `repeat` >= 0 gives that key a second time right after it.
class KeySource : public EntitySource {
 public:
  KeySource(int n, int repeat = -1) : n_(n), repeat_(repeat) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    const int k = again_ ? repeat_ : i_++;
    again_ = !again_ && k == repeat_;
    const std::string key = "key/" + std::to_string(k);
    out.set_id(entity_id_from_key(key));
    out.emplace(SourceFile{key, "", ""});
    out.emplace(test::Tier{static_cast<std::uint8_t>(k % 4)});
    return true;
  }
  std::int64_t size_hint() const override { return n_; }

 private:
  int n_, repeat_, i_ = 0;
  bool again_ = false;
};

Scheduler labels_graph() {
  Scheduler s;
  s.add(make_system("label", [](const test::Tier& t, test::Labels& l) {
    if (t.split == 3) throw ComponentError("Tier", "test split", {}, "held out");
    l.label7 = t.split;
  }));
  return s;
}

TEST(Pipeline, ResumeSkipsFinishedKeysAndCountsFailures) {
  test::TempDir dir;
  PipelineOptions po;
  po.progress = false;
  {
    Scheduler g = labels_graph();
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
    KeySource src(10);
    const PipelineSummary s = run_to_store(g, src, w, po);
    EXPECT_EQ(s.stored, 10u);
    EXPECT_EQ(s.failed, 2u);  // keys 3 and 7
    EXPECT_EQ(s.failures.at("label"), 2u);
    EXPECT_EQ(s.failures.at("label/held out"), 2u);
    EXPECT_FALSE(s.interrupted);
  }
  Scheduler g = labels_graph();
  StoreWriter w(dir / "s", test_catalog(), OpenMode::kAppend);
  KeySource src(25);
  std::vector<std::string> seen;
  po.on_entity = [&](EntityRecord& e) { seen.push_back(e.find<SourceFile>()->key); };
  const PipelineSummary s = run_to_store(g, src, w, po);
  EXPECT_EQ(s.skipped, 10u);
  EXPECT_EQ(s.stored, 15u);
  ASSERT_EQ(seen.size(), 15u);
  EXPECT_EQ(seen.front(), "key/10");  // in source order
  EXPECT_EQ(StoreReader(dir / "s", test_catalog()).entities(), 25u);
}

// The same key twice in one run (two symlinks spelled alike, a repeated video id) is that
// entity's problem, reported in the summary; the run goes on and stores the rest.
TEST(Pipeline, DuplicateKeysAreReportedNotFatal) {
  test::TempDir dir;
  Scheduler g = labels_graph();
  StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
  KeySource src(20, 4);
  PipelineOptions po;
  po.progress = false;
  const PipelineSummary s = run_to_store(g, src, w, po);
  EXPECT_EQ(s.entities, 21u);
  EXPECT_EQ(s.stored, 20u);
  ASSERT_EQ(s.duplicates.size(), 1u);
  EXPECT_NE(s.duplicates[0].find("(key/4)"), std::string::npos) << s.duplicates[0];
  EXPECT_EQ(StoreReader(dir / "s", test_catalog()).entities(), 20u);
}

TEST(Pipeline, InterruptStopsTakingEntitiesAndKeepsWhatFinished) {
  test::TempDir dir;
  Scheduler g = labels_graph();
  StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
  KeySource src(100000);
  PipelineOptions po;
  po.progress = false;
  int n = 0;
  po.on_entity = [&](EntityRecord&) {
    if (++n == 50) request_interrupt();
  };
  const PipelineSummary s = run_to_store(g, src, w, po);
  clear_interrupt();
  EXPECT_TRUE(s.interrupted);
  EXPECT_GE(s.stored, 50u);
  EXPECT_LT(s.stored, 100000u);
  EXPECT_EQ(StoreReader(dir / "s", test_catalog()).entities(), s.stored);
}

TEST(Pipeline, RunToRegistryGathersResults) {
  Scheduler g = labels_graph();
  Registry r;
  KeySource src(12);
  PipelineOptions po;
  po.progress = false;
  const PipelineSummary s = run_to_registry(g, src, r, po);
  EXPECT_EQ(s.stored, 12u);
  EXPECT_EQ(s.failed, 3u);
  EXPECT_EQ(r.size(), 12u);
  int labelled = 0;
  r.view<test::Labels>().each([&](EntityId id, test::Labels& l) {
    ++labelled;
    EXPECT_EQ(l.label7, r.get<test::Tier>(id).split);
  });
  EXPECT_EQ(labelled, 9);
}

}  // namespace
}  // namespace freehoi
