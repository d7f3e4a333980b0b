#include "binn/world/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include "binn/lattice/error.hpp"

namespace binn::world {
namespace {

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const auto m = n.Mark();
    throw ScenarioError(file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what);
  }
  void keys(const YAML::Node& n, const std::string& where, std::set<std::string> allowed) const {
    if (!n.IsMap()) fail(n, where + ": expected a mapping");
    for (const auto& kv : n) {
      const auto k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string all;
        for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
        fail(kv.first, where + ": unknown key '" + k + "'; allowed: " + all);
      }
    }
  }
  double number(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + ": expected a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n, what + " = " + n.as<std::string>() + ": expected a number in [" + fmt(lo) + ", " + fmt(hi) + "]");
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a string");
    return n.as<std::string>();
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
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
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
  if (r.has_heading()) return lattice::rectangle(-r.length / 2, -r.width / 2, r.length / 2, r.width / 2);
  std::vector<lattice::Vec2> v;  // an octagon around the disc
  const double R = r.radius / std::cos(std::numbers::pi / 8);
  for (int k = 0; k < 8; ++k) v.push_back({R * std::cos(k * std::numbers::pi / 4), R * std::sin(k * std::numbers::pi / 4)});
  return lattice::convex_hull(v);
}

double reach(const ScenarioRobot& r) {
  return r.has_heading() ? 0.5 * std::hypot(r.length, r.width) : r.radius;
}

namespace {

Scenario parse_scenario(const std::string& file, const YAML::Node& root);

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
    return parse_scenario(file, root);
  } catch (const YAML::Exception& e) {
    // A node of the wrong kind where the checks above did not look (found by the fuzz test).
    const auto where = e.mark.is_null() ? std::string() : ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw ScenarioError(file + where + ": unexpected value (" + e.msg + ")");
  }
}

namespace {

Scenario parse_scenario(const std::string& file, const YAML::Node& root) {
  const Ctx c{file};
  Scenario s;
  s.file = file;
  c.keys(root, "scenario", {"name", "world", "time", "obstacles", "targets", "robots"});
  s.name = c.text(c.required(root, "name", "scenario"), "name");
  const auto w = c.required(root, "world", "scenario");
  c.keys(w, "world", {"width", "height", "resolution"});
  s.width = c.number(c.required(w, "width", "world"), "world.width", 0.1, 1000);
  s.height = c.number(c.required(w, "height", "world"), "world.height", 0.1, 1000);
  s.resolution = c.number(c.required(w, "resolution", "world"), "world.resolution", 0.01, 10);
  if (s.width / s.resolution > 2000 || s.height / s.resolution > 2000)
    c.fail(w, "world: more than 2000 cells along an axis; use a coarser resolution");
  if (root["time"]) {
    const auto t = root["time"];
    c.keys(t, "time", {"dt", "max"});
    if (t["dt"]) s.dt = c.number(t["dt"], "time.dt", 1e-4, 1);
    if (t["max"]) s.max_time = c.number(t["max"], "time.max", 0.01, 86400);
  }
  std::set<std::string> ids;
  // path: [[x, y], ...] (the waypoints after the start), speed (m/s, > 0), delay (s), mode.
  auto motion = [&](const YAML::Node& n, const std::string& what, lattice::Vec2 start) -> std::optional<Motion> {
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
  };
  auto unique = [&](const YAML::Node& n, const std::string& id) {
    if (!ids.insert(id).second) c.fail(n, "duplicate id '" + id + "'");
  };
  if (root["obstacles"]) {
    if (!root["obstacles"].IsSequence()) c.fail(root["obstacles"], "obstacles: expected a list");
    for (const auto& o : root["obstacles"]) {
      c.keys(o, "obstacle", {"id", "rect", "circle", "path", "speed", "delay", "mode"});
      ScenarioObstacle so;
      so.id = c.text(c.required(o, "id", "obstacle"), "obstacle.id");
      unique(o["id"], so.id);
      if (o["rect"] && o["circle"]) c.fail(o, "obstacle '" + so.id + "': give rect or circle, not both");
      if (o["rect"]) {
        const auto v = c.numbers(o["rect"], "obstacle.rect [x0, y0, x1, y1]", 4);
        if (!(v[0] < v[2] && v[1] < v[3])) c.fail(o["rect"], "obstacle.rect: expected x0 < x1 and y0 < y1");
        so.shape = lattice::rectangle(v[0], v[1], v[2], v[3]);
      } else if (o["circle"]) {
        const auto v = c.numbers(o["circle"], "obstacle.circle [x, y, r]", 3);
        if (!(v[2] > 0)) c.fail(o["circle"], "obstacle.circle: expected a radius > 0");
        so.shape = lattice::Circle{{v[0], v[1]}, v[2]};
      } else {
        c.fail(o, "obstacle '" + so.id + "': expected rect or circle");
      }
      so.motion = motion(o, "obstacle '" + so.id + "'", so.centre());
      s.obstacles.push_back(so);
    }
  }
  if (!root["targets"] || !root["targets"].IsSequence()) c.fail(root, "scenario: missing 'targets' (a list)");
  for (const auto& t : root["targets"]) {
    c.keys(t, "target", {"id", "at", "path", "speed", "delay", "mode"});
    ScenarioTarget st;
    st.id = c.text(c.required(t, "id", "target"), "target.id");
    unique(t["id"], st.id);
    const auto at = c.required(t, "at", "target");
    const auto v = c.numbers(at, "target.at [x, y] or [x, y, heading in degrees]", at.IsSequence() && at.size() == 3 ? 3 : 2);
    st.at = {v[0], v[1]};
    if (v.size() == 3) st.heading = v[2] * std::numbers::pi / 180.0;
    st.motion = motion(t, "target '" + st.id + "'", st.at);
    s.targets.push_back(st);
  }
  if (!root["robots"] || !root["robots"].IsSequence() || root["robots"].size() == 0)
    c.fail(root, "scenario: missing 'robots' (a non-empty list)");
  for (const auto& r : root["robots"]) {
    c.keys(r, "robot", {"id", "kind", "radius", "footprint", "headings", "turning_radius", "start", "target", "speed",
                        "peer_horizon", "model"});
    ScenarioRobot sr;
    sr.id = c.text(c.required(r, "id", "robot"), "robot.id");
    unique(r["id"], sr.id);
    if (r["kind"]) {
      sr.kind = c.text(r["kind"], "robot.kind");
      if (sr.kind != "point" && sr.kind != "holonomic" && sr.kind != "car")
        c.fail(r["kind"], "robot.kind '" + sr.kind + "': expected point, holonomic or car (arm: not in the service yet)");
    }
    if (r["turning_radius"]) {
      if (sr.kind != "car") c.fail(r["turning_radius"], "robot '" + sr.id + "': turning_radius is for cars");
      sr.turning_radius = c.number(r["turning_radius"], "robot.turning_radius (m)", 0.01, 1e3);
    }
    if (sr.has_heading()) {
      sr.model.A = 50;  // sub-critical with 26 neighbours (A = 10 saturates); a model.A overrides it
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
    const auto st_node = c.required(r, "start", "robot");
    const auto v = c.numbers(st_node, "robot.start [x, y] or [x, y, heading in degrees]",
                             st_node.IsSequence() && st_node.size() == 3 ? 3 : 2);
    sr.start = {v[0], v[1]};
    if (v.size() == 3) sr.start_heading = v[2] * std::numbers::pi / 180.0;
    sr.target = c.text(c.required(r, "target", "robot"), "robot.target");
    bool found = false;
    for (const auto& t : s.targets) found = found || t.id == sr.target;
    if (!found) c.fail(r["target"], "robot '" + sr.id + "': unknown target '" + sr.target + "'");
    if (r["speed"]) sr.speed = c.number(r["speed"], "robot.speed", 0.01, 100);
    if (r["peer_horizon"]) sr.peer_horizon = c.number(r["peer_horizon"], "robot.peer_horizon", 0, 1e4);
    if (r["model"]) {
      const auto m = r["model"];
      c.keys(m, "robot.model", {"name", "A", "B", "D", "E", "mu"});
      try {
        if (m["name"]) sr.model.model = lattice::model_from_string(c.text(m["name"], "model.name"));
        if (m["A"]) sr.model.A = c.number(m["A"], "model.A", 1e-6, 1e6);
        if (m["B"]) sr.model.B = c.number(m["B"], "model.B", 1e-6, 1e6);
        if (m["D"]) sr.model.D = c.number(m["D"], "model.D", 1e-6, 1e6);
        if (m["E"]) sr.model.E = c.number(m["E"], "model.E", 1e-6, 1e9);
        if (m["mu"]) sr.model.mu = c.number(m["mu"], "model.mu", 1e-6, 1e6);
        sr.model.validate();
      } catch (const lattice::ParameterError& e) {
        c.fail(m, std::string("robot '") + sr.id + "': " + e.what());
      }
    }
    if (sr.start.x < 0 || sr.start.y < 0 || sr.start.x > s.width || sr.start.y > s.height)
      c.fail(r["start"], "robot '" + sr.id + "': start is outside the world");
    s.robots.push_back(sr);
  }
  return s;
}

}  // namespace

}  // namespace binn::world
