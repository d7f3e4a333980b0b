#include "plan_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "binn/lattice/arm.hpp"
#include "binn/lattice/cspace.hpp"
#include "binn/lattice/dijkstra.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/planner.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/lattice/threads.hpp"
#include "binn/scenario/scenario.hpp"
#include "movingai.hpp"
#include "render.hpp"

namespace binn::tools {
namespace {

namespace lat = binn::lattice;
using nlohmann::json;

struct PlanArgs {
  std::string map, scen, start, goal, png, precision{"double"}, model{"shunting"};
  std::string robot{"point"}, footprint, links{"1,1.1"};
  scenario::RobotKind kind{scenario::RobotKind::Point};  // --robot, parsed
  std::vector<std::string> obstacles;  // arm: x,y,r discs in metres
  int headings{24}, joint_cells{60};
  double link_radius{0.05};
  lat::CarSpec car;
  bool json_out{false}, quiet{false};
  int max_rows{0};
  double progress_after{2.0};  // a single plan: progress lines on stderr once it has run this long (s)
  lat::PlanOptions opt;
};

lat::Cell parse_xy(const std::string& text, const char* flag) {
  int x = 0, y = 0;
  char comma = 0, extra = 0;
  std::istringstream ss(text);
  if (!(ss >> x >> comma >> y) || comma != ',' || (ss >> extra))
    throw lat::ParameterError(std::string(flag) + " '" + text + "': expected x,y (two integers, e.g. 3,7)");
  return {x, y, 0};
}

std::vector<double> parse_numbers(const std::string& text, const char* flag, std::size_t lo, std::size_t hi,
                                  const char* what) {
  std::vector<double> v;
  std::istringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw lat::ParameterError(std::string(flag) + " '" + text + "': expected " + what);
    }
  }
  if (v.size() < lo || v.size() > hi) throw lat::ParameterError(std::string(flag) + " '" + text + "': expected " + what);
  return v;
}

std::string xy(const lat::Cell& c) { return "(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + ")"; }

json path_json(const std::vector<lat::Cell>& p) {
  json a = json::array();
  for (const auto& c : p) a.push_back({c[0], c[1]});
  return a;
}

std::string model_text(const lat::PlanOptions& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s A=%g B=%g D=%g E=%g mu=%g r0=%g", lat::to_string(o.model.model), o.model.A,
                o.model.B, o.model.D, o.model.E, o.model.mu, o.neighbourhood.r0);
  std::string t = buf;
  char extra[96] = "";
  switch (o.model.model) {
    case lat::Model::Safety:
    case lat::Model::SafetyAdditive: std::snprintf(extra, sizeof extra, " beta=%g sigma=%g", o.model.beta, o.model.sigma); break;
    case lat::Model::Glasius:
    case lat::Model::GlasiusContinuous: std::snprintf(extra, sizeof extra, " gamma=%g", o.model.gamma); break;
    case lat::Model::MaxLateral: std::snprintf(extra, sizeof extra, " lambda=%g", o.model.lambda); break;
    case lat::Model::ShuntingClearance:
      std::snprintf(extra, sizeof extra, " clearance_weight=%g clearance_cap=%d", o.model.clearance_weight, o.model.clearance_cap);
      break;
    case lat::Model::ShuntingMargin:
      std::snprintf(extra, sizeof extra, " margin=%g clearance_cap=%d", o.model.margin, o.model.clearance_cap);
      break;
    default: break;
  }
  return t + extra + (o.model.far_field ? "" : " far_field=off");
}

// A single plan's options with progress lines on stderr: once it has run `progress_after`
// seconds, a line every second while the landscape settles (big maps take minutes).
lat::PlanOptions with_progress(const PlanArgs& a) {
  lat::PlanOptions o = a.opt;
  if (a.quiet) return o;
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(a.progress_after));
  o.on_iteration = [t0, next](int it, int cap, std::size_t changing) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (now < next || changing == 0) return;
    std::fprintf(stderr, "binn plan: settling the landscape: iteration %d of at most %d, %zu neuron(s) still changing, %.1f s\n", it,
                 cap, changing, std::chrono::duration<double>(now - t0).count());
    next = now + std::chrono::seconds(1);
  };
  o.on_presolve_sweep = [t0, next](int sweep, double change) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (now < next) return;
    std::fprintf(stderr, "binn plan: presolving the landscape: sweep %d, largest change %.2g, %.1f s\n", sweep, change,
                 std::chrono::duration<double>(now - t0).count());
    next = now + std::chrono::seconds(1);
  };
  return o;
}

int run_single(const PlanArgs& a) {
  const GridMap m = load_map(a.map);
  const lat::Shape shape = lat::Shape::grid2d(m.width, m.height);
  const lat::Cell s = parse_xy(a.start, "--start"), g = parse_xy(a.goal, "--goal");
  const lat::PlanResult r = lat::plan(shape, m.blocked, s, g, with_progress(a));
  const lat::ShortestPath best = lat::dijkstra(shape, m.blocked, s, g, a.opt.neighbourhood);
  if (!a.png.empty())
    write_plan_png(a.png, m, r.path, s, g, {},
                   fmt::format("{} ({},{}) -> ({},{}): {}, length {:.3f}{}", std::filesystem::path(a.map).filename().string(), s[0], s[1], g[0], g[1],
                               r.reached ? "reached" : "NOT reached", r.length,
                               best.found && best.length > 0 ? fmt::format(" (shortest {:.3f}, ratio {:.4f})", best.length, r.length / best.length) : ""));
  if (a.json_out) {
    json j{{"reached", r.reached}, {"path", path_json(r.path)}, {"length", r.length}, {"steps", r.steps},
           {"settle_ms", r.settle_ms}, {"plan_ms", r.plan_ms}, {"iterations", r.iterations},
           {"presolve_sweeps", r.presolve_sweeps}, {"settled", r.settled}, {"start_activity", r.start_activity},
           {"start_log_activity", std::isfinite(r.start_log_activity) ? json(r.start_log_activity) : json(nullptr)}, {"outcome", r.outcome},
           {"min_clearance", std::isfinite(r.min_clearance) ? json(r.min_clearance) : json(nullptr)},
           {"model", lat::to_string(a.opt.model.model)}};
    if (best.found) j["optimal"] = best.length;
    std::cout << j.dump() << "\n";
  } else {
    std::printf("binn plan: %s (%dx%d), start %s -> goal %s\n", m.file.c_str(), m.width, m.height, xy(s).c_str(),
                xy(g).c_str());
    std::printf("  result     %s: %d steps, length %.3f", r.reached ? "reached" : "NOT reached", r.steps, r.length);
    if (best.found && best.length > 0)
      std::printf(" (shortest %.3f, ratio %.4f)", best.length, r.length / best.length);
    else if (!best.found)
      std::printf(" (no path exists)");
    std::printf("\n");
    if (!r.reached) std::printf("  outcome    %s\n", r.outcome.c_str());
    if (std::isfinite(r.min_clearance))
      std::printf("  clearance  %.3f cells (nearest obstacle cell along the path)\n", r.min_clearance);
    else
      std::printf("  clearance  no obstacle on the map\n");
    // Below the number type's range the far field carries the start's activity as a logarithm.
    const std::string at_start = r.start_activity == 0.0 && std::isfinite(r.start_log_activity)
                                     ? fmt::format("e^{:.1f} (far field)", r.start_log_activity)
                                     : fmt::format("{:.3g}", r.start_activity);
    const std::string presolved = r.presolve_sweeps > 0 ? fmt::format("{} presolve sweeps and ", r.presolve_sweeps) : "";
    std::printf("  landscape  %s in %s%d iterations, %.1f ms (%s, %s), activity at start %s\n",
                r.settled ? "settled" : "NOT settled", presolved.c_str(), r.iterations, r.settle_ms, a.precision.c_str(),
                model_text(a.opt).c_str(), at_start.c_str());
    std::printf("  total      %.1f ms\n", r.plan_ms);
    if (!a.png.empty()) std::printf("  picture    %s\n", a.png.c_str());
  }
  return r.reached ? 0 : 1;
}

std::string config_text(const lat::Cell& c, int axes) {
  std::string t = "(" + std::to_string(c[0]) + "," + std::to_string(c[1]);
  if (axes == 3) t += "," + std::to_string(c[2]);
  return t + ")";
}

// Robots with a configuration space: holonomic x,y,θ and the car on a map (its cells are
// obstacle squares, rasterised for the footprint), the two-link arm in joint space.
int run_kind(const PlanArgs& a) {
  lat::PlanOptions opt = a.opt;
  lat::Shape shape = lat::Shape::grid2d(1, 1);
  std::vector<std::uint8_t> blocked;
  lat::Cell s{}, g{};
  json extra;
  const GridMap* map_ptr = nullptr;
  GridMap m;
  if (a.kind == scenario::RobotKind::Arm) {
    if (!a.map.empty()) throw lat::ParameterError("--robot arm plans in joint space: give --obstacle x,y,r, not a map");
    const auto l = parse_numbers(a.links, "--links", 2, 2, "l1,l2 (metres)");
    lat::ArmSpec arm{l[0], l[1], a.link_radius, {0, 0}};
    shape = lat::arm_lattice(a.joint_cells);
    std::vector<lat::Circle> obs;
    for (const auto& o : a.obstacles) {
      const auto v = parse_numbers(o, "--obstacle", 3, 3, "x,y,r (metres, r >= 0)");
      if (v[2] < 0) throw lat::ParameterError("--obstacle '" + o + "': radius must be >= 0");
      obs.push_back({{v[0], v[1]}, v[2]});
    }
    blocked = lat::arm_cspace(shape, arm, obs);
    const double cell_deg = 360.0 / a.joint_cells;
    auto joint = [&](const std::string& text, const char* flag) {
      const auto v = parse_numbers(text, flag, 2, 2, "theta1,theta2 in degrees");
      auto idx = [&](double deg) {
        const double q = std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0) / cell_deg;
        return static_cast<int>(std::lround(q)) % a.joint_cells;
      };
      return lat::Cell{idx(v[0]), idx(v[1]), 0};
    };
    s = joint(a.start, "--start");
    g = joint(a.goal, "--goal");
    extra["joint_step_deg"] = cell_deg;
  } else {
    m = load_map(a.map);
    map_ptr = &m;
    const bool car = a.kind == scenario::RobotKind::Car;
    shape = lat::Shape({lat::Axis{m.width, 1.0, false}, lat::Axis{m.height, 1.0, false},
                        lat::Axis{a.headings, 2 * std::numbers::pi / a.headings, true}});
    std::vector<double> fp = car ? std::vector<double>{-0.5, -0.6, 2.5, 0.6} : std::vector<double>{-1.0, -0.4, 1.0, 0.4};
    if (!a.footprint.empty()) fp = parse_numbers(a.footprint, "--footprint", 4, 4, "x0,y0,x1,y1 (cells, robot frame)");
    if (!(fp[0] < fp[2] && fp[1] < fp[3]))
      throw lat::ParameterError("--footprint: need x0 < x1 and y0 < y1 (a rectangle in the robot frame)");
    lat::CSpace cs(shape, lat::rectangle(fp[0], fp[1], fp[2], fp[3]));
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x)
        if (m.is_blocked(x, y)) cs.add(lat::cell_square(x, y));
    blocked.assign(cs.blocked().begin(), cs.blocked().end());
    auto pose = [&](const std::string& text, const char* flag) {
      const auto v = parse_numbers(text, flag, 3, 3, "x,y,k (cells and heading bin)");
      return lat::Cell{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2])};
    };
    s = pose(a.start, "--start");
    g = pose(a.goal, "--goal");
    if (car) opt.car = a.car;
    extra["footprint"] = fp;
    extra["headings"] = a.headings;
    if (car) extra["turning_radius"] = a.car.turning_radius;
  }
  for (const auto& [name, c] : {std::pair{"start", s}, std::pair{"goal", g}})
    if (shape.contains(c) && blocked[lat::Indexer(shape).index(c)])
      throw lat::ParameterError(std::string(name) + " " + config_text(c, shape.axes()) +
                                " is a forbidden configuration: the robot would overlap an obstacle");
  opt.on_iteration = with_progress(a).on_iteration;
  const lat::PlanResult r = lat::plan(shape, blocked, s, g, opt);
  const lat::ShortestPath best = opt.car ? lat::dijkstra(shape, blocked, s, g, lat::Neighbourhood::car(shape, *opt.car))
                                         : lat::dijkstra(shape, blocked, s, g, opt.neighbourhood);
  if (!a.png.empty()) {
    if (!map_ptr) throw lat::ParameterError("--png draws a map: not available for --robot arm");
    const auto fp = extra["footprint"].get<std::vector<double>>();
    const PlanBody body{fp[0], fp[1], fp[2], fp[3], a.headings};
    write_plan_png(a.png, *map_ptr, r.path, s, g, {},
                   fmt::format("{} robot {} -> {}: {}, length {:.3f}{}", a.robot, config_text(s, shape.axes()), config_text(g, shape.axes()),
                               r.reached ? "reached" : "NOT reached", r.length,
                               best.found && best.length > 0 ? fmt::format(" (shortest {:.3f}, ratio {:.4f})", best.length, r.length / best.length) : ""),
                   &body);
  }
  json path = json::array();
  for (const auto& c : r.path) {
    if (a.kind == scenario::RobotKind::Arm)
      path.push_back({c[0] * extra["joint_step_deg"].get<double>(), c[1] * extra["joint_step_deg"].get<double>()});
    else
      path.push_back({c[0], c[1], c[2]});
  }
  if (a.json_out) {
    json j{{"robot", a.robot}, {"reached", r.reached}, {"path", path}, {"length", r.length}, {"steps", r.steps},
           {"settle_ms", r.settle_ms}, {"plan_ms", r.plan_ms}, {"iterations", r.iterations}, {"settled", r.settled},
           {"outcome", r.outcome}, {"model", lat::to_string(opt.model.model)}, {"A", opt.model.A}};
    j.update(extra);
    if (best.found) j["optimal"] = best.length;
    std::cout << j.dump() << "\n";
  } else {
    std::printf("binn plan: %s robot, %s lattice, start %s -> goal %s\n", a.robot.c_str(), shape.describe().c_str(),
                config_text(s, shape.axes()).c_str(), config_text(g, shape.axes()).c_str());
    std::printf("  result     %s: %d steps, length %.3f", r.reached ? "reached" : "NOT reached", r.steps, r.length);
    if (best.found && best.length > 0) std::printf(" (shortest %.3f)", best.length);
    std::printf("\n");
    if (!r.reached) std::printf("  outcome    %s\n", r.outcome.c_str());
    std::printf("  landscape  %s in %d iterations, %.1f ms (%s)\n", r.settled ? "settled" : "NOT settled", r.iterations,
                r.settle_ms, model_text(opt).c_str());
    if (!a.png.empty()) std::printf("  picture    %s\n", a.png.c_str());
  }
  return r.reached ? 0 : 1;
}

int run_scen(const PlanArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto rows = load_scen(a.scen);
  if (a.max_rows > 0 && static_cast<int>(rows.size()) > a.max_rows) rows.resize(a.max_rows);
  std::map<std::string, GridMap> maps;
  auto map_for = [&](const ScenRow& r) -> const GridMap& {
    // The map column may carry the benchmark's folder (maps/dao/arena.map): try it as written
    // next to the .scen file, then its file name alone.
    const auto dir = std::filesystem::path(a.scen).parent_path();
    std::string file = a.map;
    if (file.empty()) {
      file = (dir / r.map).string();
      if (!std::filesystem::exists(file) && std::filesystem::exists(dir / std::filesystem::path(r.map).filename()))
        file = (dir / std::filesystem::path(r.map).filename()).string();
    }
    auto it = maps.find(file);
    if (it == maps.end()) it = maps.emplace(file, load_map(file)).first;
    const GridMap& m = it->second;
    if (m.width != r.width || m.height != r.height)
      throw InputError(a.scen + ":" + std::to_string(r.line) + ": row says the map is " + std::to_string(r.width) +
                       "x" + std::to_string(r.height) + " but " + file + " is " + std::to_string(m.width) + "x" +
                       std::to_string(m.height));
    return m;
  };
  for (const auto& r : rows) {  // validate every row before planning any
    const GridMap& m = map_for(r);
    for (const auto& [name, x, y] : {std::tuple{"start", r.start_x, r.start_y}, std::tuple{"goal", r.goal_x, r.goal_y}}) {
      const std::string where = a.scen + ":" + std::to_string(r.line) + ": " + name + " (" + std::to_string(x) + "," +
                                std::to_string(y) + ")";
      if (x < 0 || y < 0 || x >= m.width || y >= m.height) throw InputError(where + " is outside the map");
      if (m.is_blocked(x, y)) throw InputError(where + " is blocked in " + m.file);
    }
  }
  json results = json::array();
  std::vector<double> ratios, clearances, mean_clearances, widest;  // of the reached rows (clearance: where the map has an obstacle)
  int reached = 0;
  struct MapClearance {
    std::vector<double> clearance;
    lat::Neighbourhood nb;
  };
  std::map<const GridMap*, MapClearance> map_clearance;  // per map, once
  auto last_progress = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ScenRow& row = rows[i];
    const GridMap& m = map_for(row);
    const lat::Shape shape = lat::Shape::grid2d(m.width, m.height);
    const lat::PlanResult r = lat::plan(shape, m.blocked, {row.start_x, row.start_y, 0},
                                        {row.goal_x, row.goal_y, 0}, a.opt);
    const double ratio = row.optimal > 0 ? r.length / row.optimal : 1.0;
    double best = std::numeric_limits<double>::infinity();  // the widest path's minimum clearance
    if (r.reached && std::isfinite(r.min_clearance)) {
      auto it = map_clearance.find(&m);
      if (it == map_clearance.end())
        it = map_clearance.emplace(&m, MapClearance{lat::clearances(shape, m.blocked), lat::Neighbourhood(shape, a.opt.neighbourhood)}).first;
      best = lat::widest_clearance(shape, m.blocked, it->second.clearance, {row.start_x, row.start_y, 0},
                                   {row.goal_x, row.goal_y, 0}, it->second.nb);
    }
    if (r.reached) {
      ++reached;
      ratios.push_back(ratio);
      if (std::isfinite(r.min_clearance)) {
        clearances.push_back(r.min_clearance);
        mean_clearances.push_back(r.mean_clearance);
        widest.push_back(best);
      }
    }
    json j{{"row", i + 1}, {"line", row.line}, {"reached", r.reached}, {"length", r.length},
           {"optimal", row.optimal}, {"ratio", r.reached ? json(ratio) : json(nullptr)},
           {"min_clearance", std::isfinite(r.min_clearance) ? json(r.min_clearance) : json(nullptr)},
           {"mean_clearance", std::isfinite(r.min_clearance) ? json(r.mean_clearance) : json(nullptr)},
           {"widest_clearance", std::isfinite(best) ? json(best) : json(nullptr)}};
    if (!r.reached) j["outcome"] = r.outcome;
    results.push_back(j);
    if (!a.json_out)
      std::printf("  row %4zu  %-8s length %9.3f  optimal %9.3f  ratio %.4f%s\n", i + 1, r.reached ? "reached" : "FAILED",
                  r.length, row.optimal, ratio, r.reached ? "" : ("  " + r.outcome).c_str());
    const auto now = std::chrono::steady_clock::now();
    if (!a.quiet && a.json_out && now - last_progress > std::chrono::seconds(2)) {
      std::fprintf(stderr, "binn plan: %zu/%zu rows, %d reached\n", i + 1, rows.size(), reached);
      last_progress = now;
    }
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double rate = rows.empty() ? 0.0 : static_cast<double>(reached) / static_cast<double>(rows.size());
  json summary{{"rows", rows.size()},
               {"success_rate", rate},
               {"median_ratio", lat::percentile(ratios, 0.5)},
               {"p95_ratio", lat::percentile(ratios, 0.95)},
               {"p99_ratio", lat::percentile(ratios, 0.99)},
               {"max_ratio", ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end())},
               {"median_clearance", clearances.empty() ? json(nullptr) : json(lat::percentile(clearances, 0.5))},
               {"min_clearance", clearances.empty() ? json(nullptr) : json(*std::min_element(clearances.begin(), clearances.end()))},
               {"median_mean_clearance", clearances.empty() ? json(nullptr) : json(lat::percentile(mean_clearances, 0.5))},
               {"median_widest_clearance", clearances.empty() ? json(nullptr) : json(lat::percentile(widest, 0.5))},
               {"total_ms", total_ms}};
  if (a.json_out) {
    std::cout << json{{"scen", a.scen}, {"results", results}, {"summary", summary}}.dump() << "\n";
  } else {
    char clear_text[160] = "";
    if (!clearances.empty())
      std::snprintf(clear_text, sizeof clear_text,
                    ", clearance median %.3f min %.3f (the widest path's: median %.3f; along the path: median %.3f)",
                    lat::percentile(clearances, 0.5), *std::min_element(clearances.begin(), clearances.end()),
                    lat::percentile(widest, 0.5), lat::percentile(mean_clearances, 0.5));
    std::printf("binn plan: %s: %zu rows, success %.1f %%, ratio median %.4f p95 %.4f p99 %.4f max %.4f%s, %.0f ms (%s, %s)\n",
                a.scen.c_str(), rows.size(), 100.0 * rate, summary["median_ratio"].get<double>(),
                summary["p95_ratio"].get<double>(), summary["p99_ratio"].get<double>(),
                summary["max_ratio"].get<double>(), clear_text, total_ms, a.precision.c_str(), model_text(a.opt).c_str());
  }
  return reached == static_cast<int>(rows.size()) ? 0 : 1;
}

}  // namespace

void add_plan_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan on a MovingAI .map with a neural lattice (no DDS): one query (--start/--goal) "
      "or every row of a MovingAI .scen file (--scen).\n"
      "Exit codes: 0 reached (every row with --scen), 1 not reached, 2 bad input or usage, 3 a system failure (the message\n"
      "says which).");
  auto& pa = *args;
  auto& o = pa.opt;
  cmd->add_option("map", pa.map, "MovingAI .map file (with --scen: default is the map named in each row, "
                                "next to the .scen file)");
  cmd->add_option("--start", pa.start,
                  "start: x,y (point; x = column, y = row, 0,0 top-left), x,y,k (holonomic, car: heading bin k), "
                  "theta1,theta2 in degrees (arm)");
  cmd->add_option("--goal", pa.goal, "goal, as --start");
  cmd->add_option("--robot", pa.robot,
                  "robot kind: point (x,y), holonomic (x,y,heading with a footprint, ch. 4), car (nonholonomic, "
                  "six motion primitives, ch. 5), arm (two-link arm in joint space, ch. 3.3)")
      ->check(CLI::IsMember({"point", "holonomic", "car", "arm"}))
      ->capture_default_str();
  cmd->add_option("--footprint", pa.footprint,
                  "holonomic/car: rectangle x0,y0,x1,y1 in the robot frame (cells; base point at 0,0, heading +x); "
                  "default -1,-0.4,1,0.4 (holonomic), -0.5,-0.6,2.5,0.6 (car)");
  cmd->add_option("--headings", pa.headings, "holonomic/car: heading bins")->check(CLI::Range(4, 360))->capture_default_str();
  cmd->add_option("--turning-radius", pa.car.turning_radius, "car: minimum turning radius in cells (docs/cspace.md)")
      ->capture_default_str();
  cmd->add_option("--links", pa.links, "arm: link lengths l1,l2 (metres)")->capture_default_str();
  cmd->add_option("--link-radius", pa.link_radius, "arm: half the links' width (metres)")->capture_default_str();
  cmd->add_option("--obstacle", pa.obstacles, "arm: a disc obstacle x,y,r in metres (repeatable)");
  cmd->add_option("--joint-cells", pa.joint_cells, "arm: cells per joint axis (360/n degrees each)")
      ->check(CLI::Range(8, 3600))
      ->capture_default_str();
  cmd->add_option("--scen", pa.scen, "MovingAI .scen file: plan every row");
  cmd->add_option("--rows", pa.max_rows, "with --scen: only the first N rows (0 = all)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", pa.json_out, "machine-readable JSON on stdout");
  cmd->add_option("--png", pa.png, "write a picture of the path to this PNG file (single query)");
  cmd->add_flag("--quiet", pa.quiet, "no progress lines on stderr");
  cmd->add_option("--progress-after", pa.progress_after,
                  "a single query: progress lines on stderr (every second) once the landscape has settled this many seconds "
                  "without being done; 0: from the first iteration")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string model_help = "neural model (docs/models.md):";
  for (const auto& m : lat::models()) model_help += std::string("\n  ") + m.name + " " + m.equation + ": " + m.summary;
  cmd->add_option("--model", pa.model, model_help)->capture_default_str();
  CLI::Option* a_opt = cmd->add_option("-A,--A", o.model.A,
                                       "passive decay rate A, eq. (2.7); holonomic robots and cars default to 50, as in scenarios "
                                       "(A = 10 saturates with a holonomic robot's 26 neighbours; docs/cspace.md)")
                           ->capture_default_str();
  cmd->add_option("-B,--B", o.model.B, "upper activity bound B")->capture_default_str();
  cmd->add_option("-D,--D", o.model.D, "lower activity bound -D")->capture_default_str();
  cmd->add_option("-E,--E", o.model.E, "external input E of targets (+E) and obstacles (-E), eq. (2.4)")->capture_default_str();
  cmd->add_option("--mu", o.model.mu, "lateral weight scale mu, w = mu/d, eq. (2.6)")->capture_default_str();
  cmd->add_option("--beta", o.model.beta, "safety models: inhibitory weight ratio beta in [0,1], v = beta*w, eq. (3.3)")
      ->capture_default_str();
  cmd->add_option("--sigma", o.model.sigma, "safety models: inhibitory threshold sigma in [-10,0], eq. (3.4)")
      ->capture_default_str();
  cmd->add_option("--gamma", o.model.gamma, "glasius, glasius-continuous: slope gamma in (0,1] of g, eq. (2.35)")->capture_default_str();
  cmd->add_option("--lambda", o.model.lambda, "max-lateral: decay per unit path length, w = exp(-lambda*d)")
      ->capture_default_str();
  cmd->add_option("--clearance-weight", o.model.clearance_weight,
                  "shunting-clearance: weight of a cell of clearance in the next move, in units of ln(activity), in [0,100]")
      ->capture_default_str();
  cmd->add_option("--clearance-cap", o.model.clearance_cap,
                  "shunting-clearance, shunting-margin: clearance (cells) beyond which more does not count, in [1,1000]")
      ->capture_default_str();
  cmd->add_option("--margin", o.model.margin,
                  "shunting-margin: share of a cell's lateral excitation that inhibits it where it touches an obstacle, "
                  "falling to 0 beyond clearance-cap cells, in [0,0.99]")
      ->capture_default_str();
  cmd->add_option("--r0", o.neighbourhood.r0, "receptive-field radius r0 in cells, eq. (2.6)")->capture_default_str();
  cmd->add_flag("--corner-cutting", o.neighbourhood.corner_cutting,
                "allow diagonal moves (and connections) past a blocked side cell");
  cmd->add_flag_callback("--no-far-field", [&o]() { o.model.far_field = false; },
                         "the thesis' landscape as the number type holds it: no far field, so the activity underflows to 0 "
                         "some hundreds (double) or tens (float) of cells from the target (docs/numerics.md)");
  cmd->add_flag_callback("--no-presolve", [&o]() { o.presolve = false; },
                         "settle by Jacobi iterations from rest only (the thesis' settle): no label-setting pass and "
                         "ordered sweeps first (double, point robot, shunting model: docs/performance.md)");
  cmd->add_flag("--allow-supercritical", o.model.allow_supercritical,
                "accept a gain >= 1 (e.g. B*mu*sum(1/d)/A; activity saturates; for reproducing the thesis' failures)");
  cmd->add_option("--precision", pa.precision, "activity number type: double or float (see docs/numerics.md)")
      ->capture_default_str();
  cmd->add_option("--tolerance", o.tolerance, "settled when no neuron changes by more than this fraction")
      ->capture_default_str();
  cmd->add_option("--max-iterations", o.max_iterations, "cap on settling iterations (0 = 20 x (width+height) + 100)")
      ->capture_default_str();
  cmd->add_option("--threads", o.threads, "worker threads for the lattice update, and (2 or more) two for the presolve and the clearance where a second core is free (capped at this computer's cores, with a warning)")->capture_default_str();
  cmd->callback([args, exit_code, a_opt]() {
    auto& a = *args;
    a.kind = *scenario::parse_robot_kind(a.robot);  // one of them: --robot's check
    if (scenario::has_heading(a.kind) && a_opt->count() == 0) a.opt.model.A = lattice::kHeadingLatticeA;
    const bool single = !a.start.empty() || !a.goal.empty();
    if (single == !a.scen.empty())
      throw CLI::ValidationError("plan", "give either --start and --goal, or --scen (not both)");
    if (single && (a.start.empty() || a.goal.empty()))
      throw CLI::ValidationError("plan", "--start and --goal go together");
    if (single && a.map.empty() && a.kind != scenario::RobotKind::Arm)
      throw CLI::ValidationError("plan", "a map file is required with --start/--goal");
    if (!single && a.kind != scenario::RobotKind::Point) throw CLI::ValidationError("plan", "--scen plans point robots only");
    if (!a.png.empty() && !single) throw CLI::ValidationError("plan", "--png needs a single query (--start/--goal)");
    if (a.opt.threads >= 1 && a.opt.threads <= 1024) {  // outside: PlanOptions::validate() says why
      const auto tc = lat::cap_threads(a.opt.threads);
      if (!tc.warning.empty()) spdlog::warn("plan: {}", tc.warning);
      a.opt.threads = tc.threads;
    }
    try {
      a.opt.precision = lat::precision_from_string(a.precision);
      a.opt.model.model = lat::model_from_string(a.model);
      *exit_code = !single ? run_scen(a) : (a.kind == scenario::RobotKind::Point ? run_single(a) : run_kind(a));
    } catch (const lat::ParameterError& e) {
      spdlog::error("plan: {}", e.what());
      *exit_code = 2;
    } catch (const InputError& e) {
      spdlog::error("plan: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
