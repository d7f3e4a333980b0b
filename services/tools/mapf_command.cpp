#include "mapf_command.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "binn/dds/participant.hpp"
#include "binn/service/files.hpp"
#include "binn/scenario/scenario.hpp"
#include "launch_command.hpp"
#include "movingai.hpp"

namespace binn::tools {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct MapfArgs {
  std::string map, scen, out{"out/mapf"}, profile;
  std::vector<int> agents{8, 16, 32, 64};
  int first_row{1};
  int domain{0};
  double radius{0.2}, speed{1.0}, cell{1.0};
  double real_time{0.0};  ///< > 0: binn launch --real-time FACTOR (default: lockstep)
};

// Bad input: exit 2 with this message.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string fmt2(double v) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << v;
  return o.str();
}

// The instance as a scenario file: the map, a static target at each goal, k point robots.
std::string scenario_yaml(const MapfArgs& a, const GridMap& g, const std::vector<ScenRow>& rows, int k, const std::string& name) {
  const scenario::MapInfo mi{a.map, a.map, g.width, g.height, a.cell, false, {0.0, 0.0}, "", "", 0};
  double longest = 0;
  for (int i = 0; i < k; ++i) longest = std::max(longest, rows[static_cast<std::size_t>(i)].optimal * a.cell);
  std::ostringstream y;
  y.precision(10);
  y << "# binn mapf: " << k << " agents, rows " << a.first_row << "-" << a.first_row + k - 1 << " of " << a.scen << "\n";
  y << "name: " << name << "\n";
  y << "map: {file: " << json(fs::absolute(a.map).string()).dump() << ", cell: " << a.cell << "}\n";
  y << "time: {dt: 0.05, max: " << 4 * longest / a.speed + 30 << "}\n";
  y << "targets:\n";
  for (int i = 0; i < k; ++i) {
    const auto p = mi.centre(rows[static_cast<std::size_t>(i)].goal_x, rows[static_cast<std::size_t>(i)].goal_y);
    y << "  - {id: g" << i + 1 << ", at: [" << p.x << ", " << p.y << "]}\n";
  }
  y << "robots:\n";
  for (int i = 0; i < k; ++i) {
    const auto p = mi.centre(rows[static_cast<std::size_t>(i)].start_x, rows[static_cast<std::size_t>(i)].start_y);
    y << "  - {id: a" << i + 1 << ", radius: " << a.radius << ", start: [" << p.x << ", " << p.y << "], target: g" << i + 1
      << ", speed: " << a.speed << "}\n";
  }
  y << "success: {reach: all, max_collisions: 0, together: true}\n";
  return y.str();
}

double path_length(const json& traj) {
  double len = 0;
  for (std::size_t i = 1; i < traj.size(); ++i)
    len += std::hypot(traj[i][1].get<double>() - traj[i - 1][1].get<double>(), traj[i][2].get<double>() - traj[i - 1][2].get<double>());
  return len;
}

int run(const MapfArgs& a) {
  GridMap g;
  std::vector<ScenRow> all;
  try {
    g = load_map(a.map);
    all = load_scen(a.scen);
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  const int kmax = *std::max_element(a.agents.begin(), a.agents.end());
  const int available = static_cast<int>(all.size()) - (a.first_row - 1);
  if (kmax > available)
    throw UsageError(a.scen + ": --agents " + std::to_string(kmax) + " from row " + std::to_string(a.first_row) + " needs " +
                     std::to_string(kmax) + " rows; the file has " + std::to_string(std::max(0, available)) + " from there");
  std::vector<ScenRow> rows(all.begin() + (a.first_row - 1), all.begin() + (a.first_row - 1) + kmax);
  // Every row of the largest instance (the smaller ones are its first rows) checked up front.
  std::map<std::pair<int, int>, int> starts, goals;
  for (const auto& r : rows) {
    auto cell_ok = [&](int x, int y, const char* what) {
      if (x < 0 || y < 0 || x >= g.width || y >= g.height)
        throw UsageError(a.scen + ":" + std::to_string(r.line) + ": " + what + " (" + std::to_string(x) + ", " + std::to_string(y) +
                         ") is outside the " + std::to_string(g.width) + "x" + std::to_string(g.height) + " map");
      if (g.is_blocked(x, y))
        throw UsageError(a.scen + ":" + std::to_string(r.line) + ": " + what + " (" + std::to_string(x) + ", " + std::to_string(y) +
                         ") is a blocked cell of " + a.map + "; expected a free cell");
    };
    cell_ok(r.start_x, r.start_y, "start");
    cell_ok(r.goal_x, r.goal_y, "goal");
    for (auto* m : {&starts, &goals}) {
      const bool s = m == &starts;
      const auto key = s ? std::pair{r.start_x, r.start_y} : std::pair{r.goal_x, r.goal_y};
      if (const auto it = m->find(key); it != m->end())
        throw UsageError(a.scen + ":" + std::to_string(r.line) + ": two agents " + (s ? "start" : "end") + " on cell (" +
                         std::to_string(key.first) + ", " + std::to_string(key.second) + ") (also line " + std::to_string(it->second) +
                         "); expected one agent per cell");
      (*m)[key] = r.line;
    }
  }
  fs::create_directories(a.out);
  const std::string stem = fs::path(a.scen).stem().string();
  json results = json::array();
  bool all_ok = true;
  std::printf("%-34s %6s %8s %6s %6s %9s %10s %10s %9s %8s\n", "instance", "k", "reached", "r-r", "r-wall", "makespan",
              "mksp/opt", "len/opt", "sim/wall", "MiB/proc");
  for (const int k : a.agents) {
    const std::string name = stem + "-k" + std::to_string(k);
    const std::string dir = (fs::path(a.out) / name).string();
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string file = (fs::path(dir) / "scenario.yaml").string();
    service::write_file_atomically(file, scenario_yaml(a, g, rows, k, name));  // WriteError: exit 3, naming the file
    scenario::load_scenario(file);  // the generated file is valid (or this is a bug: exit 2 says where)
    LaunchOptions lo;
    lo.scenario = file;
    lo.out = dir;
    lo.out_prepared = true;  // made fresh above, with the generated scenario.yaml in it
    lo.domain = a.domain;
    lo.profile = a.profile;
    lo.snapshot_every = 0;
    lo.real_time = a.real_time;
    lo.log = (fs::path(dir) / "log.txt").string();
    lo.pictures = false;
    std::printf("binn mapf: %s: %d agents, world + %d robot processes (log: %s)\n", name.c_str(), k, k, lo.log.c_str());
    std::fflush(stdout);
    const LaunchResult launched = launch_scenario(lo);
    const int code = launched.code;
    if (code == 130) return 130;
    json r{{"instance", name}, {"map", a.map}, {"scen", a.scen}, {"first_row", a.first_row}, {"agents", k}, {"exit", code},
           {"robots_failed_after_end", launched.failed_after_end}};
    const fs::path sum = fs::path(dir) / "summary.json";
    if (!fs::exists(sum)) {
      r["error"] = "no summary.json (see " + lo.log + ")";
      results.push_back(r);
      all_ok = false;
      std::printf("%-34s %6d   no summary: see %s\n", name.c_str(), k, lo.log.c_str());
      continue;
    }
    json s;
    std::ifstream(sum) >> s;
    std::set<std::string> robot_ids;
    for (int i = 0; i < k; ++i) robot_ids.insert("a" + std::to_string(i + 1));
    int rr = 0, rw = 0;
    for (const auto& c : s["collisions"]) (robot_ids.count(c["other"].get<std::string>()) ? rr : rw)++;
    double makespan = 0, sum_len = 0, sum_opt = 0, longest = 0;
    // Together: the run ends when every robot is on its goal at once; its time is the makespan.
    const int reached0 = static_cast<int>(s["reached"].size());
    makespan = reached0 == k ? s["time"].get<double>() : 0.0;
    for (int i = 0; i < k; ++i) {
      const std::string id = "a" + std::to_string(i + 1);
      sum_len += path_length(s["trajectories"][id]);
      sum_opt += rows[static_cast<std::size_t>(i)].optimal * a.cell;
      longest = std::max(longest, rows[static_cast<std::size_t>(i)].optimal * a.cell);
    }
    const int reached = static_cast<int>(s["reached"].size());
    const double wall = s["wall_s"].get<double>(), sim = s["time"].get<double>();
    rusage ru{};
    getrusage(RUSAGE_CHILDREN, &ru);
    const double mib = static_cast<double>(ru.ru_maxrss) / 1024.0;
    const bool ok = code == 0 && reached == k && rr + rw == 0;
    all_ok = all_ok && ok;
    r.update({{"reached", reached}, {"robot_robot_collisions", rr}, {"robot_wall_collisions", rw}, {"makespan_s", makespan},
              {"longest_optimal_m", longest}, {"makespan_over_longest_optimal", longest > 0 ? makespan * a.speed / longest : 0.0},
              {"sum_length_m", sum_len}, {"sum_optimal_m", sum_opt}, {"length_over_optimal", sum_opt > 0 ? sum_len / sum_opt : 0.0},
              {"simulated_s", sim}, {"wall_s", wall}, {"simulated_over_wall", wall > 0 ? sim / wall : 0.0},
              {"max_rss_mib_per_process", mib}, {"success", ok}, {"run_folder", dir},
              {"late_ticks", s.value("late_ticks", json(nullptr))}, {"slipped_ticks", s.value("slipped_ticks", json(nullptr))},
              {"slip_s", s.value("slip_s", json(nullptr))}, {"round_trip_ms", s.value("round_trip_ms", json(nullptr))},
              {"real_time_factor", a.real_time}});
    results.push_back(r);
    std::printf("%-34s %6d %5d/%-3d %5d %6d %8.1fs %10s %10s %9s %8.0f%s\n", name.c_str(), k, reached, k, rr, rw, makespan,
                fmt2(r["makespan_over_longest_optimal"].get<double>()).c_str(), fmt2(r["length_over_optimal"].get<double>()).c_str(),
                fmt2(r["simulated_over_wall"].get<double>()).c_str(), mib, ok ? "" : "  FAILED");
    if (a.real_time > 0 && s.contains("round_trip_ms") && s["round_trip_ms"].is_object())
      std::printf("%-34s %6s   real time x%g: %s late tick(s), the schedule slipped %.2f s at %s tick(s), tick round trip median "
                  "%.1f ms, p99 %.1f ms\n", "", "", a.real_time, s.value("late_ticks", json(0)).dump().c_str(), s.value("slip_s", 0.0),
                  s.value("slipped_ticks", json(0)).dump().c_str(), s["round_trip_ms"].value("median", 0.0), s["round_trip_ms"].value("p99", 0.0));
    if (!launched.failed_after_end.empty())
      std::printf("%-34s %6s   %zu robot process(es) failed after the run's end (log: %s)\n", "", "",
                  launched.failed_after_end.size(), lo.log.c_str());
    std::fflush(stdout);
  }
  const std::string out_json = (fs::path(a.out) / (stem + ".json")).string();
  service::write_file_atomically(out_json, json{{"results", results}}.dump(2) + "\n");
  std::printf("binn mapf: %s: %s\n", out_json.c_str(), all_ok ? "every instance succeeded" : "FAILED");
  return all_ok ? 0 : 1;
}

}  // namespace

void add_mapf_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<MapfArgs>();
  CLI::App* cmd = app.add_subcommand(
      "mapf",
      "Run MovingAI multi-agent instances through the service: the first k rows (from --rows) of a .scen file are k\n"
      "agents; each instance is a scenario (the map's blocked cells as static obstacles, a point robot per row, a\n"
      "static target at its goal, every robot its own binn-robot process) run in lockstep. Prints and writes\n"
      "(DIR/SCEN.json) per instance: reached/k, collisions (robot-robot, robot-wall), makespan, sum of travelled\n"
      "lengths / sum of the rows' optimal lengths, simulated / wall time (docs/multi-robot.md).\n"
      "Exit codes: 0 every instance succeeded (every robot reached, no collision), 1 not, 2 bad input, 3 a DDS or system\n"
      "failure (the message says which), 130 interrupted.");
  cmd->add_option("map", args->map, "MovingAI .map file")->required()->check(CLI::ExistingFile);
  cmd->add_option("scen", args->scen, "MovingAI .scen file (rows of that map)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--agents", args->agents, "agent counts, comma-separated (each an instance)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--rows", args->first_row, "first row of the instance (1 = the file's first row)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", args->out, "folder of the instances' run folders and the JSON table")->capture_default_str();
  cmd->add_option("--domain", args->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--profile", args->profile, binn::dds::kProfileOptionHelp);
  cmd->add_option("--radius", args->radius, "robot radius, m")->check(CLI::Range(0.01, 10.0))->capture_default_str();
  cmd->add_option("--speed", args->speed, "robot speed, m/s")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  cmd->add_option("--cell", args->cell, "metres per map cell")->check(CLI::Range(0.01, 10.0))->capture_default_str();
  cmd->add_option("--real-time", args->real_time,
                  "run each instance in real time at FACTOR x the wall clock instead of lockstep (binn launch --real-time); the "
                  "JSON then has each instance's late ticks, schedule slip (slipped_ticks, slip_s) and tick round trip")
      ->check(CLI::PositiveNumber);
  cmd->callback([args, exit_code]() {
    try {
      *exit_code = run(*args);
    } catch (const UsageError& e) {
      spdlog::error("mapf: {}", e.what());
      *exit_code = 2;
    } catch (const scenario::ScenarioError& e) {
      spdlog::error("mapf: generated scenario: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
