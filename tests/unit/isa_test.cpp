// The step kernels at every instruction-set level this CPU executes (issue 16, "portable by
// default"; docs/portability.md): each level's landscapes equal the x86-64 baseline's.
#include "binn/lattice/isa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "binn/lattice/error.hpp"
#include "binn/lattice/network.hpp"
#include "test_maps.hpp"

namespace binn::lattice {
namespace {

// Restores the level in use when a test ends.
struct KeepIsa {
  Isa saved = isa_in_use();
  ~KeepIsa() { set_isa(saved); }
};

std::vector<Isa> levels() {
  std::vector<Isa> out{Isa::X86_64};
  if (isa_supported() >= Isa::V3) out.push_back(Isa::V3);
  if (isa_supported() >= Isa::V4) out.push_back(Isa::V4);
  return out;
}

struct Case {
  std::string name;
  std::function<std::vector<double>()> run;
};

// A lattice with random obstacles (so the masked cells' kernels run too), a target, finite
// steps then steady ones.
template <class T>
std::vector<double> landscape(const Shape& s, const ModelParams& p, const Neighbourhood* nb, Isa level) {
  set_isa(level);
  Network<T> net = nb ? Network<T>(s, p, *nb) : Network<T>(s, p);
  EXPECT_EQ(net.isa(), level);
  net.set_obstacles(test::random_occupancy(s.cells(), 0.12, 41));
  Cell goal{s.size(0) / 2, s.size(1) / 2, 0};
  net.set_obstacle(goal, false);
  net.set_target(goal, true);
  for (int i = 0; i < 40; ++i) net.step(0.05);
  for (int i = 0; i < 20; ++i) net.step(kSteadyStep);
  return net.activity();
}

std::vector<Case> cases(Isa level) {
  const Shape flat = Shape::grid2d(37, 29);
  const Shape cube({Axis{23, 1.0, false}, Axis{19, 1.0, false}, Axis{12, 0.5236, true}});
  ModelParams p3;
  p3.A = 50;  // sub-critical with 26 neighbours
  std::vector<Case> out;
  out.push_back({"2-D box, double", [=] { return landscape<double>(flat, ModelParams{}, nullptr, level); }});
  out.push_back({"2-D box, float", [=] { return landscape<float>(flat, ModelParams{}, nullptr, level); }});
  out.push_back({"3-D box, double", [=] { return landscape<double>(cube, p3, nullptr, level); }});
  out.push_back({"3-D box, float", [=] { return landscape<float>(cube, p3, nullptr, level); }});
  for (const auto& m : models()) {
    if (m.model == Model::Shunting) continue;  // the box kernel, above
    ModelParams p;
    p.model = m.model;
    out.push_back({std::string("row kernel, ") + to_string(m.model), [=] { return landscape<double>(flat, p, nullptr, level); }});
  }
  const Shape xyt({Axis{30, 1.0, false}, Axis{30, 1.0, false}, Axis{24, 0.2618, true}});
  out.push_back({"car primitives, double", [=] {
    const Neighbourhood nb = Neighbourhood::car(xyt, CarSpec{});
    ModelParams p;
    p.A = 50;
    return landscape<double>(xyt, p, &nb, level);
  }});
  return out;
}

// Every level gives the baseline's landscape bit for bit: the arithmetic is the same (IEEE
// single/double, no contraction into FMA: ISO C++ mode), only wider.
TEST(Isa, EveryLevelGivesTheBaselinesLandscapes) {
  KeepIsa keep;
  const auto base = cases(Isa::X86_64);
  std::vector<std::vector<double>> want;
  for (const auto& c : base) want.push_back(c.run());
  for (const Isa level : levels()) {
    if (level == Isa::X86_64) continue;
    const auto got = cases(level);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const auto v = got[i].run();
      ASSERT_EQ(v.size(), want[i].size());
      std::size_t differ = 0;
      double worst = 0;
      for (std::size_t j = 0; j < v.size(); ++j)
        if (v[j] != want[i][j]) {
          ++differ;
          worst = std::max(worst, std::abs(v[j] - want[i][j]) / std::max(std::abs(want[i][j]), 1e-300));
        }
      EXPECT_EQ(differ, 0u) << got[i].name << " at " << to_string(level) << ": " << differ << " of " << v.size()
                            << " neurons differ from x86-64's, worst by " << worst << " relative";
    }
  }
  std::string seen;
  for (const Isa l : levels()) seen += std::string(" ") + to_string(l);
  RecordProperty("levels", seen);
}

TEST(Isa, NamesAndLevels) {
  EXPECT_EQ(parse_isa("x86-64"), Isa::X86_64);
  EXPECT_EQ(parse_isa("x86-64-v3"), Isa::V3);
  EXPECT_EQ(parse_isa("avx512"), Isa::V4);
  EXPECT_EQ(parse_isa("x86-64-v2"), std::nullopt);
  EXPECT_EQ(parse_isa(""), std::nullopt);
  EXPECT_STREQ(to_string(Isa::V4), "x86-64-v4");
  KeepIsa keep;
  for (const Isa l : levels()) {
    set_isa(l);
    EXPECT_EQ(isa_in_use(), l);
    EXPECT_EQ(Network<double>(Shape::grid2d(4, 4), ModelParams{}).isa(), l);
  }
  if (isa_supported() < Isa::V4) {
    try {
      set_isa(Isa::V4);
      ADD_FAILURE() << "set_isa(x86-64-v4) accepted on a CPU without it";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("x86-64-v4"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace binn::lattice
