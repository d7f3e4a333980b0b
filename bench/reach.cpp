// Reach at any distance (issue 20 item 3, docs/performance.md "Reach at any distance"): the
// issue's full-size queries, each with the far field (the default) and without it (the thesis'
// landscape as the number type holds it), one plan each, timed. Minutes per row, so not a test:
//   build/bench/binn_reach                 every row below
//   build/bench/binn_reach 2000x2000       rows whose name contains the argument
// Prints one line per run: the lattice, precision, far field on/off, reached, steps,
// iterations, settle and plan time.
#include <chrono>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "binn/lattice/planner.hpp"

using namespace binn::lattice;

namespace {

struct Row {
  std::string name;
  Shape shape;
  Cell start, goal;
  double A;
  Precision precision;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  const Shape big = Shape::grid2d(2000, 2000);
  const Shape holo({Axis{200, 1.0, false}, Axis{200, 1.0, false}, Axis{72, 2 * std::numbers::pi / 72, true}});
  const std::vector<Row> rows = {
      {"2000x2000 double", big, {1999, 1999, 0}, {0, 0, 0}, 10.0, Precision::Double},
      {"2000x2000 float", big, {1999, 1999, 0}, {0, 0, 0}, 10.0, Precision::Float},
      {"200x200x72 float A=50", holo, {199, 199, 36}, {0, 0, 0}, 50.0, Precision::Float},
  };
  for (const auto& row : rows) {
    if (row.name.find(only) == std::string::npos) continue;
    const std::vector<std::uint8_t> free(row.shape.cells(), 0);
    for (const bool far : {true, false}) {
      PlanOptions o;
      o.model.A = row.A;
      o.model.far_field = far;
      o.precision = row.precision;
      const PlanResult r = plan(row.shape, free, row.start, row.goal, o);
      std::printf("%-24s far_field=%-3s reached=%d steps=%d iterations=%d settled=%d settle=%.1f s plan=%.1f s start ln=%.1f\n",
                  row.name.c_str(), far ? "on" : "off", r.reached, r.steps, r.iterations, r.settled, r.settle_ms / 1000,
                  r.plan_ms / 1000, r.start_log_activity);
      std::fflush(stdout);
    }
  }
}
