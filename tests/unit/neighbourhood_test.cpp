#include "binn/lattice/neighbourhood.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "binn/lattice/error.hpp"

namespace binn::lattice {
namespace {

TEST(Neighbourhood, TwoDimensionalR0TwoHasEightNeighboursEq26) {
  const Neighbourhood nb(Shape::grid2d(10, 10), {});
  ASSERT_EQ(nb.size(), 8u);
  EXPECT_NEAR(nb.inverse_distance_sum(), 4.0 + 4.0 / std::sqrt(2.0), 1e-12);
  // Ordered by distance, then (θ, y, x): the four straight moves first, up first.
  EXPECT_EQ(nb.offsets()[0].delta, (Cell{0, -1, 0}));
  EXPECT_EQ(nb.offsets()[1].delta, (Cell{-1, 0, 0}));
  EXPECT_EQ(nb.offsets()[2].delta, (Cell{1, 0, 0}));
  EXPECT_EQ(nb.offsets()[3].delta, (Cell{0, 1, 0}));
  for (int k = 4; k < 8; ++k) {
    EXPECT_NEAR(nb.offsets()[k].distance, std::sqrt(2.0), 1e-12);
    EXPECT_EQ(nb.offsets()[k].between.size(), 2u);  // the two side cells
  }
}

TEST(Neighbourhood, ThreeDimensionalR0TwoHas26NeighboursAndSum19_1) {
  const Shape s({Axis{20, 1.0, false}, Axis{20, 1.0, false}, Axis{24, 0.2618, true}});
  const Neighbourhood nb(s, {});
  EXPECT_EQ(nb.size(), 26u);
  // ARCHITECTURE.md, "Numerical facts": Σw ≈ 19.1 for μ = 1.
  EXPECT_NEAR(nb.inverse_distance_sum(), 6.0 + 12.0 / std::sqrt(2.0) + 8.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(nb.inverse_distance_sum(), 19.1, 0.05);
  EXPECT_EQ(nb.offsets().back().between.size(), 6u);  // a corner of the 3x3x3 cube
}

TEST(Neighbourhood, PerAxisMetricChangesTheReceptiveField) {
  const Shape s({Axis{20, 1.0, false}, Axis{20, 1.0, false}, Axis{24, 0.2618, true}});
  NeighbourhoodSpec spec;
  spec.metric = {1.0, 1.0, 0.5};  // a heading step costs half a cell: θ ± 1..3 connect
  const Neighbourhood nb(s, spec);
  EXPECT_EQ(nb.reach()[2], 3);
  bool has_theta3 = false;
  for (const auto& o : nb.offsets()) has_theta3 |= o.delta == Cell{0, 0, 3};
  EXPECT_TRUE(has_theta3);
}

TEST(Neighbourhood, LargerR0AddsKnightMoves) {
  NeighbourhoodSpec spec;
  spec.r0 = 2.5;
  const Neighbourhood nb(Shape::grid2d(10, 10), spec);
  EXPECT_EQ(nb.size(), 20u);  // 8 + (±2,0)x4 + knight moves x8
}

TEST(Neighbourhood, ValidationNamesTheField) {
  NeighbourhoodSpec spec;
  spec.r0 = 1.0;
  try {
    Neighbourhood(Shape::grid2d(5, 5), spec);
    FAIL() << "r0 = 1 accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("neighbourhood.r0 = 1"), std::string::npos) << e.what();
  }
  spec.r0 = 2.0;
  spec.metric[1] = 0.0;
  EXPECT_THROW(Neighbourhood(Shape::grid2d(5, 5), spec), ParameterError);
  const Shape short_periodic({Axis{5, 1.0, false}, Axis{5, 1.0, false}, Axis{3, 1.0, true}});
  NeighbourhoodSpec wide;
  wide.metric = {1.0, 1.0, 0.5};
  EXPECT_THROW(Neighbourhood(short_periodic, wide), ParameterError);
}

}  // namespace
}  // namespace binn::lattice
