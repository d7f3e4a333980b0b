#include "binn/lattice/network.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>

#include "binn/lattice/error.hpp"
#include "binn/lattice/rkf45.hpp"
#include "test_maps.hpp"

namespace binn::lattice {
namespace {

const Shape kCube({Axis{9, 1.0, false}, Axis{7, 1.0, false}, Axis{8, 0.785, true}});

ModelParams cube_params() {
  ModelParams p;
  p.A = 50;  // sub-critical with 26 neighbours
  return p;
}

std::vector<std::uint8_t> random_occupancy(const Shape& s, double density, unsigned seed) {
  return test::random_occupancy(s.cells(), density, seed);
}

std::vector<double> random_activity(const Shape& s, const ModelParams& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-p.D, p.B);
  std::vector<double> xi(s.cells());
  for (auto& v : xi) v = u(rng);
  return xi;
}

// The fast padded kernel and the naive cell-by-cell eq. (2.7) agree: at the fixed point of
// the steady-state iteration the naive right-hand side vanishes (corner masks, periodic θ).
template <class Net>
double max_abs_derivative_at_fixed_point(Net& net) {
  for (int i = 0; i < 3000; ++i) net.step(kSteadyStep);
  const auto xi = net.activity();
  std::vector<double> f(xi.size());
  net.derivative(xi, f);
  double m = 0.0;
  for (double v : f) m = std::max(m, std::abs(v));
  return m;
}

TEST(Network, FastKernelMatchesNaiveEquationIn3DPeriodic) {
  Network<double> net(kCube, cube_params());
  net.set_obstacles(random_occupancy(kCube, 0.2, 7));
  net.set_obstacle({4, 3, 0}, false);
  net.set_target({4, 3, 0}, true);  // on θ = 0, so activity wraps to θ = 7
  EXPECT_LT(max_abs_derivative_at_fixed_point(net), 1e-9);
  EXPECT_GT(net.activity({4, 3, 7}), 0.0);
}

TEST(Network, FastKernelMatchesNaiveEquationIn2DWithCornerMasks) {
  const Shape s = Shape::grid2d(23, 17);
  for (bool cut : {false, true}) {
    NeighbourhoodSpec spec;
    spec.corner_cutting = cut;
    Network<double> net(s, ModelParams{}, spec);
    net.set_obstacles(random_occupancy(s, 0.3, 11));
    net.set_obstacle({3, 3, 0}, false);
    net.set_target({3, 3, 0}, true);
    EXPECT_LT(max_abs_derivative_at_fixed_point(net), 1e-9) << "corner_cutting " << cut;
  }
}

TEST(Network, SmallStepFollowsTheNaiveDerivative) {
  const Shape s = Shape::grid2d(12, 9);
  Network<double> net(s, ModelParams{});
  net.set_obstacles(random_occupancy(s, 0.2, 3));
  net.set_target({5, 5, 0}, true);
  const auto xi0 = random_activity(s, net.params(), 5);
  net.set_activity(xi0);
  std::vector<double> f(xi0.size());
  net.derivative(xi0, f);
  const double h = 1e-9;
  net.step(h);
  const auto xi1 = net.activity();
  for (std::size_t i = 0; i < xi0.size(); ++i)
    EXPECT_NEAR((xi1[i] - xi0[i]) / h, f[i], 1e-4 * (1.0 + std::abs(f[i]))) << "cell " << i;
}

// One finite step of the 3-D kernel, cell by cell, against the linearly-implicit update
// built from the naive right-hand side: f_i = (B − ξ_i)(I⁺ + e_i) − (D + ξ_i) I⁻ − A ξ_i gives
// the lateral sum e_i of the old activity, and the step must be
// (ξ_i + h b_i)/(1 + h a_i) with a_i = A + I⁺ + e_i + I⁻, b_i = B (I⁺ + e_i) − D I⁻.
// A kernel that read an already-updated neighbour (the in-place 3-D kernel's planes, the
// thread boundaries, the masked cells' sums, the periodic θ ghosts) fails here, although it
// would reach the same fixed point.
TEST(Network, OneFiniteStepIsAJacobiStepOfTheNaiveEquationIn3D) {
  const Shape s({Axis{13, 1.0, false}, Axis{11, 1.0, false}, Axis{7, 0.9, true}});
  const ModelParams p = cube_params();
  const auto blocked = random_occupancy(s, 0.15, 31);
  const Cell target{6, 5, 0};
  const Indexer ix(s);
  for (int threads : {1, 2, 3}) {
    Network<double> net(s, p);
    net.set_threads(threads);
    net.set_obstacles(blocked);
    net.set_obstacle(target, false);
    net.set_target(target, true);
    const auto xi0 = random_activity(s, p, 41);
    net.set_activity(xi0);
    std::vector<double> f(xi0.size());
    net.derivative(xi0, f);
    const double h = 0.05;
    net.step(h);
    const auto xi1 = net.activity();
    for (std::size_t i = 0; i < xi0.size(); ++i) {
      const Cell c = ix.cell(static_cast<std::int64_t>(i));
      const bool is_target = c == target, is_blocked = !is_target && blocked[i];
      const double ip = is_target ? p.E : 0.0, im = is_blocked ? p.E : 0.0, x = xi0[i];
      const double e = (f[i] + p.A * x + (p.D + x) * im) / (p.B - x) - ip;
      const double a = p.A + ip + e + im, b = p.B * (ip + e) - p.D * im;
      ASSERT_NEAR(xi1[i], (x + h * b) / (1.0 + h * a), 1e-11) << "threads " << threads << " cell " << i;
    }
  }
}

// Obstacles changed cell by cell between steps (the masks updated incrementally: an OR next
// to a newly blocked cell, a recomputation next to a freed one) give bit for bit the step of a
// network given the final occupancy whole. Cells flipped twice, cells on the non-periodic
// faces, two periodic axes (one of the shortest length, 3) and the 2-D kernel included.
TEST(Network, IncrementalObstacleChangesMatchAWholeOccupancy) {
  const std::vector<Shape> shapes = {Shape({Axis{13, 1.0, false}, Axis{11, 1.0, false}, Axis{7, 0.9, true}}),
                                     Shape({Axis{6, 1.0, false}, Axis{5, 1.0, true}, Axis{3, 0.9, true}}),
                                     Shape::grid2d(23, 17)};
  for (const auto& s : shapes) {
    const ModelParams p = s.axes() == 3 ? cube_params() : ModelParams{};
    const Indexer ix(s);
    auto occ = random_occupancy(s, 0.2, 17);
    Network<double> inc(s, p);
    inc.set_obstacles(occ);
    inc.set_activity(random_activity(s, p, 43));
    inc.step(0.01);  // masks built from the whole occupancy
    std::mt19937 rng(5);
    std::uniform_int_distribution<std::size_t> cell(0, occ.size() - 1);
    for (int round = 0; round < 4; ++round) {
      for (int k = 0; k < static_cast<int>(occ.size() / 6); ++k) {
        const std::size_t i = cell(rng);
        occ[i] = occ[i] ? 0 : 1;
        inc.set_obstacle(ix.cell(static_cast<std::int64_t>(i)), occ[i] != 0);
      }
      const auto xi = inc.activity();
      Network<double> whole(s, p);
      whole.set_obstacles(occ);
      whole.set_activity(xi);
      inc.step(0.01);
      whole.step(0.01);
      ASSERT_EQ(inc.activity(), whole.activity()) << s.axes() << "-D lattice, round " << round;
    }
  }
}

TEST(Network, ActivityStaysInBoundsForAnyStep) {
  for (double h : {1e-4, 0.05, 1.0, 1e3, 1e9, kSteadyStep}) {
    Network<double> net(kCube, cube_params());
    net.set_obstacles(random_occupancy(kCube, 0.25, 17));
    net.set_target({1, 1, 1}, true);
    net.set_target({7, 5, 4}, true);
    net.set_activity(random_activity(kCube, net.params(), 19));
    double lo = 0.0, hi = 0.0;
    for (int i = 0; i < 40; ++i) {
      net.step(h);
      const auto xi = net.activity();
      lo = std::min(lo, *std::min_element(xi.begin(), xi.end()));
      hi = std::max(hi, *std::max_element(xi.begin(), xi.end()));
    }
    EXPECT_GE(lo, -1.0 - 1e-12) << "h = " << h;  // −D, within rounding
    EXPECT_LE(hi, 1.0 + 1e-12) << "h = " << h;   // B
    // The inputs really drive it: a target's equilibrium is ≥ B·E/(A+E) = 2/3, an obstacle's ≤ −2/3.
    EXPECT_GT(hi, 0.66) << "h = " << h;
    EXPECT_LT(lo, -0.66) << "h = " << h;
  }
}

// Default integrator vs the thesis' RKF45 on the U-trap from rest. Measured: max |Δξ| is
// 2.2e-3 at h = 1e-3 and shrinks ~linearly with h (first-order method).
TEST(Network, DefaultIntegratorAgreesWithRkf45) {
  const auto g = test::u_trap();
  const Shape s = Shape::grid2d(g.w, g.h);
  ModelParams p;  // A = 10, B = D = 1, μ = 1, E = 100 (fig. 2.1)
  double previous = 1.0;
  for (double h : {4e-3, 1e-3, 2.5e-4}) {
    Network<double> net(s, p);
    net.set_obstacles(g.blocked);
    net.set_target({15, 27, 0}, true);
    std::vector<double> y = net.activity();
    const double T = 0.4;
    rkf45([&](std::span<const double> a, std::span<double> d) { net.derivative(a, d); }, y, 0.0, T);
    const int n = static_cast<int>(std::lround(T / h));
    for (int i = 0; i < n; ++i) net.step(h);
    const auto xi = net.activity();
    double err = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) err = std::max(err, std::abs(xi[i] - y[i]));
    EXPECT_LT(err, 3.0 * h) << "h = " << h;
    EXPECT_LT(err, previous) << "h = " << h;  // converges as h shrinks
    previous = err;
  }
}

TEST(Network, NextMoveTakesHighestLegalNeighbourAndBreaksTiesInOrder) {
  const Shape s = Shape::grid2d(5, 5);
  Network<double> net(s, ModelParams{});
  std::vector<double> xi(25, 0.5);
  xi[2 * 5 + 2] = 0.1;  // centre lower than every neighbour, all neighbours tie
  net.set_activity(xi);
  Move m = net.next_move({2, 2, 0});
  EXPECT_EQ(m.to, (Cell{2, 1, 0}));  // first offset in order: up
  xi[3 * 5 + 3] = 0.9;               // diagonal down-right is best
  net.set_activity(xi);
  EXPECT_EQ(net.next_move({2, 2, 0}).to, (Cell{3, 3, 0}));
  net.set_obstacle({3, 2, 0}, true);  // block a side cell: no corner cutting
  EXPECT_EQ(net.next_move({2, 2, 0}).to, (Cell{2, 1, 0}));
  xi[2 * 5 + 2] = 0.95;  // centre above every neighbour: stay
  net.set_activity(xi);
  EXPECT_TRUE(net.next_move({2, 2, 0}).stay());
}

TEST(Network, NextMoveWrapsAroundThePeriodicAxis) {
  Network<double> net(kCube, cube_params());
  net.set_target({4, 3, 7}, true);
  for (int i = 0; i < 200; ++i) net.step(kSteadyStep);
  const Move m = net.next_move({4, 3, 0});
  EXPECT_EQ(m.to, (Cell{4, 3, 7}));  // one step back across 0 = 360°
}

TEST(Network, FloatAndDoubleAgreeNearTheTarget) {
  const auto g = test::u_trap();
  const Shape s = Shape::grid2d(g.w, g.h);
  Network<float> nf(s, ModelParams{});
  Network<double> nd(s, ModelParams{});
  nf.set_obstacles(g.blocked);
  nd.set_obstacles(g.blocked);
  nf.set_target({15, 27, 0}, true);
  nd.set_target({15, 27, 0}, true);
  for (int i = 0; i < 300; ++i) { nf.step(kSteadyStep); nd.step(kSteadyStep); }
  for (int x = 10; x < 20; ++x) EXPECT_NEAR(nf.activity({x, 25, 0}), nd.activity({x, 25, 0}), 1e-5 * nd.activity({x, 25, 0}));
}

// Any thread count and any thread policy give the same landscape bit for bit: the timed
// policy, which switches between one thread and all (here at least twice each: it starts by
// timing two steps of each), too, and the adaptive one (which the load may hold to one thread:
// ctest -j2 runs another test beside this one).
TEST(Network, ThreadsGiveBitIdenticalLandscapes) {
  const Shape s({Axis{40, 1.0, false}, Axis{30, 1.0, false}, Axis{12, 0.52, true}});
  std::vector<std::vector<double>> out;
  using Policy = Network<double>::ThreadPolicy;
  for (const auto& [t, policy] : {std::pair{1, Policy::Fixed}, std::pair{2, Policy::Fixed}, std::pair{2, Policy::Timed},
                                 std::pair{2, Policy::Adaptive}}) {
    Network<double> net(s, cube_params());
    net.set_threads(t, policy);
    net.set_obstacles(random_occupancy(s, 0.1, 23));
    net.set_target({20, 15, 6}, true);
    for (int i = 0; i < 50; ++i) net.step(0.05);
    out.push_back(net.activity());
    if (policy == Policy::Timed) {
      EXPECT_GE(net.thread_chooser().steps_with_one(), 2u);
      EXPECT_GE(net.thread_chooser().steps_with_all(), 2u);
    }
  }
  EXPECT_EQ(out[0], out[1]);
  EXPECT_EQ(out[0], out[2]);
  EXPECT_EQ(out[0], out[3]);
}

// The adaptive policy on made-up step times (issue 21, "threads never hurt"): it runs the
// faster choice, retries the other rarely when that one is far slower, and switches within
// its first retry interval when the running choice becomes slow.
TEST(ThreadChooser, RunsTheFasterChoiceAndNoticesAChange) {
  auto run = [](ThreadChooser& c, int steps, double one, double all) {
    double total = 0;
    for (int i = 0; i < steps; ++i) {
      const double t = c.next() == 1 ? one : all;
      c.took(t);
      total += t;
    }
    return total;
  };
  {  // two threads stalled by another process: 4 ms a step against 0.05 ms
    ThreadChooser c(2);
    const double total = run(c, 20000, 0.05e-3, 4e-3);
    EXPECT_LE(c.steps_with_all(), 2u + 10u) << "retries back off";
    EXPECT_LE(total, 20000 * 0.05e-3 / 0.9) << "at least 0.9 x the speed of one thread";
  }
  {  // alone, two threads faster
    ThreadChooser c(2);
    run(c, 10000, 0.05e-3, 0.03e-3);
    EXPECT_GE(c.steps_with_all(), 9900u);
  }
  {  // two threads faster, then another process starts
    ThreadChooser c(2);
    run(c, 5000, 0.05e-3, 0.03e-3);
    const auto before = c.steps_with_all();
    run(c, 5000, 0.05e-3, 4e-3);
    EXPECT_LE(c.steps_with_all() - before, ThreadChooser::kFirstProbe + 12) << "switched to one thread soon";
  }
  {  // alone, two threads faster — but their first step after one thread's is slower (the
     // other thread wakes up): a retry of several steps sees it
    ThreadChooser c(2);
    int previous = 1;
    for (int i = 0; i < 10000; ++i) {
      const int n = c.next();
      c.took(n == 1 ? 0.05e-3 : previous == 1 ? 0.08e-3 : 0.03e-3);
      previous = n;
    }
    EXPECT_GE(c.steps_with_all(), 9800u);
  }
  {  // alone, two threads faster — but their very first step starts the team and faults their
     // scratch in (20 x slower): the seed is each choice's faster step, so the threads run from
     // the fifth step on, not after a first retry 64 steps later
    ThreadChooser c(2);
    bool first = true;
    for (int i = 0; i < 100; ++i) {
      const int n = c.next();
      c.took(n == 1 ? 0.05e-3 : first ? 0.6e-3 : 0.03e-3);
      if (n > 1) first = false;
    }
    EXPECT_GE(c.steps_with_all(), 90u) << "of the first 100 steps";
  }
  ThreadChooser one(1);
  EXPECT_EQ(one.next(), 1);
}

// The load (issue 21, "threads never hurt"): while the other runnable threads leave no core
// free for a second thread, one thread runs and no retry of two is made, whatever the times;
// once a core comes free two threads run again at once (they were faster before).
TEST(ThreadChooser, IsHeldToOneThreadWhileTheOtherCoresAreBusy) {
  auto run = [](ThreadChooser& c, int steps, double one, double all, int others, int cores) {
    for (int i = 0; i < steps; ++i) {
      if (i % 20 == 0) c.load(others, cores);  // a sample about every millisecond
      c.took(c.next() == 1 ? one : all);
    }
  };
  ThreadChooser c(2);
  run(c, 2000, 0.05e-3, 0.03e-3, 0, 2);  // alone: two threads faster
  EXPECT_GE(c.steps_with_all(), 1970u) << "five retries of one thread, four steps each";
  EXPECT_EQ(c.steps_held(), 0u);
  const auto all = c.steps_with_all();
  c.load(1, 2);
  c.load(2, 2);
  c.load(1, 2);
  c.load(3, 2);  // one busy process (and transient ones): the fewest of four samples is 1
  run(c, 20000, 0.05e-3, 4e-3, 1, 2);
  EXPECT_EQ(c.steps_with_all(), all) << "no retry while held";
  EXPECT_EQ(c.steps_held(), 20000u);
  c.load(0, 2);  // one quiet sample lifts the hold
  EXPECT_EQ(c.allowed(), 2);
  run(c, 100, 0.05e-3, 0.03e-3, 0, 2);
  EXPECT_GE(c.steps_with_all(), all + 96);
  // Four threads on eight cores with five busy: three run; one busy sample among quiet ones
  // holds nothing.
  ThreadChooser four(4);
  four.load(5, 8);
  EXPECT_EQ(four.allowed(), 3);
  four.load(0, 8);
  four.load(7, 8);
  EXPECT_EQ(four.allowed(), 4);
  ThreadChooser held(2);
  held.load(1, 2);
  run(held, 100, 0.05e-3, 0.03e-3, 1, 2);
  EXPECT_EQ(held.steps_with_all(), 0u) << "held from the first step: not even the seeding runs two";
  // Samples that say nothing (no /proc/loadavg) change nothing.
  ThreadChooser blind(2);
  blind.load(-1, 2);
  EXPECT_EQ(blind.allowed(), 2);
}

TEST(ThreadChooser, ReadsTheBusyTimeOfProcStat) {
  EXPECT_EQ(parse_proc_stat_busy("cpu  5144318 47392 513089 2623521 6791 0 73663 57563 0 0"),
            5144318 + 47392 + 513089 + 0 + 73663 + 57563);
  EXPECT_EQ(parse_proc_stat_busy("cpu  1 2 3 4 5 6 7 8"), 1 + 2 + 3 + 6 + 7 + 8);
  EXPECT_EQ(parse_proc_stat_busy("cpu0 1 2 3 4 5 6 7 8"), -1) << "one CPU's line, not the total";
  EXPECT_EQ(parse_proc_stat_busy("cpu  1 2 3 4 5 6 7"), -1) << "no steal field";
  EXPECT_EQ(parse_proc_stat_busy("cpu  1 2 x 4 5 6 7 8"), -1);
  EXPECT_EQ(parse_proc_stat_busy("cpu  1 2 -3 4 5 6 7 8"), -1);
  EXPECT_EQ(parse_proc_stat_busy(""), -1);
  // This computer: unknown until a window has passed, then a count of cores (−1 only where
  // /proc/stat does not describe this process's cores).
  const bool whole = usable_cores() == static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) && std::ifstream("/proc/stat");
  busy_other_cores();
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(60)) {
  }  // busy here: this process's own time is not counted as the others'
  const int busy = busy_other_cores();
  if (whole) {
    EXPECT_GE(busy, 0);
    EXPECT_LE(busy, usable_cores());
  } else {
    EXPECT_EQ(busy, -1);
  }
}

TEST(Network, RejectsBadArguments) {
  Network<double> net(Shape::grid2d(4, 4), ModelParams{});
  EXPECT_THROW(net.step(0.0), ParameterError);
  EXPECT_THROW(net.step(-1.0), ParameterError);
  EXPECT_THROW(net.set_threads(0), ParameterError);
  EXPECT_THROW(net.set_target({4, 0, 0}, true), ParameterError);
  EXPECT_THROW(net.set_obstacles(std::vector<std::uint8_t>(15, 0)), ParameterError);
}

// Settling a 2-D lattice updates only the columns next to the last step's changes (issue 21
// target 1): the landscape is the full Jacobi step's bit for bit after every step, with one
// thread and two, and far fewer neurons are updated. Then, once nothing changes any more (no
// neuron updated at all), an obstacle and a second target: both are seen at once. The
// untracked reference is the same step without a change count.
TEST(Network, SettlingUpdatesOnlyNextToChangesAndGivesTheSameLandscapeBitForBit) {
  const Shape s = Shape::grid2d(120, 90);
  for (const int threads : {1, 2}) {
    Network<double> tracked(s, ModelParams{}), full(s, ModelParams{});
    tracked.set_threads(threads, Network<double>::ThreadPolicy::Fixed);
    for (auto* n : {&tracked, &full}) {
      n->set_obstacles(random_occupancy(s, 0.2, 41));
      n->set_obstacle({60, 45, 0}, false);
      n->set_target({60, 45, 0}, true);
    }
    int steps = 0, settled_at = 0;
    auto step = [&] {
      ++steps;
      const std::size_t changing = tracked.step(kSteadyStep, 1e-6);
      full.step(kSteadyStep);
      EXPECT_EQ(tracked.activity(), full.activity()) << "step " << steps << ", " << threads << " thread(s)";
      return changing;
    };
    while (step() > 0 && steps < 2000) {
    }
    settled_at = steps;
    EXPECT_GT(settled_at, 100);
    EXPECT_LT(settled_at, 2000);
    const double all = static_cast<double>(steps) * static_cast<double>(s.cells());
    EXPECT_EQ(static_cast<double>(full.neuron_updates()), all);
    EXPECT_LT(static_cast<double>(tracked.neuron_updates()), 0.85 * all) << "only next to the changes (measured: 0.73)";
    for (std::uint64_t before = 0; before != tracked.neuron_updates() && steps < 6000;) {
      before = tracked.neuron_updates();
      step();
    }
    ASSERT_LT(steps, 6000) << "every neuron at its fixed point bit for bit";
    for (auto* n : {&tracked, &full}) {
      n->set_obstacle({30, 20, 0}, true);
      n->set_obstacle({100, 70, 0}, false);
      n->set_target({100, 70, 0}, true);
    }
    EXPECT_GT(step(), 0u) << "the new inputs are seen at the first step";
    while (step() > 0 && steps < 8000) {
    }
    if (HasFailure()) return;
  }
}

}  // namespace
}  // namespace binn::lattice
