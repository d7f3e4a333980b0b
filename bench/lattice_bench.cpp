// Neuron-update throughput of the lattice kernel, and time to a settled landscape on
// Boston_2_256.map against a Dijkstra baseline on the same move graph.
// Run: build/bench/binn_bench   (figures recorded in docs/performance.md)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <atomic>
#include <string>
#include <thread>

#include "binn/lattice/cspace.hpp"
#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/isa.hpp"
#include "binn/lattice/network.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/lattice/scene.hpp"
#include "movingai.hpp"

namespace {

using namespace binn::lattice;

Shape shape_of(int kind) {
  switch (kind) {
    case 0: return Shape::grid2d(256, 256);
    case 1: return Shape({Axis{90, 1.0, false}, Axis{90, 1.0, false}, Axis{24, 0.2618, true}});
    default: return Shape({Axis{200, 1.0, false}, Axis{200, 1.0, false}, Axis{72, 0.0873, true}});
  }
}

// args: lattice kind (0: 2-D 256x256, 1: 90x90x24, 2: 200x200x72), threads.
template <class T>
void BM_NeuronUpdates(benchmark::State& state) {
  const Shape s = shape_of(static_cast<int>(state.range(0)));
  ModelParams p;
  if (s.axes() == 3) p.A = 50;  // sub-critical with 26 neighbours
  Network<T> net(s, p);
  using Policy = typename Network<T>::ThreadPolicy;
  const Policy policy = state.range(2) == 1 ? Policy::Fixed : state.range(2) == 2 ? Policy::Timed : Policy::Adaptive;
  const bool fixed = policy == Policy::Fixed;
  net.set_threads(static_cast<int>(state.range(1)), policy);
  Cell goal{s.size(0) / 2, s.size(1) / 2, 0};
  net.set_target(goal, true);
  for (int i = 0; i < 5; ++i) net.step(0.01);
  for (auto _ : state) net.step(0.01);  // the dynamic (finite-h) update
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.cells()));
  state.SetLabel(s.describe() + ", " + std::to_string(net.neighbourhood().size()) + " neighbours");
  if (net.threads() > 1 && !fixed) {
    const auto& c = net.thread_chooser();
    const double steps = static_cast<double>(c.steps_with_one() + c.steps_with_all());
    state.counters["one_thread_share"] = static_cast<double>(c.steps_with_one()) / steps;
    if (policy == Policy::Adaptive) state.counters["held_share"] = static_cast<double>(c.steps_held()) / steps;
  }
}
// policy: 0 the default adaptive thread policy (one thread or all, whichever is faster lately,
// one while the computer's load leaves no second core), 1 always the threads asked for (the
// policy before session 14), 2 by the times alone (session 14's adaptive policy).
BENCHMARK_TEMPLATE(BM_NeuronUpdates, double)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0}})->ArgsProduct({{0, 1, 2}, {2}, {1, 2}})
    ->ArgNames({"lattice", "threads", "policy"})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_NeuronUpdates, float)
    ->ArgsProduct({{0, 1, 2}, {1, 2}, {0}})->ArgNames({"lattice", "threads", "policy"})->UseRealTime()->Unit(benchmark::kMicrosecond);

// Two threads against one in the same run, step by step (issue 21 target 2): two networks on
// the same lattice, one with one thread, one with two under `policy` (0 adaptive, 1 fixed, 2
// timed), stepped alternately and timed apart, so a competing process or the VM's drift meets
// both alike. speedup = one thread's time / two threads' time (target: >= 0.9 with one busy
// process beside it, >= 1.6 alone on 200x200x72).
void BM_TwoThreadsAgainstOne(benchmark::State& state) {
  const Shape s = shape_of(static_cast<int>(state.range(0)));
  ModelParams p;
  if (s.axes() == 3) p.A = 50;
  using Policy = Network<double>::ThreadPolicy;
  const Policy policy = state.range(1) == 1 ? Policy::Fixed : state.range(1) == 2 ? Policy::Timed : Policy::Adaptive;
  Network<double> one(s, p), two(s, p);
  one.set_threads(1, Policy::Fixed);
  two.set_threads(2, policy);
  const Cell goal{s.size(0) / 2, s.size(1) / 2, 0};
  for (auto* n : {&one, &two}) {
    n->set_target(goal, true);
    for (int i = 0; i < 5; ++i) n->step(0.01);
  }
  double t_one = 0, t_two = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    one.step(0.01);
    auto t1 = std::chrono::steady_clock::now();
    two.step(0.01);
    auto t2 = std::chrono::steady_clock::now();
    t_one += std::chrono::duration<double>(t1 - t0).count();
    t_two += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["speedup"] = t_one / t_two;
  const auto& c = two.thread_chooser();
  if (policy != Policy::Fixed)
    state.counters["one_thread_share"] = static_cast<double>(c.steps_with_one()) / static_cast<double>(c.steps_with_one() + c.steps_with_all());
  state.SetLabel(s.describe());
}
// This computer's own gain from a second core for latency-bound arithmetic (a chain of
// dependent divisions, as in the presolve's label-setting pass and sweeps): the chain on one
// thread, then two chains at once, the second on a thread that waits spinning (so that it stays
// on its core: a thread woken from sleep was often run on the waker's core first).
// gain = 2 × one chain's time / the pair's; 2.0 for two independent cores.
void BM_TwoCoresAgainstOne(benchmark::State& state) {
  const auto chain = [](double seed) {
    double y = seed;
    for (int i = 0; i < 2'000'000; ++i) y = (y + 1.0001) / (y * 1.0000001 + 1.3);
    return y;
  };
  std::atomic<int> go{0};  // 1: run a chain, 0: done, -1: quit
  std::atomic<double> other{0};
  std::thread partner([&] {
    for (int g; (g = go.load(std::memory_order_acquire)) >= 0;) {
      if (g == 1) {
        other.store(chain(0.25), std::memory_order_relaxed);
        go.store(0, std::memory_order_release);
      }
    }
  });
  double t_one = 0, t_pair = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(chain(0.5));
    auto t1 = std::chrono::steady_clock::now();
    go.store(1, std::memory_order_release);
    benchmark::DoNotOptimize(chain(0.5));
    while (go.load(std::memory_order_acquire) != 0) {
    }
    auto t2 = std::chrono::steady_clock::now();
    t_one += std::chrono::duration<double>(t1 - t0).count();
    t_pair += std::chrono::duration<double>(t2 - t1).count();
  }
  go.store(-1, std::memory_order_release);
  partner.join();
  benchmark::DoNotOptimize(other.load());
  state.counters["gain"] = 2 * t_one / t_pair;
}
BENCHMARK(BM_TwoCoresAgainstOne)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK(BM_TwoThreadsAgainstOne)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->ArgNames({"lattice", "policy"})->UseRealTime()->Unit(benchmark::kMicrosecond);

// The far field's cost (ModelParams::far_field, docs/numerics.md "Reach at any distance"): the
// dynamic step of BM_NeuronUpdates, the target at the centre, with it (1) and without (0), one
// thread. Where the activity stays above τ_lo (double on these lattices) it only classifies the
// cells; in float on 3-D lattices (A = 50: zero 43 cells out) it carries the far cells' logs.
template <class T>
void BM_FarField(benchmark::State& state) {
  const Shape s = shape_of(static_cast<int>(state.range(0)));
  ModelParams p;
  if (s.axes() == 3) p.A = 50;
  p.far_field = state.range(1) != 0;
  Network<T> net(s, p);
  net.set_threads(1, Network<T>::ThreadPolicy::Fixed);
  net.set_target({s.size(0) / 2, s.size(1) / 2, 0}, true);
  for (int i = 0; i < 200; ++i) net.step(0.01);  // the wave out to the lattice's edge
  for (auto _ : state) net.step(0.01);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.cells()));
  state.SetLabel(s.describe() + (p.far_field ? ", far field" : ", thesis"));
}
BENCHMARK_TEMPLATE(BM_FarField, double)->ArgsProduct({{0, 1, 2}, {0, 1}})->ArgNames({"lattice", "far"})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_FarField, float)->ArgsProduct({{0, 1, 2}, {0, 1}})->ArgNames({"lattice", "far"})->UseRealTime()->Unit(benchmark::kMicrosecond);

// The step kernel at each instruction-set level (docs/portability.md), same lattice, same run:
// level 1 = x86-64 (what the portable build's other code runs at), 3 = x86-64-v3, 4 = x86-64-v4.
template <class T>
void BM_KernelLevels(benchmark::State& state) {
  const auto level = static_cast<Isa>(state.range(1));
  if (static_cast<int>(level) > static_cast<int>(isa_supported())) {
    state.SkipWithError("this CPU does not run that level");
    return;
  }
  const Isa saved = isa_in_use();
  set_isa(level);
  const Shape s = shape_of(static_cast<int>(state.range(0)));
  ModelParams p;
  if (s.axes() == 3) p.A = 50;
  Network<T> net(s, p);
  set_isa(saved);
  net.set_target({s.size(0) / 2, s.size(1) / 2, 0}, true);
  for (int i = 0; i < 5; ++i) net.step(0.01);
  for (auto _ : state) net.step(0.01);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.cells()));
  state.SetLabel(std::string(to_string(net.isa())) + ", " + s.describe());
}
BENCHMARK_TEMPLATE(BM_KernelLevels, double)->ArgsProduct({{0, 1}, {1, 3, 4}})->ArgNames({"lattice", "isa"})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_KernelLevels, float)->ArgsProduct({{0, 1}, {1, 3, 4}})->ArgNames({"lattice", "isa"})->UseRealTime()->Unit(benchmark::kMicrosecond);

// Every model on 2-D 256x256, h = 0.01 (shunting: the box kernel; the others: the row kernel).
void BM_ModelUpdates(benchmark::State& state) {
  const Shape s = Shape::grid2d(256, 256);
  ModelParams p;
  p.model = models()[static_cast<std::size_t>(state.range(0))].model;
  Network<double> net(s, p);
  net.set_target({128, 128, 0}, true);
  for (int i = 0; i < 5; ++i) net.step(0.01);
  for (auto _ : state) net.step(0.01);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(s.cells()));
  state.SetLabel(std::string(to_string(p.model)) + ", 256x256, 8 neighbours, double");
}
BENCHMARK(BM_ModelUpdates)->DenseRange(0, 8)->ArgName("model")->UseRealTime()->Unit(benchmark::kMicrosecond);

const binn::tools::GridMap& boston() {
  static const auto m = binn::tools::load_map(std::string(BINN_DATA_DIR) + "/Boston_2_256.map");
  return m;
}

// The longest row of Boston_2_256.map.scen: (254,4) -> (74,247), optimal 343.33.
void BM_BostonPlan(benchmark::State& state) {
  const auto& m = boston();
  PlanOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.thread_policy = state.range(1) ? binn::lattice::NetworkThreadPolicy::Timed : binn::lattice::NetworkThreadPolicy::Adaptive;
  int iterations = 0;
  for (auto _ : state) {
    const auto r = plan(Shape::grid2d(m.width, m.height), m.blocked, {254, 4, 0}, {74, 247, 0}, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.length);
  }
  state.counters["settle_iterations"] = iterations;
}
// timed: 1 the thread policy by the times alone (session 14's), 0 the default.
BENCHMARK(BM_BostonPlan)->Args({1, 0})->Args({2, 0})->Args({2, 1})->ArgNames({"threads", "timed"})->UseRealTime()->Unit(benchmark::kMillisecond);

// The same for Boston_2_256's plan (settle and path): one thread, then two under `policy`,
// alternately; speedup as above (target >= 1.6 alone, >= 0.9 beside a busy process). presolve:
// 1 the default plan (the presolve, on two threads where a core is free, then Jacobi), 0 the
// thesis' Jacobi from rest.
void BM_BostonPlanTwoThreadsAgainstOne(benchmark::State& state) {
  const auto& m = boston();
  using Policy = binn::lattice::NetworkThreadPolicy;
  PlanOptions one, two;
  one.presolve = two.presolve = state.range(1) != 0;
  two.threads = 2;
  two.thread_policy = state.range(0) == 1 ? Policy::Fixed : state.range(0) == 2 ? Policy::Timed : Policy::Adaptive;
  double t_one = 0, t_two = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(Shape::grid2d(m.width, m.height), m.blocked, {254, 4, 0}, {74, 247, 0}, one).length);
    auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(plan(Shape::grid2d(m.width, m.height), m.blocked, {254, 4, 0}, {74, 247, 0}, two).length);
    auto t2 = std::chrono::steady_clock::now();
    t_one += std::chrono::duration<double>(t1 - t0).count();
    t_two += std::chrono::duration<double>(t2 - t1).count();
  }
  state.counters["speedup"] = t_one / t_two;
}
BENCHMARK(BM_BostonPlanTwoThreadsAgainstOne)->ArgsProduct({{0, 1, 2}, {1, 0}})->ArgNames({"policy", "presolve"})->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_BostonDijkstra(benchmark::State& state) {
  const auto& m = boston();
  for (auto _ : state) {
    const auto r = dijkstra(Shape::grid2d(m.width, m.height), m.blocked, {254, 4, 0}, {74, 247, 0});
    benchmark::DoNotOptimize(r.length);
  }
}
BENCHMARK(BM_BostonDijkstra)->Unit(benchmark::kMillisecond);

// C-space update (issue 4 target: <= 1 ms on one core): 90x90x24 lattice, a 3 x 1.5
// rectangular footprint, 10 moving 2 x 1 rectangles and 3 peers (footprints at their poses),
// every one of the 13 moved a little each update; plus the report of the changed cells.
void BM_CSpaceUpdate(benchmark::State& state) {
  const Shape s({Axis{90, 1.0, false}, Axis{90, 1.0, false}, Axis{24, 0.2618, true}});
  const Polygon body = rectangle(-1.5, -0.75, 1.5, 0.75);
  CSpace cs(s, body);
  for (int i = 0; i < 20; ++i) cs.add(rectangle(4.0 * i, 0, 4.0 * i + 1, 30));  // static walls
  std::vector<int> ids;
  auto moving = [](int i, double t) {
    const double x = 10 + 7 * i + 5 * std::sin(t + i), y = 45 + 30 * std::cos(0.7 * t + i);
    return rectangle(x, y, x + 2, y + 1);
  };
  auto peer = [&](int i, double t) { return placed(body, 20 + 20 * i + 3 * std::cos(t), 70 + 3 * std::sin(t), t + i); };
  for (int i = 0; i < 10; ++i) ids.push_back(cs.add(moving(i, 0)));
  for (int i = 0; i < 3; ++i) ids.push_back(cs.add(peer(i, 0)));
  double t = 0;
  std::size_t changed = 0;
  for (auto _ : state) {
    t += 0.05;
    for (int i = 0; i < 10; ++i) cs.move(ids[i], moving(i, t));
    for (int i = 0; i < 3; ++i) cs.move(ids[10 + i], peer(i, t));
    changed += cs.take_changes().size();
  }
  state.counters["changed_per_update"] = static_cast<double>(changed) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CSpaceUpdate)->Unit(benchmark::kMicrosecond);

// One robot's scene for the planner-cycle benchmarks: an n x n x 24 lattice, a 2 x 0.8
// footprint, 3 peers and 10 moving obstacles moved each tick (0.05 s), the changed
// configurations applied, the network integrated over the tick in `substeps` equal steps by
// `threads` threads, the next move.
struct CycleScene {
  Shape s;
  Polygon body = rectangle(-1.0, -0.4, 1.0, 0.4);
  CSpace cs;
  DynamicPlanner planner;
  Cell goal;
  std::vector<int> ids;
  double t = 0;
  int substeps;
  static ModelParams params() {
    ModelParams p;
    p.A = 50;  // sub-critical with 26 neighbours
    return p;
  }
  CycleScene(int n, int substeps_, int threads)
      : s({Axis{n, 1.0, false}, Axis{n, 1.0, false}, Axis{24, 0.2618, true}}), cs(s, body),
        planner(s, params(), NeighbourhoodSpec{}, threads), goal{n - 10, n - 10, 0}, substeps(substeps_) {
    planner.set_blocked(cs.blocked());
    planner.set_targets(std::span<const Cell>(&goal, 1));
    for (int i = 0; i < 10; ++i) ids.push_back(cs.add(moving(i, 0)));
    for (int i = 0; i < 3; ++i) ids.push_back(cs.add(peer(i, 0)));
  }
  Polygon moving(int i, double at) const {
    const double k = s.size(0) / 60.0;  // the 60 x 60 layout, stretched
    const double x = k * (5 + 5 * i + 3 * std::sin(at + i)), y = k * (30 + 20 * std::cos(0.5 * at + i));
    return rectangle(x, y, x + 1.5, y + 1);
  }
  Polygon peer(int i, double at) const {
    const double k = s.size(0) / 60.0;
    return placed(body, k * (15 + 15 * i) + 2 * std::cos(at), k * 10 + 2 * std::sin(at), at + i);
  }
  // Moves the obstacles and peers one tick on (the scene's part, not the planner's).
  void advance() {
    t += 0.05;
    for (int i = 0; i < 10; ++i) cs.move(ids[static_cast<std::size_t>(i)], moving(i, t));
    for (int i = 0; i < 3; ++i) cs.move(ids[static_cast<std::size_t>(10 + i)], peer(i, t));
  }
  // The planner's cycle for the tick (every robot's: DynamicPlanner::cycle): changes applied,
  // the tick integrated, the next move.
  Move cycle() {
    planner.apply_changes(cs.take_changes(), cs.blocked());
    return planner.cycle(0.05, 0.05 / substeps, Cell{10, 10, 0}).move;
  }
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A static settle on 90 x 90 x 24 (A = 50, 26 neighbours) against Dijkstra on the same
// lattice and move graph (issue 21 target 1, 3-D): the planner scene's C-space occupancy at
// its start, from (10, 10, 0) to the goal; plan() (settle and path, one thread) and
// dijkstra() side by side in each iteration. ratio = p50 plan / p50 Dijkstra.
void BM_Settle3DAgainstDijkstra(benchmark::State& state) {
  CycleScene sc(90, 5, 1);
  sc.planner.apply_changes(sc.cs.take_changes(), sc.cs.blocked());
  PlanOptions o;
  o.model = CycleScene::params();
  const Cell start{10, 10, 0};
  std::vector<double> plan_ms, dijkstra_ms;
  int iterations = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    const auto r = plan(sc.s, sc.planner.blocked(), start, sc.goal, o);
    plan_ms.push_back(ms_since(t0));
    iterations = r.iterations;
    t0 = std::chrono::steady_clock::now();
    const auto d = dijkstra(sc.s, sc.planner.blocked(), start, sc.goal);
    dijkstra_ms.push_back(ms_since(t0));
    benchmark::DoNotOptimize(d.length);
  }
  const double p = binn::lattice::percentile(plan_ms, 0.5), d = binn::lattice::percentile(dijkstra_ms, 0.5);
  state.counters["plan_p50_ms"] = p;
  state.counters["dijkstra_p50_ms"] = d;
  state.counters["ratio"] = p / d;
  state.counters["settle_iterations"] = iterations;
}
BENCHMARK(BM_Settle3DAgainstDijkstra)->Iterations(5)->Unit(benchmark::kMillisecond);

// Issue 21 target 1 on Boston_2_256's longest row: plan() with the presolve (`presolve:1`, the
// default) or Jacobi from rest (`presolve:0`, the thesis' settle), and dijkstra() on the same map
// and move graph, side by side in each iteration, one thread. plan_ratio = p50 plan / p50
// Dijkstra (the whole query: settle, path, clearance); settle_ratio = p50 of the plan's
// settle_ms (the network built, the presolve, the confirming Jacobi steps) / p50 Dijkstra.
void BM_BostonSettleAgainstDijkstra(benchmark::State& state) {
  const auto& m = boston();
  const Shape s = Shape::grid2d(m.width, m.height);
  PlanOptions o;
  o.presolve = state.range(0) != 0;
  std::vector<double> plan_ms, settle_ms, dijkstra_ms;
  PlanResult last;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    last = plan(s, m.blocked, {254, 4, 0}, {74, 247, 0}, o);
    plan_ms.push_back(ms_since(t0));
    settle_ms.push_back(last.settle_ms);
    t0 = std::chrono::steady_clock::now();
    const auto d = dijkstra(s, m.blocked, {254, 4, 0}, {74, 247, 0});
    dijkstra_ms.push_back(ms_since(t0));
    benchmark::DoNotOptimize(d.length);
  }
  const double p = binn::lattice::percentile(plan_ms, 0.5), st = binn::lattice::percentile(settle_ms, 0.5);
  const double d = binn::lattice::percentile(dijkstra_ms, 0.5);
  state.counters["plan_p50_ms"] = p;
  state.counters["settle_p50_ms"] = st;
  state.counters["dijkstra_p50_ms"] = d;
  state.counters["plan_ratio"] = p / d;
  state.counters["settle_ratio"] = st / d;
  state.counters["presolve_sweeps"] = last.presolve_sweeps;
  state.counters["settle_iterations"] = last.iterations;
}
BENCHMARK(BM_BostonSettleAgainstDijkstra)->Arg(1)->Arg(0)->ArgName("presolve")->Iterations(30)->Unit(benchmark::kMillisecond);

// One robot's planner cycle per tick (issue 5 target: <= 1 ms p99) on 60 x 60 x 24, the
// scene's moves included.
void BM_PlannerCycle(benchmark::State& state) {
  CycleScene sc(60, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sc.advance();
    benchmark::DoNotOptimize(sc.cycle());
    ms.push_back(ms_since(t0));
  }
  state.counters["p50_ms"] = binn::lattice::percentile(ms, 0.5);
  state.counters["p99_ms"] = binn::lattice::percentile(ms, 0.99);
}
// One robot's tick at dt 0.05: /5/1 as binn-robot by default (time.step 0.01: five sub-steps,
// one thread), /1/1 with time.step 0.05 (one step per tick, as the engine's scene driver),
// /5/2 with binn-robot --threads 2 (a robot's own two-core computer).
BENCHMARK(BM_PlannerCycle)->Args({1, 1})->Args({5, 1})->Args({5, 2})->Unit(benchmark::kMicrosecond);

// Issue 21 target 3: the per-tick cycle (5 sub-steps, one thread) against one full replan
// from scratch (the repo's Dijkstra, bench/BM_BostonDijkstra's, over the same 26-neighbour move
// graph and the same C-space occupancy) on 90 x 90 x 24 with the same changing obstacles, side
// by side in each iteration. ratio = p50 cycle / p50 replan (target <= 1/20 = 0.05).
void BM_CycleAgainstReplan(benchmark::State& state) {
  CycleScene sc(90, 5, 1);
  const Cell robot{10, 10, 0};
  std::vector<double> cycle_ms, replan_ms;
  double length = 0;
  for (auto _ : state) {
    sc.advance();
    auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sc.cycle());
    cycle_ms.push_back(ms_since(t0));
    t0 = std::chrono::steady_clock::now();
    const auto r = dijkstra(sc.s, sc.planner.blocked(), robot, sc.goal);
    replan_ms.push_back(ms_since(t0));
    length = r.length;
  }
  const double c = binn::lattice::percentile(cycle_ms, 0.5), r = binn::lattice::percentile(replan_ms, 0.5);
  state.counters["cycle_p50_ms"] = c;
  state.counters["cycle_p99_ms"] = binn::lattice::percentile(cycle_ms, 0.99);
  state.counters["replan_p50_ms"] = r;
  state.counters["ratio"] = c / r;
  state.counters["replan_length"] = length;
}
BENCHMARK(BM_CycleAgainstReplan)->Iterations(30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
