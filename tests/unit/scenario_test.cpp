#include "binn/world/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace binn::world {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto f = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(f) << text;
  return f;
}

std::string error_of(const std::string& file) {
  try {
    load_scenario(file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

const std::string kHead = "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: g, at: [1, 1]}\n";

TEST(Scenario, LoadsTheShippedSwap) {
  const Scenario s = load_scenario(std::string(BINN_SCENARIOS) + "/swap.yaml");
  EXPECT_EQ(s.name, "swap");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robot("r2").target, "west");
  EXPECT_EQ(s.target("east").at.x, 5.0);
  EXPECT_DOUBLE_EQ(s.resolution, 0.25);
}

TEST(Scenario, ErrorsNameFileLineColumnAndWhatWasExpected) {
  std::string f = write("s1.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: nowhere}\n");
  EXPECT_EQ(error_of(f), f + ":6:37: robot 'r1': unknown target 'nowhere'");
  f = write("s2.yaml", kHead + "robots:\n  - {id: g, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":6:10: duplicate id 'g'"), std::string::npos) << error_of(f);
  f = write("s3.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, speed: -2}\n");
  EXPECT_NE(error_of(f).find("robot.speed = -2: expected a number in [0.01, 100]"), std::string::npos) << error_of(f);
  f = write("s4.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, model: {A: 10, mu: x}}\n");
  EXPECT_NE(error_of(f).find("model.mu: expected a number"), std::string::npos) << error_of(f);
  f = write("s5.yaml", "name: [unclosed\n");
  EXPECT_NE(error_of(f).find(f + ":2:1: not valid YAML"), std::string::npos) << error_of(f);
  f = write("s6.yaml", kHead);
  EXPECT_NE(error_of(f).find("missing 'robots'"), std::string::npos) << error_of(f);
  EXPECT_EQ(error_of("/nonexistent.yaml"), "/nonexistent.yaml: no such file");
}

}  // namespace
}  // namespace binn::world
