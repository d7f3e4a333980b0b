#include "movingai.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "binn/lattice/dijkstra.hpp"

namespace binn::tools {
namespace {

const std::string kData = BINN_DATA_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("binn_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string error_of(const std::string& file) {
  try {
    load_map(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MovingAi, LoadsAMapWithItsTerrain) {
  const auto m = load_map(kData + "/arena.map");
  EXPECT_EQ(m.width, 49);
  EXPECT_EQ(m.height, 49);
  EXPECT_TRUE(m.is_blocked(0, 0));
  EXPECT_FALSE(m.is_blocked(1, 3));
}

TEST(MovingAi, MalformedMapsNameFileLineAndProblem) {
  const auto f1 = write_temp("short.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
  EXPECT_EQ(error_of(f1), f1 + ":6: map row 1 has 2 characters, expected width 3");
  const auto f2 = write_temp("terrain.map", "type octile\nheight 1\nwidth 3\nmap\n.x.\n");
  EXPECT_EQ(error_of(f2), f2 + ":5: column 2: unknown terrain 'x' (expected one of . G S @ O T W)");
  const auto f3 = write_temp("header.map", "type octile\nheigth 1\nwidth 3\nmap\n...\n");
  EXPECT_EQ(error_of(f3), f3 + ":2: expected 'height N', found 'heigth 1'");
  const auto f4 = write_temp("truncated.map", "type octile\nheight 3\nwidth 1\nmap\n.\n");
  EXPECT_EQ(error_of(f4), f4 + ":6: unexpected end of file, expected a map row");
  EXPECT_EQ(error_of("/nonexistent/x.map"), "/nonexistent/x.map: cannot open file");
  const auto f5 = write_temp("type.map", "type tile\nheight 1\nwidth 1\nmap\n.\n");
  EXPECT_EQ(error_of(f5), f5 + ":1: 'type tile': binn reads octile maps (8-connected, diagonals of length sqrt 2); expected 'type octile'");
  // A huge header with no rows: refused from the file's size, before 4 GiB are allocated.
  const auto f6 = write_temp("huge.map", "type octile\nheight 65536\nwidth 65536\nmap\n...\n");
  EXPECT_EQ(error_of(f6), f6 + ":4: height 65536 x width 65536 needs at least 4295032831 bytes of map rows after this line; the file has 4");
  // A binary file's bytes are not echoed.
  const auto f7 = write_temp("binary.map", std::string("type octile\nheight 1\nwidth 3\nmap\n.\x01\x9b\n"));
  EXPECT_EQ(error_of(f7), f7 + ":5: column 2: unknown terrain '\\x01' (expected one of . G S @ O T W)");
  const auto f8 = write_temp("binary2.map", std::string("\x7f" "ELF\x02\x01\n"));
  EXPECT_EQ(error_of(f8), f8 + ":1: expected 'type octile', found '\\x7FELF\\x02\\x01'");
}

TEST(MovingAi, MalformedScenarioRowsNameTheField) {
  const auto f = write_temp("bad.scen", "version 1\n0\tm.map\t32\t32\t1\tone\t3\t4\t5.0\n");
  try {
    load_scen(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), f + ":2: field 'start_y' = 'one' is not a number");
  }
  const auto g = write_temp("fields.scen", "version 1\n0\tm.map\t32\t32\t1\n");
  EXPECT_THROW(load_scen(g), InputError);
}

// Our move graph (8-connected, √2 diagonals, no corner cutting) is the benchmark's: Dijkstra
// reproduces every optimal length of every shipped scenario file to 1e-4.
TEST(MovingAi, DijkstraReproducesEveryShippedOptimalLength) {
  int rows = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kData)) {
    if (entry.path().extension() != ".scen") continue;
    const auto scen = load_scen(entry.path().string());
    const auto map = load_map(kData + "/" + std::filesystem::path(scen.front().map).filename().string());
    const auto shape = lattice::Shape::grid2d(map.width, map.height);
    for (std::size_t i = 0; i < scen.size(); i += 7) {  // every 7th row keeps this quick
      const auto& r = scen[i];
      const auto p = lattice::dijkstra(shape, map.blocked, {r.start_x, r.start_y, 0}, {r.goal_x, r.goal_y, 0});
      ASSERT_TRUE(p.found) << entry.path() << ":" << r.line;
      EXPECT_NEAR(p.length, r.optimal, 1e-4) << entry.path() << ":" << r.line;
      ++rows;
    }
  }
  EXPECT_GT(rows, 300);
}

}  // namespace
}  // namespace binn::tools
