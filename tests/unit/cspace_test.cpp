#include "binn/lattice/cspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "binn/lattice/error.hpp"
#include "geometry_check.hpp"

namespace binn::lattice {
namespace {

using test::overlap;

const double kPi = std::numbers::pi;
const Shape kCube({Axis{20, 1.0, false}, Axis{20, 1.0, false}, Axis{24, 2 * kPi / 24, true}});

// Fig. 4.1B: obstacle cell (0,0), base point at (1,0): exactly the headings that swing the
// body over the obstacle are forbidden, an arc around 180° (symmetric), 0° and ±90° free.
TEST(CSpace, Fig4_1_ForbiddenHeadingsOfOneObstacle) {
  const Polygon body = rectangle(0, -0.4, 3, 0.4);  // base point at the rear, heading +x
  CSpace cs(kCube, body);
  cs.add(cell_square(0, 0));
  EXPECT_FALSE(cs.blocked({1, 0, 0}));
  EXPECT_TRUE(cs.blocked({1, 0, 12}));  // 180°
  EXPECT_FALSE(cs.blocked({1, 0, 6}));  // 90°
  EXPECT_FALSE(cs.blocked({1, 0, 18}));
  int forbidden = 0;
  for (int k = 0; k < 24; ++k) {
    EXPECT_EQ(cs.blocked({1, 0, k}), cs.blocked({1, 0, (24 - k) % 24})) << k;
    EXPECT_EQ(cs.blocked({1, 0, k}), overlap(placed(body, 1, 0, cs.heading(k)), cell_square(0, 0))) << k;
    forbidden += cs.blocked({1, 0, k});
  }
  EXPECT_GT(forbidden, 2);
  EXPECT_LT(forbidden, 12);
}

// Every configuration, against the independent SAT test, for seeded random convex obstacles.
TEST(CSpace, MatchesAnIndependentOverlapTestEverywhere) {
  const Shape s({Axis{12, 0.5, false}, Axis{10, 0.5, false}, Axis{8, kPi / 4, true}});
  const Polygon body = convex_hull({{-0.3, -0.2}, {0.9, -0.3}, {1.1, 0.25}, {-0.2, 0.3}});
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-0.5, 6.0), r(0.2, 1.2);
  CSpace cs(s, body);
  std::vector<Polygon> obs;
  for (int n = 0; n < 6; ++n) {
    std::vector<Vec2> pts;
    const double cx = u(rng), cy = u(rng);
    for (int k = 0; k < 5; ++k) pts.push_back({cx + r(rng) * std::cos(k * 1.3), cy + r(rng) * std::sin(k * 1.7)});
    obs.push_back(convex_hull(pts));
    cs.add(obs.back());
  }
  const Indexer ix(s);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 12; ++i) {
        const Polygon at = placed(body, i * 0.5, j * 0.5, cs.heading(k));
        bool any = false;
        for (const auto& o : obs) any = any || overlap(at, o);
        ASSERT_EQ(cs.blocked({i, j, k}), any) << i << "," << j << "," << k;
      }
}

// The edge-merge Minkowski sum is the hull of all pairwise vertex sums, parallel edges included.
TEST(CSpace, MinkowskiSumIsTheHullOfThePairwiseSums) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  auto random_convex = [&](int n) {
    std::vector<Vec2> pts;
    for (int k = 0; k < n; ++k) pts.push_back({u(rng), u(rng)});
    return convex_hull(pts);
  };
  std::vector<std::pair<Polygon, Polygon>> cases = {{rectangle(0, 0, 2, 1), rectangle(-1, -0.5, 1, 0.5)}};  // parallel edges
  for (int n = 0; n < 200; ++n) cases.emplace_back(random_convex(3 + n % 6), random_convex(3 + n % 4));
  for (const auto& [a, b] : cases) {
    if (a.v.size() < 3 || b.v.size() < 3) continue;
    std::vector<Vec2> sums;
    for (const auto& p : a.v)
      for (const auto& q : b.v) sums.push_back({p.x + q.x, p.y + q.y});
    const Polygon want = convex_hull(sums), got = minkowski_sum(a, b);
    ASSERT_EQ(got.v.size(), want.v.size());
    std::size_t off = 0;  // the same cycle, from another first vertex
    while (off < got.v.size() && std::hypot(got.v[off].x - want.v[0].x, got.v[off].y - want.v[0].y) > 1e-12) ++off;
    ASSERT_LT(off, got.v.size());
    for (std::size_t i = 0; i < want.v.size(); ++i) {
      const Vec2& g = got.v[(off + i) % got.v.size()];
      ASSERT_NEAR(g.x, want.v[i].x, 1e-12);
      ASSERT_NEAR(g.y, want.v[i].y, 1e-12);
    }
  }
}

TEST(CSpace, CirclesBlockWhereTheBodyComesWithinTheRadius) {
  CSpace cs(kCube, rectangle(0, -0.4, 3, 0.4));
  cs.add(Circle{{10, 10}, 1.0});
  EXPECT_TRUE(cs.blocked({10, 10, 5}));  // base inside the circle
  EXPECT_TRUE(cs.blocked({7, 10, 0}));   // nose at x = 10 touches the centre
  EXPECT_FALSE(cs.blocked({5, 10, 0}));  // nose at 8: 2 from the centre
  EXPECT_TRUE(cs.blocked({6, 10, 0}));   // nose at 9: on the circle
  EXPECT_FALSE(cs.blocked({10, 12, 0})); // body along y = 12 ± 0.4: 1.6 away
}

// Moving an obstacle changes exactly the configurations it leaves or enters, reported once;
// a configuration covered by two obstacles stays forbidden when one leaves.
TEST(CSpace, IncrementalMovesReportOnlyTheChanges) {
  CSpace cs(kCube, rectangle(0, -0.4, 2, 0.4));
  const int a = cs.add(rectangle(4, 4, 6, 5));
  cs.add(rectangle(5, 4, 7, 5));
  (void)cs.take_changes();
  const std::vector<std::uint8_t> before(cs.blocked().begin(), cs.blocked().end());
  cs.move(a, rectangle(12, 12, 14, 13));
  const auto changes = cs.take_changes();
  CSpace fresh(kCube, rectangle(0, -0.4, 2, 0.4));
  fresh.add(rectangle(12, 12, 14, 13));
  fresh.add(rectangle(5, 4, 7, 5));
  std::size_t differ = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(cs.blocked()[i], fresh.blocked()[i]) << i;
    differ += before[i] != cs.blocked()[i];
  }
  EXPECT_EQ(changes.size(), differ);
  for (auto c : changes) EXPECT_NE(before[static_cast<std::size_t>(c)], cs.blocked()[static_cast<std::size_t>(c)]);
  EXPECT_TRUE(cs.take_changes().empty());
  cs.remove(a);
  EXPECT_THROW(cs.move(a, rectangle(0, 0, 1, 1)), ParameterError);
}

TEST(CSpace, SweepMarginCoversHalfACellAndHalfABin) {
  const double m = CSpace::sweep_margin(kCube, rectangle(0, -0.4, 3, 0.4));
  EXPECT_NEAR(m, 0.5 * std::sqrt(2.0) + std::hypot(3, 0.4) * (kPi / 24), 1e-12);
}

TEST(CSpace, RejectsBadLattices) {
  EXPECT_THROW(CSpace(Shape({Axis{5, 1, false}, Axis{5, 1, false}, Axis{8, 1, false}}), rectangle(0, 0, 1, 1)),
               ParameterError);
  EXPECT_THROW(CSpace(kCube, Polygon{}), ParameterError);
}

}  // namespace
}  // namespace binn::lattice
