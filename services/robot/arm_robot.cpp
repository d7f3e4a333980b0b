// binn-robot for an arm (kind: arm): the two-link arm of thesis ch. 3.3.3 planning in its
// periodic joint lattice and tracking the plan with the ch. 6 NN + PD controller.
//
// Every tick: the workspace obstacles present (static, moving, switched, and peers'
// footprints) become forbidden joint cells (both links as capsules); the lattice integrates;
// a reference point walks the lattice path cell by cell (eq. 2.8 from the cell it reached) at
// the arm's joint speed; a critically damped second-order filter turns it into a smooth desired
// trajectory q_d, q̇_d, q̈_d; the controller (eq. 6.3–6.5 with 6.13, or 6.16–6.29) turns the
// world's measured joints into joint torques, which the world's joint motors apply.
#include "arm_robot.hpp"

#include "robot_io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <type_traits>
#include <variant>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "binn/control/controller.hpp"
#include "binn/control/two_link.hpp"
#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "binn/lattice/arm.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/world/files.hpp"
#include "binn/world/landscape.hpp"
#include "binn/world/service.hpp"

namespace binn::robot {
namespace {

using namespace std::chrono_literals;
namespace m = binn::msg;
namespace lat = binn::lattice;
namespace ctl = binn::control;

constexpr double kFilter = 20.0;  // rad/s: the desired trajectory's filter (lag 2/ω = 0.1 s)

// The lattice cell nearest to joint angles (radians, any turn).
lat::Cell joint_cell(const lat::Shape& js, double q1, double q2) {
  auto idx = [&](int a, double q) {
    const int n = js.size(a);
    const int i = static_cast<int>(std::lround(q / (2 * std::numbers::pi) * n));
    return ((i % n) + n) % n;
  };
  return {idx(0, q1), idx(1, q2), 0};
}

// Angle `to` (a cell's, in [0, 2π)) moved to within π of `near` (the continuous reference).
double unwrap_near(double to, double near) { return near + std::remainder(to - near, 2 * std::numbers::pi); }

}  // namespace

int run_arm(const binn::world::Scenario& sc, const std::string& id, int domain, const std::string& profile,
            const std::string& log_dir, int snapshot_every, int landscape_every, int threads) {
  std::atomic<bool>& stop = binn::world::stop_requested();
  const auto& me = sc.robot(id);
  const lat::ArmSpec spec = binn::world::arm_spec(me);
  RobotTopics io(domain, profile, {}, std::chrono::milliseconds(50), binn::dds::lease_for(sc.robots.size()));
  const auto map = io.wait_for_map(stop, id);
  if (!map) return 0;
  const std::vector<lat::Obstacle> statics = static_obstacles(*map, id);
  const lat::Shape js = lat::arm_lattice(me.joint_cells);
  lat::DynamicPlanner planner(js, me.model, lat::NeighbourhoodSpec{}, threads);
  std::vector<std::uint8_t> occupancy = lat::arm_cspace(js, spec, std::span<const lat::Obstacle>(statics), me.clearance);
  planner.set_blocked(occupancy);
  std::vector<lat::Cell> target_cells;
  std::map<std::string, bool> target_present;
  for (const auto& tid : me.targets) target_present[tid] = true;
  auto refresh_targets = [&] {
    target_cells.clear();
    for (const auto& tid : me.targets)
      if (target_present[tid]) {
        const auto& q = *sc.target(tid).joints;
        target_cells.push_back(joint_cell(js, q[0], q[1]));
      }
    planner.set_targets(target_cells);
  };
  refresh_targets();

  // The controller: ch. 6 gains times the identity, the two-link regressor without gravity
  // (the world is seen from above), W0 uniform in [0, 1] from the fixed seed.
  ctl::Gains g;
  g.Kp = me.kp * ctl::Mat::Identity(2, 2);
  g.Kd = me.kd * ctl::Mat::Identity(2, 2);
  g.P = ctl::Mat::Identity(2, 2);
  g.Gamma = me.gamma * ctl::Mat::Identity(5, 5);
  ctl::Controller controller(me.law == binn::world::ArmLaw::B ? ctl::Law::B : ctl::Law::A, g,
                             [](const ctl::Vec& q, const ctl::Vec& v, const ctl::Vec& a) { return ctl::two_link_regressor(q, v, a, 0.0); },
                             ctl::initial_weights(5, 1));

  if (!io.clock.wait_for_writers(1, 30s) || !io.poses.wait_for_writers(1, 30s)) {
    spdlog::error("robot {}: no world on domain {} within 30 s", id, domain);
    return 3;
  }
  spdlog::info("robot {}: arm, {}x{} joint lattice, model {}, controller law {}, {} thread{}, waiting for ticks", id,
               js.size(0), js.size(1), lat::to_string(me.model.model), me.law == binn::world::ArmLaw::B ? "B" : "A", threads, threads == 1 ? "" : "s");
  // Where the world has the arm: its start, or (restarted mid-run) its latest pose.
  std::array<double, 4> measured{me.start_joints[0], me.start_joints[1], 0.0, 0.0};
  std::map<std::string, m::RobotPose> poses;
  for (const auto& q : io.poses.take()) poses[q.robot_id()] = q;
  if (const auto it = poses.find(id); it != poses.end() && it->second.joints().size() == 4)
    std::copy(it->second.joints().begin(), it->second.joints().end(), measured.begin());
  auto state_of = [&](std::uint64_t tick, m::RobotStatus status, const lat::Cell& next) {
    m::RobotState st;
    st.robot_id(id);
    st.tick(tick);
    st.kind(binn::world::kind_name(binn::world::RobotKind::Arm));
    // The links' hull in the frame of the world's pose of an arm (its tip, heading link 2's).
    const double th = measured[0] + measured[1];
    const lat::Vec2 tip = lat::arm_tip(spec, measured[0], measured[1]);
    lat::Polygon fp = binn::world::arm_hull(me, measured[0], measured[1]);
    for (auto& v : fp.v) {
      const double x = v.x + spec.base.x - tip.x, y = v.y + spec.base.y - tip.y;
      v = {std::cos(th) * x + std::sin(th) * y, -std::sin(th) * x + std::cos(th) * y};
    }
    st.footprint(binn::dds::to_wire(fp));
    st.pose().x(tip.x);
    st.pose().y(tip.y);
    st.pose().theta(th);
    const lat::Vec2 nt = lat::arm_tip(spec, lat::joint_angle(js, 0, next[0]), lat::joint_angle(js, 1, next[1]));
    st.next().x(nt.x);
    st.next().y(nt.y);
    st.status(status);
    return st;
  };
  lat::Cell at = joint_cell(js, measured[0], measured[1]);  // the cell the reference has reached
  const m::RobotState hello = state_of(0, m::ROBOT_IDLE, at);
  io.state.write(hello);

  Eigen::Vector2d q_ref(measured[0], measured[1]), q_d = q_ref, v_d = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> waypoint;  // the next cell's angles, near q_ref
  lat::Cell next = at;
  std::map<std::string, m::Obstacle> moving;
  std::map<std::string, lat::Polygon> footprints;
  std::set<std::string> bad;
  std::vector<double> last_shapes;  // the workspace last rasterised
  // The tracking log (every write checked: a failure is reported once, and the exit status is 3).
  binn::world::CheckedFile log;
  bool write_failed = false, landscape_snapshots = true;
  auto log_failed = [&](const std::string& what) {
    if (!write_failed) spdlog::error("robot {}: {}", id, what);
    write_failed = true;
  };
  if (!log_dir.empty()) {
    log = binn::world::CheckedFile(log_dir + "/arm-" + id + ".csv");
    if (!log.write("t,q1_d,q2_d,q1,q2,tau1_nn,tau2_nn,tau1_pd,tau2_pd,tau1,tau2,tip_x_d,tip_y_d,tip_x,tip_y\n"))
      log_failed(log.error() + "; no tracking log");
  }
  bool summary_seen = false, world_left = false;
  std::uint64_t ticks = 0;
  for (;;) {
    const auto next_tick = io.next_tick(stop, hello, id, domain);
    summary_seen = next_tick.what == RobotTopics::NextTick::What::Summary;
    world_left = next_tick.what == RobotTopics::NextTick::What::WorldLeft;
    if (next_tick.what != RobotTopics::NextTick::What::Tick) break;
    const m::ClockTick& tick = next_tick.tick;
    const double dt = tick.dt();
    // Lockstep: this tick's poses and moving obstacles, all published before the tick.
    auto inputs_of_tick = [&] {
      for (const auto& q : io.poses.take()) poses[q.robot_id()] = q;
      for (const auto& o : io.obstacles.take()) moving[o.id()] = o;
      for (const auto& t : io.targets.take())
        if (target_present.count(t.id())) target_present[t.id()] = t.present();
      for (const auto& r : sc.robots) {
        const auto it = poses.find(r.id);
        if (it == poses.end() || it->second.tick() < tick.tick()) return false;
      }
      for (const auto& o : sc.obstacles)
        if (o.dynamic() && (!moving.count(o.id) || moving.at(o.id).tick() < tick.tick())) return false;
      return true;
    };
    io.wait_for_tick(inputs_of_tick, stop, id, tick.tick());
    refresh_targets();
    io.take_footprints(id, footprints);
    // The workspace as it is now: static, present dynamic obstacles, peers at their poses.
    std::vector<lat::Obstacle> now = statics;
    for (const auto& [oid, o] : moving) {
      if (!o.present()) continue;
      if (const auto ob = binn::dds::to_obstacle(o.shape())) now.push_back(*ob);
      else if (bad.insert(oid).second) spdlog::warn("robot {}: dropped a malformed shape of obstacle '{}'", id, oid);
    }
    for (const auto& [pid, fp] : footprints)
      if (const auto it = poses.find(pid); it != poses.end() && std::isfinite(it->second.pose().x()) && std::isfinite(it->second.pose().y()))
        now.push_back(lat::placed(fp, it->second.pose().x(), it->second.pose().y(), it->second.pose().theta()));
    // Rasterised again only when the workspace changed (its shapes' numbers, in order).
    std::vector<double> shapes;
    for (const auto& o : now)
      std::visit([&](const auto& x) {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, lat::Circle>) {
          shapes.insert(shapes.end(), {-1.0, x.c.x, x.c.y, x.r});  // -1: a circle
        } else {
          shapes.push_back(static_cast<double>(x.v.size()));
          for (const auto& v : x.v) shapes.insert(shapes.end(), {v.x, v.y});
        }
      }, o);
    if (shapes != last_shapes) {
      last_shapes = std::move(shapes);
      auto occ = lat::arm_cspace(js, spec, std::span<const lat::Obstacle>(now), me.clearance);  // links grown by the clearance
      if (occ != occupancy) {
        occupancy = std::move(occ);
        planner.set_blocked(occupancy);
      }
    }
    planner.integrate(dt, sc.step);
    if (const auto it = poses.find(id); it != poses.end() && it->second.joints().size() == 4) {
      const auto& j = it->second.joints();
      if (std::all_of(j.begin(), j.end(), [](double x) { return std::isfinite(x); })) std::copy(j.begin(), j.end(), measured.begin());
      else spdlog::warn("robot {}: tick {}: dropped non-finite joints", id, tick.tick());
    }
    // The reference walks the lattice path: at a cell, it takes the next move from there;
    // between cells it goes on, unless the cell ahead became blocked (then it re-plans from
    // the cell it last reached, turning back at once).
    if (waypoint && occupancy[static_cast<std::size_t>(lat::Indexer(js).index(next))]) waypoint.reset();  // blocked ahead: re-plan now
    if (!waypoint) {
      const lat::Move mv = planner.next_move(at);
      next = mv.stay() ? at : mv.to;
      if (!mv.stay())
        waypoint = Eigen::Vector2d(unwrap_near(lat::joint_angle(js, 0, next[0]), q_ref[0]),
                                   unwrap_near(lat::joint_angle(js, 1, next[1]), q_ref[1]));
    }
    if (waypoint) {
      const Eigen::Vector2d d = *waypoint - q_ref;
      const double len = d.cwiseAbs().maxCoeff(), stepped = me.speed * dt;
      if (len <= stepped) {
        q_ref = *waypoint;
        at = next;
        waypoint.reset();
      } else {
        q_ref += d * (stepped / len);
      }
    }
    const Eigen::Vector2d a_d = kFilter * kFilter * (q_ref - q_d) - 2 * kFilter * v_d;  // critically damped
    v_d += a_d * dt;
    q_d += v_d * dt;
    const ctl::Vec q = Eigen::Vector2d(measured[0], measured[1]), qdot = Eigen::Vector2d(measured[2], measured[3]);
    const ctl::Torque tau = controller.step(q, qdot, q_d, v_d, a_d, dt);
    m::Command cmd;
    cmd.robot_id(id);
    cmd.tick(tick.tick());
    const lat::Vec2 nt = lat::arm_tip(spec, lat::joint_angle(js, 0, next[0]), lat::joint_angle(js, 1, next[1]));
    cmd.next().x(nt.x);
    cmd.next().y(nt.y);
    cmd.next().theta(lat::joint_angle(js, 0, next[0]) + lat::joint_angle(js, 1, next[1]));
    const bool finite = tau.total.allFinite();
    cmd.joint_torques({finite ? tau.total[0] : 0.0, finite ? tau.total[1] : 0.0});
    if (!finite) spdlog::error("robot {}: tick {}: the controller diverged (non-finite torque); commanding zero", id, tick.tick());
    io.command.write(cmd);
    bool reached = false;  // the world's rule (at_target_joints), for every target present
    for (const auto& tid : me.targets)
      if (target_present[tid] && sc.target(tid).joints)
        reached = reached || binn::world::at_target_joints(me, measured[0], measured[1], *sc.target(tid).joints);
    // Every tick: the links' hull changes with the joints, and peers rasterise it.
    io.state.write(state_of(tick.tick(), reached ? m::ROBOT_REACHED : (waypoint ? m::ROBOT_MOVING : m::ROBOT_STUCK), next));
    if (log.is_open() && !write_failed) {
      const lat::Vec2 td = lat::arm_tip(spec, q_d[0], q_d[1]), tm = lat::arm_tip(spec, measured[0], measured[1]);
      std::ostringstream line;
      line << tick.time() << ',' << q_d[0] << ',' << q_d[1] << ',' << measured[0] << ',' << measured[1] << ',' << tau.nn[0] << ','
           << tau.nn[1] << ',' << tau.pd[0] << ',' << tau.pd[1] << ',' << tau.total[0] << ',' << tau.total[1] << ',' << td.x << ','
           << td.y << ',' << tm.x << ',' << tm.y << '\n';
      if (!log.write(line.str())) log_failed(log.error() + "; the tracking log stops here");
    }
    if (landscape_every > 0 && tick.tick() % static_cast<std::uint64_t>(landscape_every) == 0) {
      m::LandscapeSlice ls;  // for viewers: the whole joint lattice (θ1 across, θ2 up), best effort
      ls.robot_id(id);
      ls.tick(tick.tick());
      ls.width(static_cast<std::uint32_t>(js.size(0)));
      ls.height(static_cast<std::uint32_t>(js.size(1)));
      ls.heading(0);
      const auto act = planner.network().activity();
      ls.activity().assign(act.begin(), act.end());
      io.landscape.write(ls);
    }
    if (!log_dir.empty() && landscape_snapshots && snapshot_every > 0 && tick.tick() % static_cast<std::uint64_t>(snapshot_every) == 0) {
      binn::world::Landscape l;  // the joint-space landscape, cell (i, j) = (θ1, θ2) = (i, j) · 360°/n
      l.robot = id;
      l.tick = static_cast<long long>(tick.tick());
      l.width = js.size(0);
      l.height = js.size(1);
      l.resolution = 360.0 / js.size(0);
      l.activity = planner.network().activity();
      try {
        binn::world::write_landscape(log_dir + "/" + binn::world::landscape_file_name(id, l.tick), l);
      } catch (const binn::world::WriteError& e) {
        spdlog::error("robot {}: {}; no more landscape snapshots", id, e.what());
        write_failed = true;
        landscape_snapshots = false;
      }
    }
    ++ticks;
  }
  spdlog::info("robot {}: {} ticks answered", id, ticks);
  if (log.is_open() && !log.close()) log_failed(log.error());
  if (summary_seen || !stop) io.state.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(stop ? 1.0 : 2.0));
  return write_failed || world_left ? 3 : 0;
}

}  // namespace binn::robot
