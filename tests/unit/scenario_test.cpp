#include "binn/world/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <variant>
#include <cstdio>
#include <iterator>
#include <random>
#include <vector>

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

// Moving obstacles and targets: where they are at a time, and precise errors for their keys.
TEST(Scenario, MovingObstaclesAndTargetsFollowTheirPaths) {
  const Scenario s = load_scenario(std::string(BINN_SCENARIOS) + "/moving_obstacle.yaml");
  const auto& o = s.obstacles.at(0);
  ASSERT_TRUE(o.moving());
  EXPECT_DOUBLE_EQ(o.centre().y, 0.8);
  const auto box = std::get<lattice::Polygon>(o.at(2.0));  // 0.5 m/s up: centre (5, 1.8)
  double ymin = 1e9, ymax = -1e9;
  for (const auto& v : box.v) ymin = std::min(ymin, v.y), ymax = std::max(ymax, v.y);
  EXPECT_NEAR(ymin, 1.3, 1e-12);
  EXPECT_NEAR(ymax, 2.3, 1e-12);
  const auto later = std::get<lattice::Polygon>(o.at(17.6 + 2.0));
  EXPECT_NEAR(later.v[0].y, box.v[0].y, 1e-9) << "back and forth over 4.4 m at 0.5 m/s: period 17.6 s";
  const Scenario m = load_scenario(std::string(BINN_SCENARIOS) + "/moving_target.yaml");
  EXPECT_NEAR(m.target("runner").position(5.0).y, 2.5, 1e-12);
  EXPECT_NEAR(m.target("runner").position(100.0).y, 5.0, 1e-12) << "once: stays at the end";

  const std::string robot = "robots:\n  - {id: r1, start: [1, 1], target: g}\n";
  std::string f = write("m1.yaml", kHead + "obstacles:\n  - {id: b, rect: [2, 2, 3, 3], speed: 1}\n" + robot);
  EXPECT_NE(error_of(f).find(f + ":6:"), std::string::npos) << error_of(f);
  EXPECT_NE(error_of(f).find("obstacle 'b'.speed: only with a 'path'"), std::string::npos) << error_of(f);
  f = write("m2.yaml", kHead + "obstacles:\n  - {id: b, rect: [2, 2, 3, 3], path: [[3, 3]], speed: 1, mode: zigzag}\n" + robot);
  EXPECT_NE(error_of(f).find("obstacle 'b'.mode 'zigzag': expected once, loop or back-and-forth"), std::string::npos) << error_of(f);
  f = write("m3.yaml", kHead + "obstacles:\n  - {id: b, circle: [2, 2, 0.5], path: [[3, 3]]}\n" + robot);
  EXPECT_NE(error_of(f).find("missing 'speed'"), std::string::npos) << error_of(f);
  f = write("c1.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, turning_radius: 2}\n");
  EXPECT_NE(error_of(f).find(f + ":6:56: robot 'r1': turning_radius is for cars"), std::string::npos) << error_of(f);
  f = write("c2.yaml", kHead + "robots:\n  - {id: r1, kind: arm, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find("robot.kind 'arm': expected point, holonomic or car"), std::string::npos) << error_of(f);
  f = write("m4.yaml", kHead + "obstacles:\n  - {id: b, circle: [2, 2, 0.5], path: [3, 3], speed: 1}\n" + robot);
  EXPECT_NE(error_of(f).find("path point [x, y]: expected a list of 2 numbers"), std::string::npos) << error_of(f);
}

// 2,000 mutated copies of the shipped scenarios (characters deleted, inserted, replaced;
// lines duplicated, swapped, dropped; truncation), fixed seed: the loader never crashes and
// never throws anything but a ScenarioError that names the file (and, for content, line and
// column).
TEST(Scenario, FuzzedFilesAreRejectedWithAMessageNeverACrash) {
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(BINN_SCENARIOS)) {
    std::ifstream f(e.path());
    seeds.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ASSERT_GE(seeds.size(), 5u);
  std::mt19937 rng(20261213);
  const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \n\t0123456789.eE+-abcxyz_";
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::string file = (std::filesystem::temp_directory_path() / "fuzz.yaml").string();
  int rejected = 0, accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string t = seeds[pick(seeds.size())];
    const int edits = 1 + static_cast<int>(pick(4));
    for (int k = 0; k < edits && !t.empty(); ++k) {
      const std::size_t at = pick(t.size());
      switch (pick(7)) {
        case 0: t.erase(at, 1 + pick(8)); break;
        case 1: t.insert(at, 1, alphabet[pick(alphabet.size())]); break;
        case 2: t[at] = alphabet[pick(alphabet.size())]; break;
        case 3: t.resize(at); break;
        case 4: {  // duplicate a line
          const auto b = t.rfind('\n', at), e = t.find('\n', at);
          const std::string line = t.substr(b == std::string::npos ? 0 : b, e == std::string::npos ? std::string::npos : e - b);
          t.insert(e == std::string::npos ? t.size() : e, line);
          break;
        }
        case 5: {  // a number becomes something else
          const auto d = t.find_first_of("0123456789", at);
          if (d != std::string::npos) t.replace(d, 1, pick(2) ? "-1e999" : "nan");
          break;
        }
        default: {  // drop a line
          const auto b = t.rfind('\n', at), e = t.find('\n', at);
          if (b != std::string::npos && e != std::string::npos) t.erase(b, e - b);
        }
      }
    }
    std::ofstream(file, std::ios::trunc) << t;
    try {
      load_scenario(file);
      ++accepted;
    } catch (const ScenarioError& e) {
      ++rejected;
      const std::string m = e.what();
      ASSERT_EQ(m.rfind(file + ":", 0), 0u) << "the message names the file: " << m << "\n---\n" << t;
      ASSERT_GT(m.size(), file.size() + 8) << m;
    } catch (const std::exception& e) {
      FAIL() << "not a ScenarioError: " << e.what() << "\n---\n" << t;
    }
  }
  EXPECT_GT(rejected, 1000) << "accepted " << accepted;
  std::printf("fuzz: %d rejected with a message, %d still valid\n", rejected, accepted);
}

}  // namespace
}  // namespace binn::world
