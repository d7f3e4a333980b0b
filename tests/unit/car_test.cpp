// The nonholonomic car (thesis ch. 5): six motion primitives per heading bin, eq. (5.4)–(5.7).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "binn/lattice/cspace.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "geometry_check.hpp"

namespace binn::lattice {
namespace {

const double kPi = std::numbers::pi;
Shape xyt(int w, int h) { return Shape({Axis{w, 1.0, false}, Axis{h, 1.0, false}, Axis{24, 2 * kPi / 24, true}}); }
// A 3 × 1.2 car, base point on the rear axle 0.5 from its back.
const Polygon kCar = rectangle(-0.5, -0.6, 2.5, 0.6);

// Every step is one of the six primitives of its heading bin; returns the direction changes.
int check_primitives(const Shape& s, const Neighbourhood& nb, const std::vector<Cell>& path) {
  int flips = 0, dir = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Offset* o = connecting_offset(s, nb, path[i - 1], path[i]);
    EXPECT_NE(o, nullptr) << "step " << i << " is not a primitive";
    if (!o) return -1;
    EXPECT_LE(std::abs(o->curvature), 1.0 / nb.car_spec().turning_radius + 1e-12);
    if (dir != 0 && o->direction != dir) ++flips;
    dir = o->direction;
  }
  return flips;
}

void expect_collision_free(const std::vector<Polygon>& walls, const std::vector<Cell>& path) {
  for (const auto& c : path) {
    const Polygon at = placed(kCar, c[0], c[1], 2 * kPi * c[2] / 24);
    for (const auto& w : walls) ASSERT_FALSE(test::overlap(at, w)) << c[0] << "," << c[1] << "," << c[2];
  }
}

CSpace rasterise(const Shape& s, const std::vector<Polygon>& walls) {
  CSpace cs(s, kCar);
  for (const auto& w : walls) cs.add(w);
  return cs;
}

// The snapped primitives: six per bin, symmetric (each has its inverse in the bin it ends in,
// eq. 5.7), end points within half a cell of the ideal arc of eq. (5.5), and a turning step's
// chord never shorter than the ideal one, so its curvature never exceeds 1/R.
TEST(Car, PrimitivesAreSymmetricSnappedArcsWithinTheTurningRadius) {
  const Shape s = xyt(20, 20);
  const CarSpec spec;
  const Neighbourhood nb = Neighbourhood::car(s, spec);
  const double R = spec.turning_radius, dth = 2 * kPi / 24, v0 = R * dth;
  for (int k = 0; k < 24; ++k) {
    ASSERT_EQ(nb.offsets(k).size(), 6u);
    for (const auto& o : nb.offsets(k)) {
      const int k2 = (k + o.delta[2] + 24) % 24;
      bool inverse = false;
      for (const auto& b : nb.offsets(k2))
        inverse = inverse || (b.delta[0] == -o.delta[0] && b.delta[1] == -o.delta[1] && b.delta[2] == -o.delta[2]);
      EXPECT_TRUE(inverse) << "bin " << k;
      // Ideal end point of this primitive, from the start of the arc that it (or its inverse) runs.
      const double th = (o.direction > 0 ? k : k2) * dth, K = o.curvature;
      double ex = v0 * std::cos(th), ey = v0 * std::sin(th);
      if (K != 0) {
        const double th2 = th + (o.direction > 0 ? o.delta[2] : -o.delta[2]) * dth;
        ex = (std::sin(th2) - std::sin(th)) / K, ey = -(std::cos(th2) - std::cos(th)) / K;
        EXPECT_GE(std::hypot(o.delta[0], o.delta[1]), 2 * R * std::sin(dth / 2) - 1e-9);
      }
      if (o.direction < 0) ex = -ex, ey = -ey;
      EXPECT_LE(std::hypot(o.delta[0] - ex, o.delta[1] - ey), 0.75) << "bin " << k;
    }
  }
  CarSpec bad;
  bad.turning_radius = 0.5;
  EXPECT_THROW(Neighbourhood::car(s, bad), ParameterError);
  EXPECT_THROW(Neighbourhood::car(Shape::grid2d(5, 5), spec), ParameterError);
}

// The check binn-robot makes of every command and the world of every car command
// (connecting_offset against the car's primitives): a planner on the plain 26-neighbour x, y, θ
// lattice — issue 19's mutation, which every car test once survived — is caught at its first
// diagonal or sideways step; the car's own planner never is.
TEST(Car, TheMotionRuleCatchesAPlannerThatIsNotACars) {
  const Shape s = xyt(40, 30);
  const Neighbourhood rule = Neighbourhood::car(s, CarSpec{});
  auto broken_moves = [&](const Scene& sc) {
    const SceneResult r = run_scene(sc);
    int broken = 0;
    for (std::size_t i = 1; i < r.robot.size(); ++i) broken += connecting_offset(s, rule, r.robot[i - 1].cell, r.robot[i].cell) == nullptr;
    return std::pair{broken, r.steps};
  };
  Scene sc;
  sc.shape = s;
  SceneTarget t;
  t.id = "goal";
  t.route.points = {{30, 22, 6}};  // up and to the right, facing 90°
  sc.targets = {t};
  sc.catch_distance = 0;
  sc.robot.start = {6, 6, 0};
  sc.robot.speed = 20;
  sc.duration = 20;
  sc.model.A = kHeadingLatticeA;
  const auto [plain_broken, plain_steps] = broken_moves(sc);  // no car: the isotropic neighbourhood
  ASSERT_GT(plain_steps, 0);
  EXPECT_GT(plain_broken, 0) << "the plain lattice's planner is not a car's";
  sc.car = CarSpec{};
  const auto [car_broken, car_steps] = broken_moves(sc);
  ASSERT_GT(car_steps, 0);
  EXPECT_EQ(car_broken, 0);
  EXPECT_EQ(run_scene(sc).broken_moves, 0) << "the scene driver's cycle checks the car's moves";
  // The planning loop's cycle (DynamicPlanner::cycle, which binn-robot, the arm, the scene driver
  // and the bench run) flags the plain planner's first non-primitive move, and integrates
  // without deciding when there is no cell to plan from.
  DynamicPlanner plain(s, sc.model, NeighbourhoodSpec{});
  const Cell goal{30, 22, 6}, from{6, 6, 0};
  plain.set_targets(std::span<const Cell>(&goal, 1));
  const double before = plain.network().activity()[static_cast<std::size_t>(Indexer(s).index(goal))];
  EXPECT_TRUE(plain.cycle(0.05, 0.01, std::nullopt, &rule).move.stay());
  EXPECT_GT(plain.network().activity()[static_cast<std::size_t>(Indexer(s).index(goal))], before) << "integrated";
  bool flagged = false;
  for (int k = 0; k < 200 && !flagged; ++k) {
    const auto d = plain.cycle(0.05, 0.01, from, &rule);
    flagged = d.broke_rule;
    if (!d.move.stay()) {
      EXPECT_EQ(d.broke_rule, connecting_offset(s, rule, from, d.move.to) == nullptr);
    }
  }
  EXPECT_TRUE(flagged) << "the plain lattice's move from (6, 6, 0) toward (30, 22) is no car primitive";
  // Staying, and a move off the lattice, are no primitive.
  EXPECT_EQ(connecting_offset(s, rule, {6, 6, 0}, {6, 6, 0}), nullptr);
  EXPECT_EQ(connecting_offset(s, rule, {-1, 6, 0}, {1, 6, 0}), nullptr);
  EXPECT_NE(connecting_offset(s, rule, {6, 6, 0}, {8, 6, 0}), nullptr) << "forward straight: 1.99 cells, snapped to 2";
}

struct Parking {
  std::vector<Polygon> walls;
  Cell start{4, 6, 0}, goal{17, 4, 0};
};

Parking parking(bool narrow) {
  Parking p;
  for (int x = 0; x < 40; ++x) p.walls.push_back(cell_square(x, 1));  // the kerb
  p.walls.push_back(rectangle(9.5, 2.5, 13.5, 4.5));                   // parked cars, 8 apart
  p.walls.push_back(rectangle(21.5, 2.5, 25.5, 4.5));
  if (narrow)
    for (int x = 0; x < 40; ++x) p.walls.push_back(cell_square(x, 8));  // the other side of a narrow road
  return p;
}

// Fig. 5.2: parallel parking between two cars, in a wide area and on a narrow road: both
// park, only with primitives, never overlapping; both reverse into the slot, and the narrow
// road needs more back-and-forth manoeuvres.
TEST(Car, Fig5_2_ParallelParkingWideAndNarrow) {
  const Shape s = xyt(40, 30);
  PlanOptions o;
  o.car = CarSpec{};
  const Neighbourhood nb = Neighbourhood::car(s, *o.car);
  int flips[2] = {0, 0};
  for (bool narrow : {false, true}) {
    const Parking p = parking(narrow);
    const CSpace cs = rasterise(s, p.walls);
    const PlanResult r = plan(s, cs.blocked(), p.start, p.goal, o);
    ASSERT_TRUE(r.reached) << (narrow ? "narrow: " : "wide: ") << r.outcome;
    expect_collision_free(p.walls, r.path);
    flips[narrow] = check_primitives(s, nb, r.path);
  }
  EXPECT_GE(flips[0], 1) << "wide: reverses into the slot";
  EXPECT_GE(flips[1], 2) << "narrow: several back-and-forth manoeuvres";
  EXPECT_GT(flips[1], flips[0]);
}

// Fig. 5.3: a wall with door L and a far door: door L open, the short way; closed, the long one.
TEST(Car, Fig5_3_HouseDoorLOpenShortClosedLong) {
  const Shape s = xyt(40, 40);
  auto house = [](bool door_l_open) {
    std::vector<Polygon> w;
    for (int y = 0; y < 40; ++y)
      if (!(door_l_open && y >= 7 && y <= 13) && !(y >= 28 && y <= 34)) w.push_back(cell_square(20, y));
    return w;
  };
  PlanOptions o;
  o.car = CarSpec{};
  const Neighbourhood nb = Neighbourhood::car(s, *o.car);
  const Cell start{6, 10, 0}, goal{32, 10, 0};
  const auto open = house(true), closed = house(false);
  const PlanResult a = plan(s, rasterise(s, open).blocked(), start, goal, o);
  const PlanResult b = plan(s, rasterise(s, closed).blocked(), start, goal, o);
  ASSERT_TRUE(a.reached) << a.outcome;
  ASSERT_TRUE(b.reached) << b.outcome;
  expect_collision_free(open, a.path);
  expect_collision_free(closed, b.path);
  check_primitives(s, nb, a.path);
  check_primitives(s, nb, b.path);
  int bmax = 0;
  for (const auto& c : b.path) bmax = std::max(bmax, c[1]);
  EXPECT_GE(bmax, 27) << "through the far door";
  EXPECT_GT(b.length, a.length + 20);
}

// Fig. 5.4: a V of obstacles appears in front of the car on its way from (5,5,90°) to
// (40,25,0°); it goes around and arrives: primitives only, no collision, a longer way.
TEST(Car, Fig5_4_SuddenVShapedObstacles) {
  const Shape s = xyt(50, 30);
  std::vector<Polygon> v;
  for (int i = 0; i <= 5; ++i) {  // apex (24,19), open toward the car
    v.push_back(cell_square(24 - i, 19 + i));
    v.push_back(cell_square(24 - i, 19 - i));
  }
  const CSpace vcs = rasterise(s, v);
  Scene sc;
  sc.shape = s;
  sc.car = CarSpec{};
  SceneTarget t;
  t.id = "goal";
  t.route.points = {{40, 25, 0}};
  sc.targets = {t};
  sc.catch_distance = 0;
  sc.robot.start = {5, 5, 6};
  sc.robot.speed = 20;
  sc.duration = 30;
  const SceneResult free_run = run_scene(sc);
  ASSERT_TRUE(free_run.all_caught());
  SceneEvent ev;
  ev.on_enter = true;
  ev.region_lo = {12, 12, 0};  // where the free run passes, heading ~30° (the thesis: (15,22,2))
  ev.region_hi = {15, 16, 23};
  ev.add_obstacles = blocked_cells(s, vcs.blocked());
  sc.events = {ev};
  const SceneResult r = run_scene(sc);
  ASSERT_TRUE(std::isfinite(r.event_time[0])) << "the car never came near the V";
  ASSERT_TRUE(r.all_caught());
  EXPECT_EQ(r.collisions, 0);
  std::vector<Cell> path;
  for (const auto& p : r.robot) path.push_back(p.cell);
  const Neighbourhood nb = Neighbourhood::car(s, *sc.car);
  const int flips = check_primitives(s, nb, path);
  EXPECT_GE(flips, 1) << "it backs away from the V";
  EXPECT_GT(r.length, free_run.length);
  std::vector<Cell> after;
  for (const auto& p : r.robot)
    if (p.t >= r.event_time[0]) after.push_back(p.cell);
  expect_collision_free(v, after);
}

}  // namespace
}  // namespace binn::lattice
