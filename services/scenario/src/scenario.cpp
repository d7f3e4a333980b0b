#include "binn/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <type_traits>
#include <variant>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <map>
#include <set>

#include "binn/lattice/error.hpp"
#include "binn/scenario/movingai.hpp"
#include "binn/scenario/occupancy_map.hpp"
#include "yaml_input.hpp"

namespace binn::scenario {
namespace {

struct Ctx : detail::YamlInput<ScenarioError> {
  /// An id: 1-64 characters of letters, digits, '_', '-' and '.', not starting with '.' or '-'
  /// (ids name files in run folders and are DDS keys).
  std::string id(const YAML::Node& n, const std::string& what) const {
    const auto v = text(n, what);
    if (v.empty()) fail(n, what + ": empty; expected 1-64 letters, digits, '_', '-' or '.'");
    if (v.size() > 64) fail(n, what + ": " + std::to_string(v.size()) + " characters; expected at most 64");
    for (const char ch : v)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
        fail(n, what + " '" + v + "': the character '" + std::string(1, ch) +
                    "' cannot be in an id (ids name files); expected letters, digits, '_', '-' or '.'");
    if (v[0] == '.' || v[0] == '-') fail(n, what + " '" + v + "': expected a letter, digit or '_' first");
    return v;
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& what, std::size_t count) const {
    if (!n.IsSequence() || n.size() != count) fail(n, what + ": expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& x : n) v.push_back(number(x, what, -1e6, 1e6));
    return v;
  }
  YAML::Node required(const YAML::Node& n, const char* key, const std::string& where) const {
    if (!n[key]) fail(n, where + ": missing '" + key + "'");
    return n[key];
  }
};

}  // namespace

lattice::Vec2 ScenarioObstacle::centre() const {
  if (const auto* c = std::get_if<lattice::Circle>(&shape)) return c->c;
  const auto& v = std::get<lattice::Polygon>(shape).v;
  lattice::Vec2 m{0, 0};
  for (const auto& p : v) m = {m.x + p.x / static_cast<double>(v.size()), m.y + p.y / static_cast<double>(v.size())};
  return m;
}

lattice::Obstacle ScenarioObstacle::at(double t) const {
  if (!motion) return shape;
  const auto p = motion->at(t);
  const lattice::Vec2 c0 = centre(), d{p[0] - c0.x, p[1] - c0.y};
  if (const auto* c = std::get_if<lattice::Circle>(&shape)) return lattice::Circle{{c->c.x + d.x, c->c.y + d.y}, c->r};
  lattice::Polygon q = std::get<lattice::Polygon>(shape);
  for (auto& v : q.v) v = {v.x + d.x, v.y + d.y};
  return q;
}

lattice::Vec2 ScenarioTarget::position(double t) const {
  if (!motion) return at;
  const auto p = motion->at(t);
  return {p[0], p[1]};
}

std::string Region::str() const {
  char b[128];
  std::snprintf(b, sizeof b, "[%g, %g, %g, %g]", x0, y0, x1, y1);
  return b;
}

namespace {

std::string time_of(const RunRecord& run, std::size_t i) {
  const double t = i < run.reached_at.size() ? run.reached_at[i] : -1.0;
  char b[64];
  if (t < 0) return std::string("never reached");
  std::snprintf(b, sizeof b, "reached at %.2f s", t);
  return std::string(b);
}

// One claim of `expect` against robot i's run: whether it held, and what was measured.
std::pair<bool, std::string> evaluate(const Expectation& x, std::size_t i, const RunRecord& run) {
  const auto& tr = i < run.trajectories.size() ? run.trajectories[i] : std::vector<std::array<double, 4>>{};
  double length = 0.0;
  bool inside = false;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    if (k) length += std::hypot(tr[k][1] - tr[k - 1][1], tr[k][2] - tr[k - 1][2]);
    inside = inside || x.region.contains({tr[k][1], tr[k][2]});
  }
  char len[64];
  std::snprintf(len, sizeof len, "path %.2f m", length);
  const bool reached = i < run.reached_at.size() && run.reached_at[i] >= 0;
  switch (x.kind) {
    case Expectation::Kind::Passes: return {inside, inside ? "it did" : "it never did"};
    case Expectation::Kind::Avoids: return {!inside, inside ? "it did enter" : "it never did"};
    case Expectation::Kind::EndsIn: {
      if (tr.empty()) return {false, "no trajectory"};
      char b[96];
      std::snprintf(b, sizeof b, "it ended at (%.2f, %.2f)", tr.back()[1], tr.back()[2]);
      return {x.region.contains({tr.back()[1], tr.back()[2]}), b};
    }
    case Expectation::Kind::PathLongerThan: return {length > x.value, len};
    case Expectation::Kind::PathShorterThan: return {length < x.value, len};
    case Expectation::Kind::ClearanceAbove:
    case Expectation::Kind::ClearanceBelow: {
      const double cl = i < run.clearance.size() ? run.clearance[i] : std::numeric_limits<double>::infinity();
      char b[64];
      std::snprintf(b, sizeof b, "least clearance %.3f m", cl);
      return {x.kind == Expectation::Kind::ClearanceAbove ? cl > x.value : cl < x.value, b};
    }
    case Expectation::Kind::Reaches: return {reached, time_of(run, i)};
    case Expectation::Kind::DoesNotReach: return {!reached, time_of(run, i)};
    case Expectation::Kind::Catches:
    case Expectation::Kind::CatchesFirst: {
      const auto& got = i < run.caught.size() ? run.caught[i] : std::vector<std::string>{};
      std::string list;
      for (const auto& g : got) list += (list.empty() ? "" : ", ") + g;
      return {x.kind == Expectation::Kind::Catches ? std::find(got.begin(), got.end(), x.target) != got.end()
                                                   : !got.empty() && got.front() == x.target,
              got.empty() ? "caught nothing" : "caught " + list};
    }
    case Expectation::Kind::Primitives: {
      // A car: every command one of its motion primitives (the world refuses any other and
      // counts it), and the body's motion a car's: no sideways motion, no turn tighter than its
      // radius.
      const int refused = i < run.refused.size() ? run.refused[i] : 0;
      double sideways = 0.0, tightest = 1e300;
      for (std::size_t k = 1; k < tr.size(); ++k) {
        const double dx = tr[k][1] - tr[k - 1][1], dy = tr[k][2] - tr[k - 1][2], th = tr[k - 1][3];
        const double dth = std::abs(std::remainder(tr[k][3] - th, 2 * std::numbers::pi)), ds = std::hypot(dx, dy);
        sideways = std::max(sideways, std::abs(-dx * std::sin(th) + dy * std::cos(th)));
        if (dth > 1e-6) tightest = std::min(tightest, ds / dth);
      }
      char b[160];
      if (tightest > 1e299) std::snprintf(b, sizeof b, "%d command(s) not a motion primitive, sideways at most %.2g m per tick, never turned", refused, sideways);
      else std::snprintf(b, sizeof b, "%d command(s) not a motion primitive, sideways at most %.2g m per tick, tightest turn %.2f m", refused, sideways, tightest);
      return {refused == 0 && sideways < 1e-3 && tightest >= 0.99 * x.value, b};
    }
    case Expectation::Kind::ReachesWithin: {
      const double t = i < run.reached_at.size() ? run.reached_at[i] : -1.0;
      return {t >= x.value && t <= x.value2, time_of(run, i)};
    }
  }
  return {false, "unknown claim"};
}

}  // namespace

Verdict judge(const Scenario& s, const RunRecord& run) {
  Verdict v;
  auto idx = [&](const std::string& id) {
    for (std::size_t i = 0; i < s.robots.size(); ++i)
      if (s.robots[i].id == id) return i;
    return s.robots.size();
  };
  auto reached = [&](std::size_t i) {
    const double t = i < run.reached_at.size() ? run.reached_at[i] : -1.0;
    return t >= 0.0 && (!s.success.by || t <= *s.success.by);
  };
  using Status = Check::Status;
  auto check = [](std::string what, bool held, std::string detail) {
    Check c;
    c.what = std::move(what), c.status = held ? Status::Passed : Status::Failed, c.detail = std::move(detail);
    return c;
  };
  const std::string by = s.success.by ? " by " + Ctx::fmt(*s.success.by) + " s" : "";
  switch (s.success.reach) {
    case SuccessCriteria::Reach::All:
      for (std::size_t i = 0; i < s.robots.size(); ++i)
        v.checks.push_back(check(s.robots[i].id + " reaches its target" + by, reached(i), time_of(run, i)));
      break;
    case SuccessCriteria::Reach::Listed:
      for (const auto& id : s.success.robots)
        v.checks.push_back(check(id + " reaches its target" + by, reached(idx(id)), time_of(run, idx(id))));
      break;
    case SuccessCriteria::Reach::None: break;
  }
  v.checks.push_back(check("at most " + std::to_string(s.success.max_collisions) + " collision(s)",
                           run.collisions <= static_cast<std::size_t>(s.success.max_collisions),
                           std::to_string(run.collisions) + " collision(s)"));
  for (const auto& x : s.expect) {
    const std::size_t i = idx(x.robot);
    const auto [held, detail] = evaluate(x, i, run);
    Check ch = check(x.text, held, detail);
    if (x.thesis) {
      // A deviation: binn's claim must hold, and the thesis' must not: if it does, binn now
      // reproduces the thesis and the file (and docs/reproduction.md) say otherwise.
      const auto [thesis_holds, thesis_detail] = evaluate(*x.thesis, i, run);
      ch.thesis = x.thesis->text;
      ch.why = x.why;
      if (held && thesis_holds) {
        ch.status = Status::Failed;
        ch.detail += "; but the thesis' claim '" + x.thesis->text + "' holds now (" + thesis_detail +
                     "): drop the deviation and update docs/reproduction.md";
      } else if (held) {
        ch.status = Status::Deviation;
        ch.detail += "; the thesis: " + x.thesis->text + " (" + thesis_detail + ")";
        ++v.deviations;
      }
    }
    v.checks.push_back(ch);
  }
  v.success = std::all_of(v.checks.begin(), v.checks.end(), [](const Check& c) { return c.held(); });
  return v;
}

const char* kind_name(RobotKind k) {
  switch (k) {
    case RobotKind::Point: return "point";
    case RobotKind::Holonomic: return "holonomic";
    case RobotKind::Car: return "car";
    case RobotKind::Arm: return "arm";
  }
  return "point";
}

std::optional<RobotKind> parse_robot_kind(const std::string& word) {
  for (const RobotKind k : {RobotKind::Point, RobotKind::Holonomic, RobotKind::Car, RobotKind::Arm})
    if (word == kind_name(k)) return k;
  return std::nullopt;
}

const ScenarioRobot& Scenario::robot(const std::string& id) const {
  for (const auto& r : robots)
    if (r.id == id) return r;
  throw ScenarioError(file + ": no robot '" + id + "'");
}

const ScenarioTarget& Scenario::target(const std::string& id) const {
  for (const auto& t : targets)
    if (t.id == id) return t;
  throw ScenarioError(file + ": no target '" + id + "'");
}

lattice::Polygon footprint(const ScenarioRobot& r) {
  if (r.is_arm()) return arm_hull(r, r.start_joints[0], r.start_joints[1]);
  if (r.has_heading())
    return lattice::rectangle(-r.length / 2 - r.base_x, -r.width / 2 - r.base_y, r.length / 2 - r.base_x, r.width / 2 - r.base_y);
  std::vector<lattice::Vec2> v;  // an octagon around the disc
  const double R = r.radius / std::cos(std::numbers::pi / 8);
  for (int k = 0; k < 8; ++k) v.push_back({R * std::cos(k * std::numbers::pi / 4), R * std::sin(k * std::numbers::pi / 4)});
  return lattice::convex_hull(v);
}

bool at_target(const ScenarioRobot& r, double world_resolution, const lattice::Vec2& at, double heading,
               const lattice::Vec2& target, double target_heading, bool settled) {
  const double cell = r.cell_size(world_resolution), d = std::hypot(at.x - target.x, at.y - target.y);
  const bool near = settled ? d <= 0.1 * cell : d <= (r.has_heading() ? 0.75 * cell : 0.5 * cell + r.radius);
  return near && (!r.has_heading() || std::abs(std::remainder(heading - target_heading, 2 * std::numbers::pi)) <= std::numbers::pi / r.headings);
}

bool at_target_joints(const ScenarioRobot& r, double q1, double q2, const std::array<double, 2>& target) {
  const double half = std::numbers::pi / r.joint_cells;
  return std::abs(std::remainder(q1 - target[0], 2 * std::numbers::pi)) <= half &&
         std::abs(std::remainder(q2 - target[1], 2 * std::numbers::pi)) <= half;
}

lattice::Shape planning_lattice(const ScenarioRobot& r, double width, double height, double world_resolution) {
  const double res = r.cell_size(world_resolution);
  const int nx = static_cast<int>(std::lround(width / res)) + 1, ny = static_cast<int>(std::lround(height / res)) + 1;
  if (!r.has_heading()) return lattice::Shape({lattice::Axis{nx, res, false}, lattice::Axis{ny, res, false}});
  return lattice::Shape({lattice::Axis{nx, res, false}, lattice::Axis{ny, res, false},
                         lattice::Axis{r.headings, 2 * std::numbers::pi / r.headings, true}});
}

lattice::Neighbourhood motion_rule(const ScenarioRobot& r, const lattice::Shape& shape) {
  if (r.kind == RobotKind::Car) return lattice::Neighbourhood::car(shape, lattice::CarSpec{r.turning_radius / shape.axis(0).cell_size});
  return lattice::Neighbourhood(shape, lattice::NeighbourhoodSpec{});
}

lattice::Polygon arm_hull(const ScenarioRobot& r, double q1, double q2) {
  const lattice::Vec2 e{r.l1 * std::cos(q1), r.l1 * std::sin(q1)};
  const lattice::Vec2 t{e.x + r.l2 * std::cos(q1 + q2), e.y + r.l2 * std::sin(q1 + q2)};
  std::vector<lattice::Vec2> v;
  const double w = r.link_radius;
  for (const auto& p : {lattice::Vec2{0, 0}, e, t})
    for (const auto& d : {lattice::Vec2{w, w}, lattice::Vec2{-w, w}, lattice::Vec2{w, -w}, lattice::Vec2{-w, -w}})
      v.push_back({p.x + d.x, p.y + d.y});
  return lattice::convex_hull(v);
}

double clearance(const ScenarioRobot& r, const lattice::Vec2& at, double q1, double q2, const lattice::Obstacle& o) {
  return std::visit(
      [&](const auto& x) {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, lattice::Circle>) {
          const double d = r.is_arm() ? lattice::arm_distance(arm_spec(r), q1, q2, x.c) : std::hypot(at.x - x.c.x, at.y - x.c.y);
          return d - x.r - (r.is_arm() ? r.link_radius : r.radius);
        } else if (r.is_arm()) {
          return lattice::arm_distance(arm_spec(r), q1, q2, x) - r.link_radius;
        } else {
          const lattice::Polygon h = lattice::convex_hull(x.v);
          const bool in = lattice::contains(h, at);
          double d = in ? 0.0 : std::numeric_limits<double>::infinity();
          for (std::size_t k = 0; k < h.v.size() && !in; ++k) d = std::min(d, lattice::segment_distance(at, h.v[k], h.v[(k + 1) % h.v.size()]));
          return d - r.radius;
        }
      },
      o);
}

lattice::ArmSpec arm_spec(const ScenarioRobot& r) {
  lattice::ArmSpec a;
  a.l1 = r.l1;
  a.l2 = r.l2;
  a.link_radius = r.link_radius;
  a.base = r.shoulder;
  return a;
}

double reach(const ScenarioRobot& r) {
  if (r.is_arm()) return r.l1 + r.l2 + r.link_radius;
  return r.has_heading() ? std::hypot(r.length / 2 + std::abs(r.base_x), r.width / 2 + std::abs(r.base_y)) : r.radius;
}

namespace {

Scenario parse_scenario(const std::string& file, const YAML::Node& root);

// YAML leaves duplicate keys to the reader, and yaml-cpp's lookup takes the first silently: a
// mapping anywhere in the file with a key twice is an error at the second.
void no_duplicate_keys(const Ctx& c, const YAML::Node& n) {
  if (n.IsSequence()) {
    for (const auto& x : n) no_duplicate_keys(c, x);
  } else if (n.IsMap()) {
    std::map<std::string, int> seen;  // key -> line (1-based)
    for (const auto& kv : n) {
      const auto k = kv.first.IsScalar() ? kv.first.as<std::string>() : std::string();
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = seen.emplace(k, kv.first.Mark().line + 1);
        if (!fresh) c.fail(kv.first, "duplicate key '" + k + "' (first on line " + std::to_string(it->second) + ")");
      }
      no_duplicate_keys(c, kv.second);
    }
  }
}

}  // namespace

Scenario load_scenario(const std::string& file) {
  if (!std::filesystem::exists(file)) throw ScenarioError(file + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": not valid YAML: " + e.msg);
  }
  try {
    no_duplicate_keys(Ctx{file}, root);
    return parse_scenario(file, root);
  } catch (const YAML::Exception& e) {
    // A node of the wrong kind where the checks above did not look (found by the fuzz test).
    const auto where = e.mark.is_null() ? std::string() : ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw ScenarioError(file + where + ": unexpected value (" + e.msg + ")");
  }
}

namespace {

// The sections of a scenario file, each parsed by one step of parse_scenario; every error names
// the file, line and field (Ctx).
struct Sections {
  const Ctx& c;
  const YAML::Node& root;
  Scenario& s;
  std::set<std::string> ids;  // obstacles' and targets' ids: one namespace

  void coordination() const;
  void world_or_map();
  void time() const;
  std::optional<Motion> motion(const YAML::Node& n, const std::string& what, lattice::Vec2 start) const;
  void unique(const YAML::Node& n, const std::string& id);
  void obstacles();
  void targets();
  void robots();
  ScenarioRobot robot(const YAML::Node& r);
  void arm_fields(const YAML::Node& r, ScenarioRobot& sr) const;
  void robot_targets(const YAML::Node& r, ScenarioRobot& sr) const;
  void model(const YAML::Node& m, ScenarioRobot& sr) const;
  // After the robots: what needs them all.
  void collected_targets() const;  // a catch-all robot's targets vanish when caught
  void starts() const;             // free, inside the world, apart
  std::string robot_id(const YAML::Node& n, const std::string& what) const;
  Region region(const YAML::Node& n, const std::string& what) const;
  void events() const;
  void success() const;
  void expectations() const;
  void target_positions() const;   // inside the world, not inside a fixed obstacle
};

void Sections::coordination() const {
  if (!root["coordination"]) return;
  const auto v = c.text(root["coordination"], "coordination");
  if (v != "pibt" && v != "none") c.fail(root["coordination"], "coordination = " + v + ": expected pibt (the default) or none");
  s.coordination = v == "pibt" ? Scenario::Coordination::Pibt : Scenario::Coordination::None;
}

// map: a MovingAI grid or a Nav2 occupancy map, whose blocked cells become static obstacles;
// or world: its size and resolution.
void Sections::world_or_map() {
  std::vector<ScenarioObstacle> map_cells;  // a map's blocked cells, as static rectangles
  if (root["map"]) {
    // map: {file: F.map | F.yaml, cell: metres}: a MovingAI grid or a Nav2 occupancy map (YAML +
    // PGM image); it sets the world (docs/scenario-format.md).
    const auto mp = root["map"];
    if (root["world"]) c.fail(root["world"], "world: not with 'map' (the map sets the world's size and resolution)");
    c.keys(mp, "map", {"file", "cell"});
    const auto name = c.text(c.required(mp, "file", "map"), "map.file");
    const auto path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                : std::filesystem::path(s.file).parent_path() / name;
    const auto ext = path.extension().string();
    const bool occupancy = ext == ".yaml" || ext == ".yml";
    // A MovingAI map: 1 m per cell unless `cell` says; a Nav2 map: its own resolution, or a
    // whole multiple of it.
    const double cell_asked = mp["cell"] ? c.number(mp["cell"], "map.cell (m)", 0.01, 10) : (occupancy ? 0.0 : 1.0);
    GridMap g;
    double cell = cell_asked;
    lattice::Vec2 offset{0.0, 0.0};
    std::string image, image_written;
    int grey_free = 0;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      c.fail(mp["file"], "map.file: " + path.string() + ": " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file") +
                             "; expected a MovingAI .map file or a Nav2 map .yaml");
    try {
      if (occupancy) {
        const OccupancyMap om = load_occupancy_map(path.string(), cell_asked);
        g = om.grid;
        cell = om.cell;
        offset = {om.origin_x - 0.5 * cell, om.origin_y - 0.5 * cell};
        image = om.image;
        image_written = om.image_written;
        grey_free = om.unknown_grey_read_as_free;
        if (cell < 0.01 || cell > 10)
          c.fail(mp["file"], "map.file: " + path.string() + ": a cell of " + Ctx::fmt(cell) + " m; expected [0.01, 10] (set map.cell)");
      } else {
        g = load_map(path.string());
      }
    } catch (const InputError& e) {
      c.fail(mp["file"], std::string("map.file: ") + e.what());
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      c.fail(mp["file"], "map.file: " + path.string() + ": " + e.what());
    }
    s.map = MapInfo{path.string(), name, g.width, g.height, cell, occupancy, offset, image, image_written, grey_free};
    s.width = (g.width + 1) * cell;
    s.height = (g.height + 1) * cell;
    s.resolution = cell;
    if (g.width + 1 > 2000 || g.height + 1 > 2000) c.fail(mp, "map: more than 2000 cells along an axis");
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width;) {
        if (!g.is_blocked(x, y)) {
          ++x;
          continue;
        }
        int e = x;
        while (e < g.width && g.is_blocked(e, y)) ++e;  // one rectangle per run of a row
        const auto lo = s.map->centre(x, y), hi = s.map->centre(e - 1, y);
        ScenarioObstacle o;
        o.id = "map_" + std::to_string(x) + "_" + std::to_string(y);
        o.shape = lattice::rectangle(lo.x - cell / 2, lo.y - cell / 2, hi.x + cell / 2, hi.y + cell / 2);
        map_cells.push_back(std::move(o));
        x = e;
      }
  } else {
    const auto w = c.required(root, "world", "scenario");
    c.keys(w, "world", {"width", "height", "resolution"});
    s.width = c.number(c.required(w, "width", "world"), "world.width", 0.1, 1000);
    s.height = c.number(c.required(w, "height", "world"), "world.height", 0.1, 1000);
    s.resolution = c.number(c.required(w, "resolution", "world"), "world.resolution", 0.01, 10);
    if (s.width / s.resolution > 2000 || s.height / s.resolution > 2000)
      c.fail(w, "world: more than 2000 cells along an axis; use a coarser resolution");
  }
  for (auto& o : map_cells) {
    ids.insert(o.id);
    s.obstacles.push_back(std::move(o));
  }
}

void Sections::time() const {
  if (root["time"]) {
    const auto t = root["time"];
    c.keys(t, "time", {"dt", "max", "step"});
    if (t["dt"]) s.dt = c.number(t["dt"], "time.dt", 1e-4, 1);
    if (t["max"]) s.max_time = c.number(t["max"], "time.max", 0.01, 86400);
    if (t["step"]) s.step = c.number(t["step"], "time.step", 1e-5, 1);
  }
}

// path: [[x, y], ...] (the waypoints after the start), speed (m/s, > 0), delay (s), mode.
std::optional<Motion> Sections::motion(const YAML::Node& n, const std::string& what, lattice::Vec2 start) const {
  if (!n["path"]) {
    for (const char* k : {"speed", "delay", "mode"})
      if (n[k]) c.fail(n[k], what + "." + k + ": only with a 'path'");
    return std::nullopt;
  }
  if (!n["path"].IsSequence() || n["path"].size() == 0) c.fail(n["path"], what + ".path: expected a list of [x, y] waypoints");
  Motion m;
  m.points.push_back({start.x, start.y, 0.0});
  for (const auto& q : n["path"]) {
    const auto v = c.numbers(q, what + ".path point [x, y]", 2);
    m.points.push_back({v[0], v[1], 0.0});
  }
  m.speed = c.number(c.required(n, "speed", what + " with a path"), what + ".speed (m/s)", 1e-6, 1e3);
  if (n["delay"]) m.delay = c.number(n["delay"], what + ".delay (s)", 0, 1e6);
  if (n["mode"]) {
    const auto mode = c.text(n["mode"], what + ".mode");
    if (mode == "once") m.mode = Motion::Mode::Once;
    else if (mode == "loop") m.mode = Motion::Mode::Loop;
    else if (mode == "back-and-forth") m.mode = Motion::Mode::BackAndForth;
    else c.fail(n["mode"], what + ".mode '" + mode + "': expected once, loop or back-and-forth");
  }
  return m;
}

void Sections::unique(const YAML::Node& n, const std::string& id) {
  if (!ids.insert(id).second) c.fail(n, "duplicate id '" + id + "'");
}

void Sections::obstacles() {
  if (root["obstacles"]) {
    if (!root["obstacles"].IsSequence()) c.fail(root["obstacles"], "obstacles: expected a list");
    for (const auto& o : root["obstacles"]) {
      c.keys(o, "obstacle", {"id", "rect", "circle", "polygon", "cell", "path", "speed", "delay", "mode", "present"});
      ScenarioObstacle so;
      so.id = c.id(c.required(o, "id", "obstacle"), "obstacle.id");
      unique(o["id"], so.id);
      if ((o["rect"] ? 1 : 0) + (o["circle"] ? 1 : 0) + (o["polygon"] ? 1 : 0) + (o["cell"] ? 1 : 0) > 1)
        c.fail(o, "obstacle '" + so.id + "': give one of rect, circle, polygon, cell");
      if (o["polygon"]) {
        const auto pn = o["polygon"];
        if (!pn.IsSequence() || pn.size() < 3) c.fail(pn, "obstacle.polygon: expected a list of at least 3 [x, y] vertices");
        std::vector<lattice::Vec2> v;
        for (const auto& q : pn) {
          const auto xy = c.numbers(q, "obstacle.polygon vertex [x, y]", 2);
          v.push_back({xy[0], xy[1]});
        }
        lattice::Polygon hull = lattice::convex_hull(v);
        if (hull.v.size() != v.size()) c.fail(pn, "obstacle.polygon: expected a convex polygon without repeated or collinear vertices");
        so.shape = hull;
      } else if (o["cell"]) {
        const auto ij = c.numbers(o["cell"], "obstacle.cell [i, j] (lattice cell, centred on (i, j) x resolution)", 2);
        if (ij[0] != std::floor(ij[0]) || ij[1] != std::floor(ij[1])) c.fail(o["cell"], "obstacle.cell: expected whole cell indices");
        so.shape = lattice::cell_square(static_cast<int>(ij[0]), static_cast<int>(ij[1]), s.resolution, s.resolution);
      } else if (o["rect"]) {
        const auto v = c.numbers(o["rect"], "obstacle.rect [x0, y0, x1, y1]", 4);
        if (!(v[0] < v[2] && v[1] < v[3])) c.fail(o["rect"], "obstacle.rect: expected x0 < x1 and y0 < y1");
        so.shape = lattice::rectangle(v[0], v[1], v[2], v[3]);
      } else if (o["circle"]) {
        const auto v = c.numbers(o["circle"], "obstacle.circle [x, y, r]", 3);
        if (!(v[2] > 0)) c.fail(o["circle"], "obstacle.circle: expected a radius > 0");
        so.shape = lattice::Circle{{v[0], v[1]}, v[2]};
      } else {
        c.fail(o, "obstacle '" + so.id + "': expected rect, circle, polygon or cell");
      }
      so.motion = motion(o, "obstacle '" + so.id + "'", so.centre());
      if (o["present"]) {
        so.present = c.boolean(o["present"], "obstacle.present");
        so.switched = !so.present;
      }
      s.obstacles.push_back(so);
    }
  }
}

void Sections::targets() {
  if (!root["targets"] || !root["targets"].IsSequence()) c.fail(root, "scenario: missing 'targets' (a list)");
  for (const auto& t : root["targets"]) {
    c.keys(t, "target", {"id", "at", "joints", "path", "speed", "delay", "mode", "until", "vanish"});
    ScenarioTarget st;
    st.id = c.id(c.required(t, "id", "target"), "target.id");
    unique(t["id"], st.id);
    if (t["joints"]) {  // an arm's target configuration; its position is the arm's tip there
      if (t["at"] || t["path"]) c.fail(t, "target '" + st.id + "': joints (an arm's configuration) takes no at or path");
      const auto q = c.numbers(t["joints"], "target.joints [q1, q2] (degrees)", 2);
      st.joints = std::array<double, 2>{q[0] * std::numbers::pi / 180.0, q[1] * std::numbers::pi / 180.0};
      if (t["until"]) st.until = c.number(t["until"], "target.until (s)", 0, 1e6);
      s.targets.push_back(st);
      continue;
    }
    const auto at = c.required(t, "at", "target");
    const auto v = c.numbers(at, "target.at [x, y] or [x, y, heading in degrees]", at.IsSequence() && at.size() == 3 ? 3 : 2);
    st.at = {v[0], v[1]};
    if (v.size() == 3) st.heading = v[2] * std::numbers::pi / 180.0;
    st.motion = motion(t, "target '" + st.id + "'", st.at);
    if (t["until"]) st.until = c.number(t["until"], "target.until (s)", 0, 1e6);
    if (t["vanish"]) {
      const auto how = c.text(t["vanish"], "target.vanish");
      if (how != "caught") c.fail(t["vanish"], "target.vanish '" + how + "': expected caught");
      st.vanish_when_caught = true;
    }
    s.targets.push_back(st);
  }
}

void Sections::robots() {
  if (!root["robots"] || !root["robots"].IsSequence() || root["robots"].size() == 0)
    c.fail(root, "scenario: missing 'robots' (a non-empty list)");
  for (const auto& r : root["robots"]) s.robots.push_back(robot(r));
}

// One robot: its kind, body, start, targets, speed and model.
ScenarioRobot Sections::robot(const YAML::Node& r) {
  c.keys(r, "robot", {"id", "kind", "radius", "footprint", "headings", "turning_radius", "start", "target", "speed",
                      "targets", "catch", "grid_speed", "peer_horizon", "clearance", "base", "resolution", "model",
                      "shoulder", "links", "link_radius", "masses", "joint_cells", "control"});
  ScenarioRobot sr;
  sr.id = c.id(c.required(r, "id", "robot"), "robot.id");
  unique(r["id"], sr.id);
  if (r["kind"]) {
    const std::string word = c.text(r["kind"], "robot.kind");
    const auto kind = parse_robot_kind(word);
    if (!kind) c.fail(r["kind"], "robot.kind '" + word + "': expected point, holonomic, car or arm");
    sr.kind = *kind;
  }
  for (const char* k : {"shoulder", "links", "link_radius", "masses", "joint_cells", "control"})
    if (r[k] && !sr.is_arm()) c.fail(r[k], "robot '" + sr.id + "': " + k + " is for arms");
  if (sr.is_arm()) arm_fields(r, sr);
  if (r["turning_radius"]) {
    if (sr.kind != RobotKind::Car) c.fail(r["turning_radius"], "robot '" + sr.id + "': turning_radius is for cars");
    sr.turning_radius = c.number(r["turning_radius"], "robot.turning_radius (m)", 0.01, 1e3);
  }
  if (sr.has_heading()) {
    sr.model.A = lattice::kHeadingLatticeA;  // a model.A overrides it
    if (r["footprint"]) {
      const auto f = c.numbers(r["footprint"], "robot.footprint [length, width]", 2);
      if (!(f[0] > 0 && f[1] > 0)) c.fail(r["footprint"], "robot.footprint: expected length, width > 0");
      sr.length = f[0], sr.width = f[1];
    }
    if (r["headings"]) sr.headings = static_cast<int>(c.number(r["headings"], "robot.headings", 4, 360));
  } else if (r["footprint"] || r["headings"]) {
    c.fail(r, "robot '" + sr.id + "': footprint and headings are for holonomic robots and cars");
  }
  if (r["radius"]) sr.radius = c.number(r["radius"], "robot.radius", 0.01, 10);
  if (r["base"]) {
    if (!sr.has_heading()) c.fail(r["base"], "robot '" + sr.id + "': base is for holonomic robots and cars (a point robot's is its centre)");
    const auto b = c.numbers(r["base"], "robot.base [x, y] (m, from the footprint's centre)", 2);
    if (std::abs(b[0]) > sr.length / 2 || std::abs(b[1]) > sr.width / 2)
      c.fail(r["base"], "robot '" + sr.id + "': base must lie inside its footprint (|x| <= length/2, |y| <= width/2)");
    sr.base_x = b[0], sr.base_y = b[1];
  }
  if (r["resolution"]) {
    sr.resolution = c.number(r["resolution"], "robot.resolution (m per cell)", 0.01, 10);
    if (s.width / sr.resolution > 2000 || s.height / sr.resolution > 2000)
      c.fail(r["resolution"], "robot '" + sr.id + "': more than 2000 cells along an axis; use a coarser resolution");
  }
  if (r["clearance"]) sr.clearance = c.number(r["clearance"], "robot.clearance (m)", 0, 10);
  const auto st_node = c.required(r, "start", "robot");
  if (sr.is_arm()) {
    const auto q = c.numbers(st_node, "robot.start [q1, q2] (an arm's joint angles, degrees)", 2);
    sr.start_joints = {q[0] * std::numbers::pi / 180.0, q[1] * std::numbers::pi / 180.0};
    sr.start = sr.shoulder;
  } else {
    const auto v = c.numbers(st_node, "robot.start [x, y] or [x, y, heading in degrees]",
                             st_node.IsSequence() && st_node.size() == 3 ? 3 : 2);
    sr.start = {v[0], v[1]};
    if (v.size() == 3) sr.start_heading = v[2] * std::numbers::pi / 180.0;
  }
  robot_targets(r, sr);
  if (r["speed"]) sr.speed = c.number(r["speed"], "robot.speed", 0.01, 100);
  if (r["grid_speed"]) {
    sr.grid_speed = c.boolean(r["grid_speed"], "robot.grid_speed");
    if (sr.grid_speed && sr.kind != RobotKind::Point) c.fail(r["grid_speed"], "robot '" + sr.id + "': grid_speed is for point robots");
  }
  if (r["peer_horizon"]) sr.peer_horizon = c.number(r["peer_horizon"], "robot.peer_horizon", 0, 1e4);
  if (r["model"]) model(r["model"], sr);
  if (sr.start.x < 0 || sr.start.y < 0 || sr.start.x > s.width || sr.start.y > s.height)
    c.fail(r[sr.is_arm() ? "shoulder" : "start"], "robot '" + sr.id + "': " + (sr.is_arm() ? "shoulder" : "start") + " is outside the world");
  if (sr.is_arm())  // its targets' positions: the tip at their joints
    for (auto& t : s.targets)
      if (std::find(sr.targets.begin(), sr.targets.end(), t.id) != sr.targets.end())
        t.at = lattice::arm_tip(arm_spec(sr), (*t.joints)[0], (*t.joints)[1]);
  return sr;
}

// An arm's shoulder, links, link radius, masses, joint cells and control law (ch. 3.3.3, ch. 6).
void Sections::arm_fields(const YAML::Node& r, ScenarioRobot& sr) const {
  for (const char* k : {"radius", "footprint", "headings", "base", "resolution", "grid_speed"})
    if (r[k]) c.fail(r[k], "robot '" + sr.id + "': " + k + " is not for arms (an arm has shoulder, links, link_radius, masses)");
  const auto sh = c.numbers(c.required(r, "shoulder", "robot"), "robot.shoulder [x, y] (m)", 2);
  sr.shoulder = {sh[0], sh[1]};
  if (r["links"]) {
    const auto l = c.numbers(r["links"], "robot.links [l1, l2] (m)", 2);
    if (!(l[0] > 0 && l[1] > 0 && l[0] <= 100 && l[1] <= 100)) c.fail(r["links"], "robot.links: expected two lengths in (0, 100] m");
    sr.l1 = l[0], sr.l2 = l[1];
  }
  if (r["link_radius"]) sr.link_radius = c.number(r["link_radius"], "robot.link_radius (m)", 0.001, 1);
  if (r["masses"]) {
    const auto ms = c.numbers(r["masses"], "robot.masses [m1, m2] (kg)", 2);
    if (!(ms[0] > 0 && ms[1] > 0 && ms[0] <= 1e4 && ms[1] <= 1e4)) c.fail(r["masses"], "robot.masses: expected two masses in (0, 1e4] kg");
    sr.m1 = ms[0], sr.m2 = ms[1];
  }
  if (r["joint_cells"]) sr.joint_cells = static_cast<int>(c.number(r["joint_cells"], "robot.joint_cells", 8, 720));
  if (r["control"]) {
    const auto k = r["control"];
    c.keys(k, "robot.control", {"law", "kp", "kd", "gamma"});
    if (k["law"]) {
      const std::string law = c.text(k["law"], "control.law");
      if (law != "A" && law != "B") c.fail(k["law"], "control.law '" + law + "': expected A (eq. 6.13) or B (eq. 6.16-6.29)");
      sr.law = law == "A" ? ArmLaw::A : ArmLaw::B;
    }
    if (k["kp"]) sr.kp = c.number(k["kp"], "control.kp", 1e-3, 1e6);
    if (k["kd"]) sr.kd = c.number(k["kd"], "control.kd", 1e-3, 1e6);
    if (k["gamma"]) sr.gamma = c.number(k["gamma"], "control.gamma", 1e-3, 1e6);
  }
}

// Its target (one id) or targets (a list, caught closest or all).
void Sections::robot_targets(const YAML::Node& r, ScenarioRobot& sr) const {
  if (r["target"] && r["targets"]) c.fail(r, "robot '" + sr.id + "': give target (one id) or targets (a list), not both");
  if (!r["target"] && !r["targets"]) c.fail(r, "robot: missing 'target' (an id) or 'targets' (a list of ids)");
  std::vector<YAML::Node> tnodes;
  if (r["target"]) {
    tnodes.push_back(r["target"]);
  } else {
    if (!r["targets"].IsSequence() || r["targets"].size() == 0) c.fail(r["targets"], "robot.targets: expected a non-empty list of target ids");
    for (const auto& n : r["targets"]) tnodes.push_back(n);
  }
  for (const auto& n : tnodes) {
    const auto tid = c.text(n, "robot.target");
    bool found = false;
    for (const auto& t : s.targets) found = found || t.id == tid;
    if (!found) c.fail(n, "robot '" + sr.id + "': unknown target '" + tid + "'");
    if (sr.is_arm() != s.target(tid).joints.has_value())
      c.fail(n, "robot '" + sr.id + "': target '" + tid + "'" +
                    (sr.is_arm() ? " has no joints; an arm's targets are configurations (joints: [deg, deg])"
                                 : " is an arm's configuration (joints); expected a target with at"));
    if (std::find(sr.targets.begin(), sr.targets.end(), tid) != sr.targets.end()) c.fail(n, "robot '" + sr.id + "': target '" + tid + "' listed twice");
    sr.targets.push_back(tid);
  }
  sr.target = sr.targets.front();
  if (r["catch"]) {
    if (!r["targets"]) c.fail(r["catch"], "robot '" + sr.id + "': catch is for a robot with several targets");
    const auto mode = c.text(r["catch"], "robot.catch");
    if (mode == "closest") sr.catch_mode = ScenarioRobot::Catch::Closest;
    else if (mode == "all") sr.catch_mode = ScenarioRobot::Catch::All;
    else c.fail(r["catch"], "robot.catch '" + mode + "': expected closest or all");
  }
}

void Sections::model(const YAML::Node& m, ScenarioRobot& sr) const {
  c.keys(m, "robot.model", {"name", "A", "B", "D", "E", "mu", "beta", "sigma", "gamma", "clearance_weight", "clearance_cap",
                                  "margin", "allow_supercritical", "freed", "far_field"});
  try {
    if (m["freed"]) {
      const auto f = c.text(m["freed"], "model.freed");
      if (f != "reset" && f != "recover") c.fail(m["freed"], "model.freed = " + f + ": expected reset (binn's default) or recover (eq. 2.7's transient)");
      sr.model.freed = f == "reset" ? lattice::ModelParams::Freed::Reset : lattice::ModelParams::Freed::Recover;
    }
    if (m["name"]) sr.model.model = lattice::model_from_string(c.text(m["name"], "model.name"));
    if (m["A"]) sr.model.A = c.number(m["A"], "model.A", 1e-6, 1e6);
    if (m["B"]) sr.model.B = c.number(m["B"], "model.B", 1e-6, 1e6);
    if (m["D"]) sr.model.D = c.number(m["D"], "model.D", 1e-6, 1e6);
    if (m["E"]) sr.model.E = c.number(m["E"], "model.E", 1e-6, 1e9);
    if (m["mu"]) sr.model.mu = c.number(m["mu"], "model.mu", 1e-6, 1e6);
    if (m["beta"]) sr.model.beta = c.number(m["beta"], "model.beta", 0, 1);
    if (m["sigma"]) sr.model.sigma = c.number(m["sigma"], "model.sigma", -10, 0);
    if (m["gamma"]) sr.model.gamma = c.number(m["gamma"], "model.gamma", 1e-6, 1);
    if (m["clearance_weight"]) sr.model.clearance_weight = c.number(m["clearance_weight"], "model.clearance_weight", 0, 100);
    if (m["margin"]) sr.model.margin = c.number(m["margin"], "model.margin", 0, 0.99);
    if (m["clearance_cap"]) {
      const double cap = c.number(m["clearance_cap"], "model.clearance_cap", 1, 1000);
      if (cap != std::floor(cap)) c.fail(m["clearance_cap"], "model.clearance_cap = " + m["clearance_cap"].as<std::string>() + ": expected a whole number of cells");
      sr.model.clearance_cap = static_cast<int>(cap);
    }
    if (m["allow_supercritical"]) sr.model.allow_supercritical = c.boolean(m["allow_supercritical"], "model.allow_supercritical");
    if (m["far_field"]) sr.model.far_field = c.boolean(m["far_field"], "model.far_field");
    sr.model.validate();
  } catch (const lattice::ParameterError& e) {
    c.fail(m, std::string("robot '") + sr.id + "': " + e.what());
  }
}

Scenario parse_scenario(const std::string& file, const YAML::Node& root) {
  const Ctx c{file};
  Scenario s;
  s.file = file;
  c.keys(root, "scenario", {"name", "world", "map", "time", "obstacles", "targets", "robots", "events", "success", "expect",
                            "coordination"});
  s.name = c.id(c.required(root, "name", "scenario"), "name");
  Sections sections{c, root, s, {}};
  sections.coordination();
  sections.world_or_map();
  sections.time();
  sections.obstacles();
  sections.targets();
  sections.robots();
  sections.collected_targets();
  sections.starts();
  sections.events();
  sections.success();
  sections.expectations();
  sections.target_positions();
  return s;
}

// Whether two convex shapes overlap (touching is not overlapping): separating axes for two
// polygons; for a circle, the distance from its centre to the polygon.
bool overlap(const lattice::Polygon& a, const lattice::Obstacle& o) {
  if (const auto* c = std::get_if<lattice::Circle>(&o)) {
    if (lattice::contains(a, c->c)) return true;
    for (std::size_t i = 0; i < a.v.size(); ++i)
      if (lattice::segment_distance(c->c, a.v[i], a.v[(i + 1) % a.v.size()]) < c->r - 1e-9) return true;
    return false;
  }
  const auto& b = std::get<lattice::Polygon>(o);
  for (const auto* p : {&a, &b})
    for (std::size_t i = 0; i < p->v.size(); ++i) {
      const auto u = p->v[i], w = p->v[(i + 1) % p->v.size()];
      const double nx = -(w.y - u.y), ny = w.x - u.x;
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& q : a.v) amin = std::min(amin, nx * q.x + ny * q.y), amax = std::max(amax, nx * q.x + ny * q.y);
      for (const auto& q : b.v) bmin = std::min(bmin, nx * q.x + ny * q.y), bmax = std::max(bmax, nx * q.x + ny * q.y);
      const double eps = 1e-9 * std::hypot(nx, ny);
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  return true;
}

void Sections::collected_targets() const {
  // A catch-all robot collects its targets: each one is gone once caught.
  for (const auto& r : s.robots)
    if (r.catch_mode == ScenarioRobot::Catch::All)
      for (auto& t : s.targets)
        if (std::find(r.targets.begin(), r.targets.end(), t.id) != r.targets.end()) t.vanish_when_caught = true;
}

void Sections::starts() const {
  // A robot may not start inside an obstacle that is there at time 0.
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    const auto body = lattice::convex_hull(lattice::placed(footprint(r), r.start.x, r.start.y, r.start_heading).v);
    auto blocked = [&](const lattice::Obstacle& o) {
      if (!r.is_arm()) return overlap(body, o);
      return std::visit([&](const auto& x) {  // the links themselves, not their hull
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, lattice::Circle>)
          return lattice::arm_distance(arm_spec(r), r.start_joints[0], r.start_joints[1], x.c) < x.r + r.link_radius;
        else
          return lattice::arm_distance(arm_spec(r), r.start_joints[0], r.start_joints[1], x) < r.link_radius;
      }, o);
    };
    for (const auto& o : s.obstacles)
      if (o.present && blocked(o.at(0.0)))
        c.fail(root["robots"][i]["start"], "robot '" + r.id + "': starts inside obstacle '" + o.id +
                                               "' (its footprint at the start overlaps it); expected a free start");
  }
  // Starts: inside the world, not touching its boundary, and apart from each other (an overlap
  // at t = 0 would be a collision before the run has begun).
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    if (r.is_arm()) continue;
    const auto body = lattice::convex_hull(lattice::placed(footprint(r), r.start.x, r.start.y, r.start_heading).v);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    if (r.has_heading()) {
      for (const auto& v : body.v) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    } else {
      x0 = r.start.x - r.radius, y0 = r.start.y - r.radius, x1 = r.start.x + r.radius, y1 = r.start.y + r.radius;
    }
    if (x0 <= 1e-9 || y0 <= 1e-9 || x1 >= s.width - 1e-9 || y1 >= s.height - 1e-9)
      c.fail(root["robots"][i]["start"], "robot '" + r.id + "': its footprint at the start touches the world's boundary (the world is [0, " +
                                             Ctx::fmt(s.width) + "] x [0, " + Ctx::fmt(s.height) + "] m); expected a start inside it");
    for (std::size_t j = 0; j < i; ++j) {
      const auto& q = s.robots[j];
      if (q.is_arm()) continue;
      bool touch = false;
      if (!r.has_heading() && !q.has_heading()) {
        touch = std::hypot(r.start.x - q.start.x, r.start.y - q.start.y) < r.radius + q.radius - 1e-9;
      } else {
        const auto other = lattice::convex_hull(lattice::placed(footprint(q), q.start.x, q.start.y, q.start_heading).v);
        touch = overlap(body, lattice::Obstacle{other});
      }
      if (touch)
        c.fail(root["robots"][i]["start"], "robot '" + r.id + "': its start overlaps robot '" + q.id +
                                               "''s (their footprints at the start overlap); expected starts apart");
    }
  }
}

// A robot id of the scenario, or an error listing them.
std::string Sections::robot_id(const YAML::Node& n, const std::string& what) const {
  const auto id = c.text(n, what);
  std::string all;
  for (const auto& r : s.robots) {
    if (r.id == id) return id;
    all += (all.empty() ? "" : ", ") + r.id;
  }
  c.fail(n, what + ": unknown robot '" + id + "'; robots: " + all);
}

Region Sections::region(const YAML::Node& n, const std::string& what) const {
  const auto v = c.numbers(n, what + " [x0, y0, x1, y1]", 4);
  if (!(v[0] < v[2] && v[1] < v[3])) c.fail(n, what + ": expected x0 < x1 and y0 < y1");
  return Region{v[0], v[1], v[2], v[3]};
}

void Sections::events() const {
  if (root["events"]) {
    if (!root["events"].IsSequence()) c.fail(root["events"], "events: expected a list");
    for (const auto& e : root["events"]) {
      c.keys(e, "event", {"at", "when", "add", "remove", "open", "close"});
      ScenarioEvent ev;
      if (e["at"] && e["when"]) c.fail(e, "event: give 'at' (a time) or 'when' (a robot entering a region), not both");
      if (e["at"]) {
        ev.at = c.number(e["at"], "event.at (s)", 0, 1e6);
        ev.text = "at " + Ctx::fmt(*ev.at) + " s";
      } else if (e["when"]) {
        const auto w = e["when"];
        c.keys(w, "event.when", {"robot", "enters"});
        ev.robot = robot_id(c.required(w, "robot", "event.when"), "event.when.robot");
        ev.enters = region(c.required(w, "enters", "event.when"), "event.when.enters");
        ev.text = "when " + ev.robot + " enters " + ev.enters->str();
      } else {
        c.fail(e, "event: missing 'at' (a time, s) or 'when' ({robot, enters: [x0, y0, x1, y1]})");
      }
      int actions = 0;
      for (const char* k : {"add", "remove", "open", "close"}) {
        if (!e[k]) continue;
        ++actions;
        ev.add = std::string(k) == "add" || std::string(k) == "close";
        std::vector<YAML::Node> items;
        if (e[k].IsSequence()) {
          if (e[k].size() == 0) c.fail(e[k], std::string("event.") + k + ": expected an obstacle id or a non-empty list of them");
          for (const auto& x : e[k]) items.push_back(x);
        } else {
          items.push_back(e[k]);
        }
        ev.text += std::string(": ") + k;
        for (const auto& item : items) {
          const auto oid = c.text(item, std::string("event.") + k);
          auto it = std::find_if(s.obstacles.begin(), s.obstacles.end(), [&](const auto& o) { return o.id == oid; });
          if (it == s.obstacles.end()) c.fail(item, std::string("event.") + k + ": unknown obstacle '" + oid + "'");
          if (it->moving()) c.fail(item, std::string("event.") + k + ": obstacle '" + oid + "' moves; events switch static obstacles");
          it->switched = true;
          ev.obstacles.push_back(oid);
          ev.text += " " + oid;
        }
      }
      if (actions != 1) c.fail(e, "event: expected exactly one of add, remove, open, close (an obstacle id)");
      s.events.push_back(ev);
    }
  }
}

void Sections::success() const {
  if (root["success"]) {
    const auto n = root["success"];
    c.keys(n, "success", {"reach", "by", "max_collisions", "together"});
    if (n["together"]) {
      s.success.together = c.boolean(n["together"], "success.together");
      for (const auto& r : s.robots)
        if (s.success.together && (r.targets.size() != 1 || r.is_arm()))
          c.fail(n["together"], "success.together: robot '" + r.id + "' has " + (r.is_arm() ? "a joint target" : std::to_string(r.targets.size()) + " targets") +
                                    "; expected mobile robots with one target each");
    }
    if (n["reach"]) {
      const auto r = n["reach"];
      if (r.IsSequence()) {
        s.success.reach = SuccessCriteria::Reach::Listed;
        for (const auto& id : r) s.success.robots.push_back(robot_id(id, "success.reach"));
      } else {
        const auto v = c.text(r, "success.reach");
        if (v == "all") s.success.reach = SuccessCriteria::Reach::All;
        else if (v == "none") s.success.reach = SuccessCriteria::Reach::None;
        else c.fail(r, "success.reach '" + v + "': expected all, none or a list of robot ids");
      }
    }
    if (n["by"]) s.success.by = c.number(n["by"], "success.by (s)", 0, 1e6);
    if (n["max_collisions"]) s.success.max_collisions = static_cast<int>(c.number(n["max_collisions"], "success.max_collisions", 0, 1e6));
  }
}

void Sections::expectations() const {
  if (root["expect"]) {
    if (!root["expect"].IsSequence()) c.fail(root["expect"], "expect: expected a list");
    // One claim about robot `robot` in mapping e (`expect` entries and a deviation's `thesis`).
    const std::set<std::string> claim_keys{"passes", "avoids", "ends_in", "path_longer_than", "path_shorter_than", "reaches",
                                           "reaches_within", "catches", "catches_first", "primitives_only", "clearance_above",
                                           "clearance_below"};
    auto claim = [&](const YAML::Node& e, const std::string& robot, const std::string& w) {
      Expectation x;
      x.robot = robot;
      int claims = 0;
      if (e["passes"]) ++claims, x.kind = Expectation::Kind::Passes, x.region = region(e["passes"], w + ".passes"),
                       x.text = x.robot + " passes through " + x.region.str();
      if (e["avoids"]) ++claims, x.kind = Expectation::Kind::Avoids, x.region = region(e["avoids"], w + ".avoids"),
                       x.text = x.robot + " never enters " + x.region.str();
      if (e["ends_in"]) ++claims, x.kind = Expectation::Kind::EndsIn, x.region = region(e["ends_in"], w + ".ends_in"),
                        x.text = x.robot + " ends the run inside " + x.region.str();
      if (e["path_longer_than"]) ++claims, x.kind = Expectation::Kind::PathLongerThan,
                                 x.value = c.number(e["path_longer_than"], w + ".path_longer_than (m)", 0, 1e9),
                                 x.text = x.robot + "'s path is longer than " + Ctx::fmt(x.value) + " m";
      if (e["path_shorter_than"]) ++claims, x.kind = Expectation::Kind::PathShorterThan,
                                  x.value = c.number(e["path_shorter_than"], w + ".path_shorter_than (m)", 0, 1e9),
                                  x.text = x.robot + "'s path is shorter than " + Ctx::fmt(x.value) + " m";
      if (e["reaches"]) {
        ++claims;
        x.kind = c.boolean(e["reaches"], w + ".reaches") ? Expectation::Kind::Reaches : Expectation::Kind::DoesNotReach;
        x.text = x.robot + (x.kind == Expectation::Kind::Reaches ? " reaches " : " does not reach ") + "its target";
      }
      if (e["reaches_within"]) {
        ++claims;
        const auto r = c.numbers(e["reaches_within"], w + ".reaches_within [from, to] (s)", 2);
        if (!(r[0] <= r[1])) c.fail(e["reaches_within"], w + ".reaches_within: expected from <= to");
        x.kind = Expectation::Kind::ReachesWithin, x.value = r[0], x.value2 = r[1];
        x.text = x.robot + " reaches its target between " + Ctx::fmt(r[0]) + " and " + Ctx::fmt(r[1]) + " s";
      }
      for (const char* k : {"catches", "catches_first"}) {
        if (!e[k]) continue;
        ++claims;
        x.kind = std::string(k) == "catches" ? Expectation::Kind::Catches : Expectation::Kind::CatchesFirst;
        x.target = c.text(e[k], w + "." + k);
        const auto& rb = s.robot(x.robot);
        if (std::find(rb.targets.begin(), rb.targets.end(), x.target) == rb.targets.end())
          c.fail(e[k], w + "." + k + ": '" + x.target + "' is not one of " + x.robot + "'s targets");
        x.text = x.robot + (x.kind == Expectation::Kind::Catches ? " catches " : " catches first ") + x.target;
      }
      if (e["primitives_only"]) {
        ++claims;
        const auto& rb = s.robot(x.robot);
        if (rb.kind != RobotKind::Car) c.fail(e["primitives_only"], w + ".primitives_only: " + x.robot + " is not a car");
        if (!c.boolean(e["primitives_only"], w + ".primitives_only")) c.fail(e["primitives_only"], w + ".primitives_only: expected true");
        x.kind = Expectation::Kind::Primitives;
        x.value = rb.turning_radius;
        x.text = x.robot + " is commanded only its motion primitives and moves only along its heading, turning no tighter than " +
                 Ctx::fmt(rb.turning_radius) + " m";
      }
      for (const char* k : {"clearance_above", "clearance_below"}) {
        if (!e[k]) continue;
        ++claims;
        const auto& rb = s.robot(x.robot);
        if (rb.kind != RobotKind::Arm && rb.kind != RobotKind::Point)
          c.fail(e[k], w + "." + k + ": measured for arms and point robots; " + x.robot + " is a " + kind_name(rb.kind));
        const bool above = std::string(k) == "clearance_above";
        x.kind = above ? Expectation::Kind::ClearanceAbove : Expectation::Kind::ClearanceBelow;
        x.value = c.number(e[k], w + "." + k + " (m)", 0, 1e6);
        x.text = x.robot + "'s least clearance from the obstacles is " + (above ? "above " : "below ") + Ctx::fmt(x.value) + " m";
      }
      if (claims != 1)
        c.fail(e, w + ": expected exactly one of passes, avoids, ends_in, path_longer_than, path_shorter_than, reaches, "
                  "reaches_within, catches, catches_first, primitives_only, clearance_above, clearance_below");
      return x;
    };
    for (const auto& e : root["expect"]) {
      auto keys = claim_keys;
      keys.insert({"robot", "deviation"});
      c.keys(e, "expect", keys);
      const std::string robot = robot_id(c.required(e, "robot", "expect"), "expect.robot");
      Expectation x = claim(e, robot, "expect");
      if (const auto d = e["deviation"]) {
        // The thesis states something else: its claim (about the same robot) and why binn differs.
        c.keys(d, "expect.deviation", {"thesis", "why"});
        const auto th = c.required(d, "thesis", "expect.deviation");
        c.keys(th, "expect.deviation.thesis", claim_keys);
        x.thesis = std::make_shared<const Expectation>(claim(th, robot, "expect.deviation.thesis"));
        x.why = c.text(c.required(d, "why", "expect.deviation"), "expect.deviation.why");
        if (x.why.size() < 10) c.fail(d["why"], "expect.deviation.why: expected a sentence saying why binn differs from the thesis");
      }
      s.expect.push_back(x);
    }
  }
}

void Sections::target_positions() const {
  // Targets with a position: inside the world, and not inside an obstacle that is there from
  // the start and never moves (no robot could reach it).
  if (root["targets"]) {
    for (std::size_t i = 0; i < s.targets.size(); ++i) {
      const auto& t = s.targets[i];
      if (t.joints) continue;  // an arm's configuration (its tip is where the arm can reach)
      const auto node = root["targets"][i]["at"] ? root["targets"][i]["at"] : root["targets"][i];
      std::vector<lattice::Vec2> points{t.at};
      if (t.motion)
        for (const auto& w : t.motion->points) points.push_back({w[0], w[1]});
      for (const auto& q : points)
        if (q.x <= 0 || q.y <= 0 || q.x >= s.width || q.y >= s.height)
          c.fail(node, "target '" + t.id + "': (" + Ctx::fmt(q.x) + ", " + Ctx::fmt(q.y) + ") is outside the world ([0, " +
                           Ctx::fmt(s.width) + "] x [0, " + Ctx::fmt(s.height) + "] m)");
      const lattice::Polygon dot = lattice::rectangle(t.at.x - 1e-6, t.at.y - 1e-6, t.at.x + 1e-6, t.at.y + 1e-6);
      for (const auto& o : s.obstacles)
        if (o.present && !o.moving() && !o.switched && overlap(dot, o.at(0.0)))
          c.fail(node, "target '" + t.id + "': inside obstacle '" + o.id + "'; expected a free position");
    }
  }
}

}  // namespace

}  // namespace binn::scenario
