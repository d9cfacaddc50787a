#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "engine/failure.hpp"
#include "engine/pipeline.hpp"
#include "engine/provenance.hpp"
#include "engine/scheduler.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

struct X {
  int v = 0;
};
struct Y {
  int v = 0;
};
struct Z {
  int v = 0;
};
struct W {
  int v = 0;
};

TEST(SchedulerGraph, DependenciesFollowReadsAndWrites) {
  Scheduler s;
  const auto a = s.add(make_system("a", [](X& x) { x.v = 1; }));
  const auto b = s.add(make_system("b", [](const X& x, Y& y) { y.v = x.v; }));
  const auto c = s.add(make_system("c", [](X& x) { x.v = 2; }));
  const auto d = s.add(make_system("d", [](const Z& z, W& w) { w.v = z.v; }));
  const auto e = s.add(make_system("e", [](const Y& y, const Z&) {}));
  const auto f = s.add(make_system("f", [](const X&, const Z&) {}));
  EXPECT_EQ(s.systems()[b].reads.size(), 1u);
  EXPECT_EQ(s.systems()[b].writes.size(), 1u);
  EXPECT_TRUE(s.depends_on(b, a));   // write -> read
  EXPECT_TRUE(s.depends_on(c, a));   // write -> write
  EXPECT_TRUE(s.depends_on(c, b));   // read -> write
  EXPECT_FALSE(s.depends_on(d, a));  // nothing shared
  EXPECT_FALSE(s.depends_on(d, c));
  EXPECT_TRUE(s.depends_on(e, b));
  EXPECT_FALSE(s.depends_on(e, d));  // both only read Z
  EXPECT_TRUE(s.depends_on(f, c));
  EXPECT_FALSE(s.depends_on(f, d));
  // Direct edges only: c's parents are a and b, but a is implied through b.
  EXPECT_EQ(s.parents(c), std::vector<std::size_t>{b});
  EXPECT_NE(s.to_dot().find("s1 -> s2"), std::string::npos);
}

// Optional reads (const T*): a system runs with or without them, and the graph orders it after
// their writers as it does for a read.
TEST(SchedulerGraph, OptionalReadsAreReadsThatMayBeAbsent) {
  Scheduler s;
  const auto a = s.add(make_system("a", [](const X& x, Y& y) { y.v = x.v + 1; }));
  const auto b =
      s.add(make_system("b", [](const X& x, const Y* y, Z& z) { z.v = y ? 100 + y->v : x.v; }));
  EXPECT_EQ(s.systems()[b].optional_reads.size(), 1u);
  EXPECT_TRUE(s.depends_on(b, a));
  Registry r;
  const EntityId e = r.create();
  r.emplace(e, X{5});
  s.run_batch(r);
  EXPECT_EQ(r.get<Z>(e).v, 106);
  Scheduler alone;
  alone.add(make_system("b", [](const X& x, const Y* y, Z& z) { z.v = y ? 100 + y->v : x.v; }));
  Registry r2;
  const EntityId e2 = r2.create();
  r2.emplace(e2, X{5});
  alone.run_batch(r2);
  EXPECT_EQ(r2.get<Z>(e2).v, 5);
}

// In debug builds (FREEHOI_CHECK_ACCESS) a system that touches a component it did not declare
// aborts, naming both: the graph was built from the declarations, so the access could race.
TEST(SchedulerGraph, AnUndeclaredAccessAbortsInDebugBuilds) {
#ifndef FREEHOI_CHECK_ACCESS
  GTEST_SKIP() << "release build: accesses are checked in debug builds";
#else
  auto run = [](System sys) {
    Scheduler s;
    s.add(std::move(sys));
    Registry r;
    const EntityId e = r.create();
    r.emplace(e, X{});
    r.emplace(e, Y{});
    s.run_batch(r);
  };
  System reads;
  reads.name = "sneaky_reader";
  reads.reads = {&component_info<X>()};
  reads.run = [](ComponentAccess& e) { (void)e.find<Y>(); };
  EXPECT_DEATH(run(reads), "system sneaky_reader reads .*Y.* without declaring it");
  System writes;
  writes.name = "sneaky_writer";
  writes.reads = {&component_info<X>()};
  writes.run = [](ComponentAccess& e) { e.emplace<Z>(); };
  EXPECT_DEATH(run(writes), "system sneaky_writer writes .*Z.* without declaring it");
  System fine;  // reads what it declared, and reads back what it writes
  fine.name = "honest";
  fine.reads = {&component_info<X>()};
  fine.writes = {&component_info<Z>()};
  fine.run = [](ComponentAccess& e) {
    (void)e.find<X>();
    e.emplace<Z>();
    (void)e.find<Z>();
  };
  run(fine);
#endif
}

TEST(SchedulerBatch, IndependentSystemsRunTogetherWritersNever) {
  Registry r;
  for (int i = 0; i < 2000; ++i) {
    const EntityId e = r.create();
    r.emplace(e, Z{i});
  }
  // Two independent systems that wait for each other: they only both finish quickly if the
  // scheduler runs them at the same time.
  std::atomic<int> arrived{0};
  std::atomic<bool> met{false};
  auto rendezvous = [&] {
    static thread_local bool done = false;
    if (done) return;
    done = true;
    arrived++;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (arrived.load() < 2 && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
    if (arrived.load() >= 2) met = true;
  };
  // Each writer of X records the span of time its calls cover; the spans must not overlap.
  using Clock = std::chrono::steady_clock;
  struct Span {
    std::atomic<std::int64_t> first{INT64_MAX}, last{0};
    void record(std::int64_t t) {
      std::int64_t v = first.load();
      while (t < v && !first.compare_exchange_weak(v, t)) {
      }
      v = last.load();
      while (t > v && !last.compare_exchange_weak(v, t)) {
      }
    }
  } span_q, span_q2;
  auto now_ns = [] { return Clock::now().time_since_epoch().count(); };
  auto writing_x = [&](Span& span, X& x, int v) {
    span.record(now_ns());
    x.v += v;
    span.record(now_ns());
  };
  Scheduler s;
  std::atomic<bool> first_p{true}, first_q{true};
  s.add(make_system("p", [&](const Z&, W& w) {
    if (first_p.exchange(false)) rendezvous();
    w.v = 1;
  }));
  s.add(make_system("q", [&](const Z&, X& x) {
    if (first_q.exchange(false)) rendezvous();
    writing_x(span_q, x, 1);
  }));
  s.add(make_system("q2", [&](const Z&, X& x) { writing_x(span_q2, x, 10); }));
  RunOptions opt;
  opt.threads = 2;
  const RunStats st = s.run_batch(r, opt);
  EXPECT_EQ(st.failed, 0u);
  EXPECT_TRUE(met.load()) << "independent systems p and q did not run concurrently";
  EXPECT_LT(span_q.last.load(), span_q2.first.load()) << "two writers of X ran at the same time";
  r.view<X>().each([](EntityId, X& x) { EXPECT_EQ(x.v, 11); });
}

TEST(SchedulerBatch, ExceptionsBecomeFailures) {
  Registry r;
  std::vector<EntityId> ids;
  for (int i = 0; i < 300; ++i) {
    ids.push_back(r.create());
    r.emplace(ids.back(), Z{i});
  }
  Scheduler s;
  s.add(make_system("make_x", [](const Z& z, X& x) {
    if (z.v % 3 == 0)
      throw ComponentError("Z", "value " + std::to_string(z.v) + " is a multiple of 3",
                           {{"value", z.v}}, "bad input");
    x.v = z.v;
  }));
  s.add(make_system("x_to_y", [](const X& x, Y& y) { y.v = 2 * x.v; }));
  s.add(make_system("independent", [](const Z& z, W& w) { w.v = -z.v; }));
  RunOptions opt;
  opt.threads = 2;
  const RunStats st = s.run_batch(r, opt);
  EXPECT_EQ(st.failed, 100u);
  for (int i = 0; i < 300; ++i) {
    const EntityId e = ids[i];
    EXPECT_EQ(r.get<W>(e).v, -i);  // an unrelated system still ran
    if (i % 3 == 0) {
      const Failure& f = r.get<Failure>(e);
      EXPECT_EQ(f.system, "make_x");
      EXPECT_EQ(f.component, "Z");
      EXPECT_EQ(f.message, "value " + std::to_string(i) + " is a multiple of 3");
      EXPECT_EQ(f.category, "bad input");
      EXPECT_EQ(nlohmann::json::parse(f.detail), (nlohmann::json{{"value", i}}));
      EXPECT_EQ(failure_line(e, "k", f),
                "entity " + std::to_string(e) + " (k): make_x: Z: " + f.message);
      EXPECT_FALSE(r.has<X>(e));  // the failed system's write was removed
      EXPECT_FALSE(r.has<Y>(e));  // the downstream system skipped it
      EXPECT_EQ(r.get<Provenance>(e).systems, std::vector<std::string>{"independent"});
    } else {
      EXPECT_FALSE(r.has<Failure>(e));
      EXPECT_EQ(r.get<Y>(e).v, 2 * i);
      EXPECT_EQ(r.get<Provenance>(e).systems,
                (std::vector<std::string>{"make_x", "x_to_y", "independent"}));
    }
  }
}

TEST(SchedulerBatch, CancellationStopsEarly) {
  Registry r;
  for (int i = 0; i < 100000; ++i) r.emplace(r.create(), Z{i});
  std::atomic<int> processed{0};
  Scheduler s;
  s.add(make_system("slow", [&](const Z&, X& x) {
    ++processed;
    x.v = 1;
  }));
  s.add(make_system("after", [&](const X&, Y&) { ++processed; }));
  RunOptions opt;
  opt.threads = 2;
  std::atomic<int> polls{0};
  opt.should_stop = [&] { return ++polls > 3; };
  const RunStats st = s.run_batch(r, opt);
  EXPECT_TRUE(st.cancelled);
  EXPECT_LT(processed.load(), 200000);
}

class VectorSource : public EntitySource {
 public:
  explicit VectorSource(int n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    out.set_id(static_cast<EntityId>(1000 + i_));
    out.emplace(Z{i_});
    ++i_;
    ++alive;
    max_alive = std::max(max_alive.load(), alive.load());
    return true;
  }
  std::atomic<int> alive{0}, max_alive{0};

 private:
  int n_, i_ = 0;
};

class VectorSink : public EntitySink {
 public:
  explicit VectorSink(VectorSource& src) : src_(src) {}
  void consume(EntityRecord& e) override {
    order.push_back(e.id());
    ys.push_back(e.find<Y>() ? e.find<Y>()->v : -1);
    failed.push_back(e.find<Failure>() != nullptr);
    --src_.alive;
  }
  std::vector<EntityId> order;
  std::vector<int> ys;
  std::vector<bool> failed;

 private:
  VectorSource& src_;
};

TEST(SchedulerStreaming, OrderFailuresAndBoundedInFlight) {
  Scheduler s;
  s.add(make_system("make_x", [](const Z& z, X& x) {
    if (z.v % 7 == 3) throw std::runtime_error("bad z");
    // Uneven work so entities overtake each other before the sequencer.
    volatile double acc = 0;
    for (int k = 0; k < (z.v % 13) * 2000; ++k) acc = acc + k;
    x.v = z.v;
  }));
  s.add(make_system("x_to_y", [](const X& x, Y& y) { y.v = x.v + 1; }));
  for (std::size_t batch : {1, 4}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    VectorSource src(5000);
    VectorSink sink(src);
    RunOptions opt;
    opt.threads = 2;
    opt.max_in_flight = 12;
    opt.batch = batch;
    const RunStats st = s.run_streaming(src, sink, opt);
    ASSERT_EQ(sink.order.size(), 5000u);
    EXPECT_EQ(st.entities, 5000u);
    for (int i = 0; i < 5000; ++i) {
      EXPECT_EQ(sink.order[i], static_cast<EntityId>(1000 + i));  // source order
      EXPECT_EQ(sink.failed[i], i % 7 == 3);
      EXPECT_EQ(sink.ys[i], i % 7 == 3 ? -1 : i + 1);
    }
    // The source's one look-ahead packet may exist beside the limiter's count.
    EXPECT_LE(src.max_alive.load(), static_cast<int>(12 + batch));
  }
}

// A message reaches a system with two parents only once both have finished it, and what they
// wrote is there (diamond a -> b, c -> d).
TEST(SchedulerStreaming, DiamondJoinsBeforeTheChild) {
  Scheduler s;
  s.add(make_system("a", [](const Z& z, X& x) { x.v = z.v; }));
  s.add(make_system("b", [](const X& x, Y& y) {
    volatile double acc = 0;
    for (int k = 0; k < (x.v % 5) * 3000; ++k) acc = acc + k;
    y.v = x.v + 1;
  }));
  s.add(make_system("c", [](const X& x, W& w) { w.v = x.v + 2; }));
  s.add(make_system("d", [](EntityId id, const Y& y, const W& w, test::Tier& t) {
    if (y.v != w.v - 1) throw std::logic_error("d ran before b or c had finished");
    t.split = static_cast<std::uint8_t>(y.v % 4);
  }));
  EXPECT_EQ(s.parents(3), (std::vector<std::size_t>{1, 2}));
  VectorSource src(3000);
  struct : EntitySink {
    int bad = 0, n = 0;
    void consume(EntityRecord& e) override {
      ++n;
      const auto* t = e.find<test::Tier>();
      if (e.find<Failure>() || !t || t->split != (e.find<Z>()->v + 1) % 4) ++bad;
    }
  } sink;
  RunOptions opt;
  opt.threads = 2;
  opt.batch = 3;
  s.run_streaming(src, sink, opt);
  EXPECT_EQ(sink.n, 3000);
  EXPECT_EQ(sink.bad, 0);
}

// Two independent CPU-bound systems work on the same entity at the same time in streaming
// mode (each waits for the other to have started; run one after the other they would both
// time out), while a system that depends on one of them never overlaps it.
TEST(SchedulerStreaming, IndependentSystemsOverlapOnOneEntity) {
  using Clock = std::chrono::steady_clock;
  std::atomic<int> started{0};
  std::atomic<std::int64_t> p_end{0}, after_start{0};
  auto spin_until_both = [&] {
    started++;
    const auto until = Clock::now() + std::chrono::seconds(10);
    volatile double acc = 0;
    while (started.load() < 2 && Clock::now() < until) acc = acc + 1;  // CPU-bound wait
    return started.load() >= 2;
  };
  bool p_met = false, q_met = false;
  Scheduler s;
  s.add(make_system("p", [&](const Z&, X& x) {
    p_met = spin_until_both();
    x.v = 1;
    p_end = Clock::now().time_since_epoch().count();
  }));
  s.add(make_system("q", [&](const Z&, W& w) {
    q_met = spin_until_both();
    w.v = 2;
  }));
  s.add(make_system("after_p", [&](const X& x, Y& y) {
    after_start = Clock::now().time_since_epoch().count();
    y.v = x.v;
  }));
  EXPECT_FALSE(s.depends_on(1, 0));
  EXPECT_TRUE(s.depends_on(2, 0));
  VectorSource src(1);
  VectorSink sink(src);
  RunOptions opt;
  opt.threads = 2;
  s.run_streaming(src, sink, opt);
  ASSERT_EQ(sink.order.size(), 1u);
  EXPECT_TRUE(p_met && q_met) << "independent systems p and q did not run at the same time";
  EXPECT_GE(after_start.load(), p_end.load()) << "after_p started before p had finished";
  EXPECT_EQ(sink.ys[0], 1);
}

// An entity that arrives failed (read from a store, or failed by its source) is passed
// through untouched: no system runs on it and its Failure is kept.
TEST(SchedulerStreaming, EntitiesThatComeFailedPassThrough) {
  struct FailingSource : EntitySource {
    int i = 0;
    bool next(EntityRecord& out) override {
      if (i == 10) return false;
      out.set_id(static_cast<EntityId>(i));
      out.emplace(Z{i});
      if (i % 2) out.emplace(Failure{"reader", "Z", "came bad", "", "{}"});
      ++i;
      return true;
    }
  } src;
  std::atomic<int> runs{0};
  Scheduler s;
  s.add(make_system("x", [&](const Z& z, X& x) {
    ++runs;
    x.v = z.v;
  }));
  struct : EntitySink {
    int failed = 0, with_x = 0;
    void consume(EntityRecord& e) override {
      if (const auto* f = e.find<Failure>()) failed += f->system == "reader";
      with_x += e.find<X>() != nullptr;
    }
  } sink;
  const RunStats st = s.run_streaming(src, sink);
  EXPECT_EQ(runs.load(), 5);
  EXPECT_EQ(sink.failed, 5);
  EXPECT_EQ(sink.with_x, 5);
  EXPECT_EQ(st.failed, 0u);  // none failed in this run
}

// Settings are JSON values: a path with quotes and backslashes stays valid JSON in Provenance,
// and equal settings give equal text and hash whatever order their keys were given in.
TEST(SchedulerProvenance, SettingsAreJsonValues) {
  const std::string path = "C:\\hands\\\"my\" model.h5";
  Scheduler s;
  System sys = make_system("uses_path", [](const Z&, X& x) { x.v = 1; });
  sys.settings = {{"model", path}, {"alpha", 0.4}};
  s.add(sys);
  Registry r;
  r.emplace(r.create(), Z{1});
  RunOptions o;
  o.time_unix_s = 1;
  s.run_batch(r, o);
  const Provenance& p = r.get<Provenance>(0);
  ASSERT_EQ(p.params.size(), 1u);
  const auto parsed = nlohmann::json::parse(p.params[0]);
  EXPECT_EQ(parsed["model"], path);
  EXPECT_EQ(p.params[0], (nlohmann::json{{"alpha", 0.4}, {"model", path}}).dump());
  EXPECT_EQ(p.params_hash[0], entity_id_from_key(p.params[0]));
}

// Source of test entities for stores: a Meta and a Cloud seed per entity.
class SeedSource : public EntitySource {
 public:
  explicit SeedSource(int n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    const std::string key = "seed/" + std::to_string(i_);
    out.set_id(entity_id_from_key(key));
    out.emplace(SourceFile{key, "", i_ % 2 ? "odd" : "even"});
    out.emplace(Z{i_++});
    return true;
  }
  std::int64_t size_hint() const override { return n_; }

 private:
  int n_, i_ = 0;
};

// Two independent CPU-bound systems (they run concurrently) and a third that joins them; the
// store must come out the same with 1 and 2 threads.
void add_two_cpu_systems(Scheduler& s) {
  s.add(make_system("cloud", [](EntityId id, const Z& z, test::Cloud& c) {
    std::mt19937_64 rng(id);
    std::uniform_real_distribution<float> u(-1, 1);
    c.points.resize(64 + z.v % 17, 3);
    for (Eigen::Index r = 0; r < c.points.rows(); ++r)
      for (int k = 0; k < 3; ++k) c.points(r, k) = u(rng);
    volatile double acc = 0;
    for (int k = 0; k < 20000; ++k) acc = acc + std::sqrt(double(k));
    c.scale_m = static_cast<float>(c.points.norm());
    if (z.v % 11 == 5) throw ComponentError("Z", "eleven", {{"z", z.v}});
  }));
  s.add(make_system("labels", [](EntityId id, const Z& z, test::Labels& l) {
    std::mt19937_64 rng(id ^ 0x5eed);
    volatile double acc = 0;
    for (int k = 0; k < 20000; ++k) acc = acc + std::sqrt(double(k));
    l.label7 = static_cast<std::uint8_t>(rng() % 128);
    l.parts[static_cast<std::size_t>(z.v % 17)] = 1;
  }));
  s.add(make_system("meta", [](const test::Cloud& c, const test::Labels& l, test::Meta& m) {
    m.group = l.label7 % 2 ? "push" : "lift";
    m.fps = c.scale_m;
  }));
}

TEST(SchedulerDeterminism, SameStoreWithOneAndTwoThreads) {
  test::TempDir dir;
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  for (int threads : {1, 2}) {
    Scheduler s;
    add_two_cpu_systems(s);
    WriteOptions wo;
    wo.shard_entities = 37;
    StoreWriter store(dir / ("store" + std::to_string(threads)), test::test_catalog(),
                      OpenMode::kCreate, wo);
    SeedSource src(200);
    PipelineOptions po;
    po.run.threads = threads;
    po.progress = false;
    const PipelineSummary sum = run_to_store(s, src, store, po);
    EXPECT_EQ(sum.stored, 200u);
    EXPECT_EQ(sum.failed, 18u);  // z % 11 == 5
    EXPECT_EQ(sum.failures.at("cloud"), 18u);
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  const int rc =
      test::run_python("compare_stores.py", (dir / "store1") + " " + (dir / "store2"), &out);
  EXPECT_EQ(rc, 0) << out;
}

}  // namespace
}  // namespace freehoi
