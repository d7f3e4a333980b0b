#include "binn/lattice/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "binn/lattice/error.hpp"
#include "binn/lattice/network.hpp"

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
