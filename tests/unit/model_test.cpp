#include "binn/lattice/model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "binn/lattice/error.hpp"
#include "binn/lattice/network.hpp"
#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/lattice/statistics.hpp"
#include "test_maps.hpp"

namespace binn::lattice {
namespace {

const Shape kCube({Axis{10, 1.0, false}, Axis{10, 1.0, false}, Axis{24, 0.2618, true}});

TEST(Shunting, ThesisChapter2ParametersAreSubcriticalIn2D) {
  const Network<double> net(Shape::grid2d(10, 10), ModelParams{});
  EXPECT_NEAR(net.gain(), 0.6828, 1e-4);
}

TEST(Shunting, ThesisChapter4ParametersAreRefusedAsSupercritical) {
  ModelParams p;  // A = 10, μ = 1 with 26 neighbours: g ≈ 1.91
  try {
    Network<double> net(kCube, p);
    FAIL() << "super-critical gain accepted";
  } catch (const ParameterError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gain"), std::string::npos) << m;
    EXPECT_NE(m.find("1.91"), std::string::npos) << m;
    EXPECT_NE(m.find("26 neighbours"), std::string::npos) << m;
  }
  p.A = 50;  // the thesis' fig. 4.5 value is sub-critical
  EXPECT_NO_THROW(Network<double>(kCube, p));
  p.A = 10;
  p.allow_supercritical = true;
  EXPECT_NO_THROW(Network<double>(kCube, p));
}

TEST(Shunting, GainExactlyOneIsRefused) {
  ModelParams p;
  p.A = 4.0 + 4.0 / std::sqrt(2.0);
  EXPECT_THROW(Network<double>(Shape::grid2d(5, 5), p), ParameterError);
}

TEST(Shunting, ValidationNamesEachField) {
  const char* names[] = {"model.A = -1", "model.B = 0", "model.D = nan", "model.E = -5",
                         "model.mu = 0"};
  for (int i = 0; i < 5; ++i) {
    ModelParams p;
    if (i == 0) p.A = -1;
    if (i == 1) p.B = 0;
    if (i == 2) p.D = std::nan("");
    if (i == 3) p.E = -5;
    if (i == 4) p.mu = 0;
    try {
      p.validate();
      ADD_FAILURE() << names[i] << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(names[i], 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace binn::lattice

namespace binn::lattice {
namespace {

std::vector<std::uint8_t> occupancy(const Shape& s, double density, unsigned seed) {
  return test::random_occupancy(s.cells(), density, seed);
}

// The generated maps of the static-path tests: 40 x 40, obstacles at `density` (seeded), the
// corners kCorner and kFarCorner free.
constexpr Cell kCorner{1, 1, 0}, kFarCorner{38, 37, 0};
std::vector<std::uint8_t> corner_to_corner(const Shape& s, double density, unsigned seed) {
  auto occ = occupancy(s, density, seed);
  const Indexer ix(s);
  occ[ix.index(kCorner)] = occ[ix.index(kFarCorner)] = 0;
  return occ;
}

// The shortest path between the corners (Dijkstra on the move graph) and `o`'s plan.
struct CornerQuery {
  ShortestPath best;
  PlanResult plan;
};
CornerQuery corner_query(const Shape& s, const std::vector<std::uint8_t>& occ, const PlanOptions& o) {
  return {dijkstra(s, occ, kCorner, kFarCorner, o.neighbourhood), plan(s, occ, kCorner, kFarCorner, o)};
}

ModelParams params_of(Model m) {
  ModelParams p;
  p.model = m;
  if (m == Model::Glasius || m == Model::GlasiusContinuous) p.gamma = 0.1;
  return p;
}

Network<double> settled(const Shape& s, const ModelParams& p, unsigned seed, const Cell& goal) {
  Network<double> net(s, p);
  auto occ = occupancy(s, 0.25, seed);
  occ[Indexer(s).index(goal)] = 0;
  net.set_obstacles(occ);
  net.set_target(goal, true);
  for (int i = 0; i < 2000; ++i) net.step(kSteadyStep);
  return net;
}

// Every model's kernel (the a, b form) against the equation as printed (Network::derivative):
// at the kernel's fixed point the printed right-hand side vanishes, and a tiny finite step
// moves ξ by h·f from any state.
TEST(Models, EveryKernelMatchesItsPrintedEquation) {
  const Shape s = Shape::grid2d(19, 13);
  for (const auto& info : models()) {
    ModelParams p = params_of(info.model);
    Network<double> net = settled(s, p, 5, {4, 6, 0});
    auto xi = net.activity();
    std::vector<double> f(xi.size());
    net.derivative(xi, f);
    double worst = 0;
    for (double v : f) worst = std::max(worst, std::abs(v));
    EXPECT_LT(worst, 1e-9) << info.name;
    // Away from the fixed point.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.9, 0.9);
    for (auto& v : xi) v = u(rng);
    net.set_activity(xi);
    net.derivative(xi, f);
    const double h = 1e-7;
    net.step(h);
    const auto next = net.activity();
    double err = 0, scale = 0;
    for (std::size_t i = 0; i < xi.size(); ++i) {
      err = std::max(err, std::abs((next[i] - xi[i]) / h - f[i]));
      scale = std::max(scale, std::abs(f[i]));
    }
    EXPECT_LT(err, 1e-3 * scale) << info.name;
  }
}

TEST(Models, InhibitoryVariantsAreTheMirrorImageOfTheExcitatoryOnes) {
  const Shape s = Shape::grid2d(17, 11);
  for (auto [exc, inh] : {std::pair{Model::Shunting, Model::ShuntingInhibitory},
                          std::pair{Model::Additive, Model::AdditiveInhibitory}}) {
    const auto a = settled(s, params_of(exc), 9, {2, 2, 0}).activity();
    const auto b = settled(s, params_of(inh), 9, {2, 2, 0}).activity();
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], -b[i], 1e-12) << to_string(inh) << " cell " << i;
  }
  EXPECT_TRUE(descends(Model::ShuntingInhibitory));
  EXPECT_TRUE(descends(Model::AdditiveInhibitory));
  EXPECT_FALSE(descends(Model::Shunting));
}

TEST(Models, BoundedModelsStayInRangeAndAdditiveOnesDoNot) {
  const Shape s = Shape::grid2d(12, 12);
  for (const auto& info : models()) {
    ModelParams p = params_of(info.model);
    Network<double> net(s, p);
    net.set_obstacles(occupancy(s, 0.2, 2));
    net.set_obstacle({6, 6, 0}, false);
    net.set_target({6, 6, 0}, true);
    for (double h : {1e-3, 0.5, 1e3}) net.step(h);
    const auto xi = net.activity();
    const auto [lo, hi] = std::minmax_element(xi.begin(), xi.end());
    if (bounded(info.model)) {
      EXPECT_GE(*lo, -p.D) << info.name;
      EXPECT_LE(*hi, p.B) << info.name;
    }
  }
  Network<double> add(s, params_of(Model::Additive));
  add.set_target({6, 6, 0}, true);
  add.step(kSteadyStep);
  EXPECT_NEAR(add.activity({6, 6, 0}), 100.0 / 10.0, 1e-12) << "eq. (2.23): I/A = E/A at the target";
}

TEST(Models, SelectedByNameWithAClearErrorForUnknownNames) {
  for (const auto& info : models()) EXPECT_EQ(model_from_string(info.name), info.model);
  try {
    model_from_string("hopfield");
    FAIL();
  } catch (const ParameterError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'hopfield'"), std::string::npos) << m;
    EXPECT_NE(m.find("shunting, shunting-inhibitory, additive"), std::string::npos) << m;
  }
}

TEST(Models, ValidationNamesTheModelParameters) {
  auto message = [](ModelParams p) {
    try {
      p.validate();
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  ModelParams p = params_of(Model::Safety);
  p.beta = 1.5;
  EXPECT_EQ(message(p).rfind("model.beta = 1.5: must be in [0, 1]", 0), 0u) << message(p);
  p.beta = 0.5;
  p.sigma = 0.2;
  EXPECT_EQ(message(p).rfind("model.sigma = 0.2: must be in [-10, 0]", 0), 0u) << message(p);
  p = params_of(Model::Glasius);
  p.gamma = 0;
  EXPECT_EQ(message(p).rfind("model.gamma = 0: must be in (0, 1]", 0), 0u) << message(p);
  p = params_of(Model::MaxLateral);
  p.lambda = -1;
  EXPECT_EQ(message(p).rfind("model.lambda = -1", 0), 0u) << message(p);
  p.lambda = 0.1;
  p.E = 5;  // A·B = 10 >= D·E = 5: an obstacle could turn positive
  EXPECT_NE(message(p).find("A*B < D*E"), std::string::npos) << message(p);
  // Parameters a model does not read are not checked for it.
  p = ModelParams{};
  p.beta = 7;
  EXPECT_EQ(message(p), "accepted");
  // Glasius' gain is γ·μ·k: γ = 0.2 with 8 unit weights is super-critical.
  p = params_of(Model::Glasius);
  p.gamma = 0.2;
  EXPECT_THROW(Network<double>(Shape::grid2d(5, 5), p), ParameterError);
}

// binn's exact option: static paths of max-lateral are shortest paths of the move graph.
TEST(Models, MaxLateralStaticPathsAreShortestOnTheMoveGraph) {
  const Shape s = Shape::grid2d(40, 40);
  PlanOptions o;
  o.model.model = Model::MaxLateral;
  int compared = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const auto [best, r] = corner_query(s, corner_to_corner(s, 0.25, seed), o);
    if (!best.found) {
      EXPECT_FALSE(r.reached);
      continue;
    }
    ASSERT_TRUE(r.reached) << "seed " << seed;
    EXPECT_NEAR(r.length, best.length, 1e-9) << "seed " << seed;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

// Issue 20: Glasius et al.'s network as printed (g of eq. 2.35 jumps from γ·a to 1 at a = 1)
// saturates every free cell next to a cell at 1 — the landscape is a plateau, the robot has no
// higher neighbour and stays. With g continuous (γ·a up to a = 1/γ, then 1: a sigmoid, as the
// authors' network needs) it plans: it reaches wherever a path exists, on paths near the
// shortest (8 uniform weights: a diagonal step counts as a straight one, so within 1.4 ×).
TEST(Models, GlasiusWithAContinuousGPlansStaticMapsAndAsPrintedItDoesNot) {
  const Shape s = Shape::grid2d(40, 40);
  PlanOptions continuous, printed;
  continuous.model = params_of(Model::GlasiusContinuous);
  printed.model = params_of(Model::Glasius);
  int paths = 0, reached = 0, printed_reached = 0;
  std::vector<double> ratios;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const auto occ = corner_to_corner(s, 0.2, seed);
    const auto [best, r] = corner_query(s, occ, continuous);
    if (!best.found) {
      EXPECT_FALSE(r.reached) << "seed " << seed;
      continue;
    }
    ++paths;
    if (r.reached) {
      ++reached;
      ratios.push_back(r.length / best.length);
    }
    if (plan(s, occ, kCorner, kFarCorner, printed).reached) ++printed_reached;
  }
  ASSERT_GT(paths, 20);
  EXPECT_EQ(reached, paths) << "glasius-continuous reaches wherever a path exists";
  EXPECT_EQ(printed_reached, 0) << "glasius as printed: a plateau, the robot stays";
  ASSERT_FALSE(ratios.empty());
  EXPECT_LT(percentile(ratios, 0.5), 1.10);
  EXPECT_LT(percentile(ratios, 1.0), 1.42);
}

// A clearance model against shunting on 40 generated 40 x 40 maps (15 % obstacles), corner to
// corner: rows shunting reaches, rows the model reaches too (and EXPECTs it reaches exactly
// those), their length ratios to the shortest, mean clearance along the path averaged over the
// rows, and in how many rows the model keeps clearer or closer than shunting.
struct AgainstShunting {
  int paths = 0, reached = 0, clearer = 0, closer = 0;
  double mean_plain = 0, mean_model = 0;
  std::vector<double> ratios;
};
AgainstShunting against_shunting(const Shape& s, const PlanOptions& model) {
  AgainstShunting c;
  double sum_plain = 0, sum_model = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const auto occ = corner_to_corner(s, 0.15, seed);
    const PlanResult plain = plan(s, occ, kCorner, kFarCorner, PlanOptions{});
    const auto [best, r] = corner_query(s, occ, model);
    EXPECT_EQ(r.reached, plain.reached) << "seed " << seed;
    if (!plain.reached) continue;
    ++c.paths;
    if (!r.reached) continue;
    ++c.reached;
    c.ratios.push_back(r.length / best.length);
    sum_plain += plain.mean_clearance;
    sum_model += r.mean_clearance;
    if (r.mean_clearance > plain.mean_clearance + 1e-9) ++c.clearer;
    if (r.mean_clearance < plain.mean_clearance - 1e-9) ++c.closer;
  }
  if (c.reached > 0) c.mean_plain = sum_plain / c.reached, c.mean_model = sum_model / c.reached;
  return c;
}

// Issue 20, item 1 (binn's shunting-clearance): the shunting landscape, and of the higher
// neighbours the one that keeps most clear. It climbs the same landscape, so it reaches
// wherever shunting does; on generated maps its paths keep more clearance on average, at a
// bounded cost in length. With clearance_weight 0 it is the thesis' rule (eq. 2.8).
TEST(Models, ShuntingClearanceReachesWhereShuntingDoesAndKeepsClearer) {
  const Shape s = Shape::grid2d(40, 40);
  PlanOptions shunting, clear;
  clear.model.model = Model::ShuntingClearance;
  const AgainstShunting c = against_shunting(s, clear);
  ASSERT_GT(c.paths, 20);
  EXPECT_EQ(c.reached, c.paths);
  EXPECT_GT(c.mean_model, 1.1 * c.mean_plain) << "more clearance along the path, on average";
  EXPECT_GT(c.clearer, 2 * c.closer);
  const std::vector<double>& ratios = c.ratios;
  EXPECT_LT(percentile(ratios, 0.5), 1.15) << "median length within 1.15 x the shortest";
  // Weight 0: the thesis' rule, move for move.
  clear.model.clearance_weight = 0;
  const auto occ = corner_to_corner(s, 0.15, 3);
  EXPECT_EQ(plan(s, occ, kCorner, kFarCorner, clear).path, plan(s, occ, kCorner, kFarCorner, shunting).path);
}

// Issue 20, item 1 (binn's shunting-margin): eq. (2.7) with an inhibition near obstacles that
// is a share of the cell's own lateral excitation, so a cell next to an obstacle is damped but
// never negative — never a wall. The landscape itself then prefers room (fig. 3.1/3.2's
// behaviour): a wall with a 2-cell gap on the straight line and a 9-cell opening to the side —
// shunting and shunting-clearance squeeze through the gap, shunting-margin swings wide through
// the opening; with only a 1-cell gap it squeezes through, where the thesis' safety model
// (eq. 3.4) does not reach at all. On generated maps it reaches wherever shunting does, with
// more clearance at a bounded length; margin 0 is eq. (2.7) move for move.
std::vector<std::uint8_t> wall_with_gaps(const Shape& s, int g0, int g1, int w0, int w1) {
  std::vector<std::uint8_t> occ(s.cells(), 0);
  const Indexer ix(s);
  for (int x = 0; x < s.size(0); ++x)
    if (!(x >= g0 && x <= g1) && !(x >= w0 && x <= w1)) occ[ix.index({x, 20, 0})] = 1;
  return occ;
}

TEST(Models, ShuntingMarginSwingsWideWhereThereIsRoomAndSqueezesWhereItMust) {
  const Shape s = Shape::grid2d(40, 40);
  const Cell a{20, 5, 0}, b{20, 35, 0};
  PlanOptions shunting, clear, margin, safety;
  clear.model.model = Model::ShuntingClearance;
  margin.model.model = Model::ShuntingMargin;
  safety.model.model = Model::Safety;
  const auto room = wall_with_gaps(s, 20, 21, 27, 35);
  const PlanResult sq = plan(s, room, a, b, shunting), sc = plan(s, room, a, b, clear), wide = plan(s, room, a, b, margin);
  ASSERT_TRUE(sq.reached && sc.reached && wide.reached);
  EXPECT_LE(sq.min_clearance, 1.0) << "shunting squeezes through the gap";
  EXPECT_LE(sc.min_clearance, 1.0) << "shunting-clearance's rule is local: it squeezes too";
  EXPECT_GE(wide.min_clearance, 3.0) << "shunting-margin takes the opening";
  EXPECT_LT(wide.length, 1.35 * sq.length);
  // The widest way (a bottleneck search) passes the opening's middle, 5 cells from its ends.
  const Neighbourhood nb(s, NeighbourhoodSpec{});
  EXPECT_DOUBLE_EQ(widest_clearance(s, room, clearances(s, room), a, b, nb), 5.0);
  const auto gap = wall_with_gaps(s, 20, 20, -1, -1);  // the 1-cell gap is the only way
  const PlanResult squeeze = plan(s, gap, a, b, margin);
  ASSERT_TRUE(squeeze.reached) << "no cell is a wall to it";
  EXPECT_NEAR(squeeze.length, 30.0, 1e-9) << "straight through the gap";
  EXPECT_FALSE(plan(s, gap, a, b, safety).reached) << "eq. (3.4): the gap's cells are negative";
  EXPECT_DOUBLE_EQ(widest_clearance(s, gap, clearances(s, gap), a, b, nb), 1.0) << "no way keeps clear of the gap's sides";

  const AgainstShunting c = against_shunting(s, margin);
  ASSERT_GT(c.paths, 20);
  EXPECT_EQ(c.reached, c.paths);
  EXPECT_GT(c.mean_model, 1.05 * c.mean_plain) << "more clearance along the path, on average";
  const std::vector<double>& ratios = c.ratios;
  EXPECT_LT(percentile(ratios, 0.5), 1.15) << "median length within 1.15 x the shortest";
  margin.model.margin = 0;  // eq. (2.7) exactly
  const auto occ = corner_to_corner(s, 0.15, 3);
  EXPECT_EQ(plan(s, occ, kCorner, kFarCorner, margin).path, plan(s, occ, kCorner, kFarCorner, shunting).path);
}

// The same model on an x, y, θ lattice (26 neighbours, A = 50 as binn gives heading lattices):
// it reaches past a wall's wide opening as shunting does, farther from the wall.
TEST(Models, ShuntingMarginPlansAHeadingLattice) {
  const Shape s({Axis{30, 1.0, false}, Axis{30, 1.0, false}, Axis{8, 2 * std::numbers::pi / 8, true}});
  std::vector<std::uint8_t> occ(s.cells(), 0);
  const Indexer ix(s);
  for (int z = 0; z < 8; ++z)
    for (int x = 0; x < 30; ++x)
      if (x != 14 && (x < 19 || x > 27)) occ[ix.index({x, 15, z})] = 1;
  PlanOptions shunting, margin;
  shunting.model.A = margin.model.A = kHeadingLatticeA;
  margin.model.model = Model::ShuntingMargin;
  const Cell a{14, 3, 0}, b{14, 27, 4};
  const PlanResult plain = plan(s, occ, a, b, shunting), r = plan(s, occ, a, b, margin);
  ASSERT_TRUE(plain.reached);
  ASSERT_TRUE(r.reached);
  EXPECT_GT(r.min_clearance, plain.min_clearance);
}

}  // namespace
}  // namespace binn::lattice
