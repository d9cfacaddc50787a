#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "components/catalog.hpp"
#include "engine/scheduler.hpp"
#include "graphs/import_meshes.hpp"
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
      throw ComponentError("Z", "value " + std::to_string(z.v) + " is a multiple of 3");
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
      EXPECT_NE(f.message.find("entity " + std::to_string(e)), std::string::npos) << f.message;
      EXPECT_NE(f.message.find("Z: value " + std::to_string(i)), std::string::npos) << f.message;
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

// Same inputs and seed, 1 or 2 threads: the stores must hold the same datasets.
TEST(SchedulerDeterminism, SameStoreWithOneAndTwoThreads) {
  test::TempDir dir;
  const std::string meshes = dir / "meshes";
  std::filesystem::create_directories(meshes + "/sub");
  for (int i = 0; i < 24; ++i)
    test::write_sphere_obj(meshes + (i % 3 ? "/" : "/sub/") + "s" + std::to_string(i) + ".obj",
                           0.02 + 0.005 * i, 1 + i % 3);
  std::ofstream(meshes + "/broken.obj") << "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  for (int threads : {1, 2}) {
    ImportMeshesOptions o;
    o.input_dir = meshes;
    o.store_dir = dir / ("store" + std::to_string(threads));
    o.threads = threads;
    o.progress = false;
    o.sample.num_points = 500;
    o.write.shard_entities = 5;
    const auto res = import_meshes(o);
    EXPECT_EQ(res.written, 25u);
    EXPECT_EQ(res.failed, 1u);
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  const int rc =
      test::run_python("compare_stores.py", (dir / "store1") + " " + (dir / "store2"), &out);
  EXPECT_EQ(rc, 0) << out;
}

}  // namespace
}  // namespace freehoi
