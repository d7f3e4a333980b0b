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
#include "binn/service/files.hpp"
#include "binn/service/landscape.hpp"
#include "binn/service/service.hpp"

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

// The controller: ch. 6 gains times the identity, the two-link regressor without gravity (the
// world is seen from above), W0 uniform in [0, 1] from the fixed seed.
ctl::Controller make_controller(const binn::scenario::ScenarioRobot& me) {
  ctl::Gains g;
  g.Kp = me.kp * ctl::Mat::Identity(2, 2);
  g.Kd = me.kd * ctl::Mat::Identity(2, 2);
  g.P = ctl::Mat::Identity(2, 2);
  g.Gamma = me.gamma * ctl::Mat::Identity(5, 5);
  return ctl::Controller(me.law == binn::scenario::ArmLaw::B ? ctl::Law::B : ctl::Law::A, g,
                         [](const ctl::Vec& q, const ctl::Vec& v, const ctl::Vec& a) { return ctl::two_link_regressor(q, v, a, 0.0); },
                         ctl::initial_weights(5, 1));
}

// One arm robot, step by step (issue 19: its 236-line run_arm split): its joint lattice and
// controller from the map (the constructor), the start (start), then per tick: the tick's
// inputs (take_inputs), the joint C-space (rasterise), the integration, the reference's walk
// along the lattice path (walk_reference), the filter and the controller (track), the command
// and state (answer), the tracking log, the landscape for viewers and snapshots.
class ArmRobot {
 public:
  ArmRobot(const binn::scenario::Scenario& sc, const std::string& id, RobotTopics& io, const m::WorldMap& map, int domain,
           const std::string& log_dir, int snapshot_every, int landscape_every, int threads);
  /// @returns 0, or the exit code (3: no world).
  int start();
  void run_ticks();
  int finish();

 private:
  void refresh_targets();
  m::RobotState state_of(std::uint64_t tick, m::RobotStatus status, const lat::Cell& next) const;
  bool take_inputs(const m::ClockTick& now);
  void rasterise();
  void walk_reference(double dt, const lat::Move& mv);
  ctl::Torque track(double dt);
  void answer(const m::ClockTick& tick, const ctl::Torque& tau);
  void log_tracking(const m::ClockTick& tick, const ctl::Torque& tau);
  void publish_landscape(std::uint64_t tick);
  void write_snapshot(std::uint64_t tick);
  void log_failed(const std::string& what);

  const binn::scenario::Scenario& sc_;
  const std::string id_;
  const binn::scenario::ScenarioRobot& me_;
  RobotTopics& io_;
  const int domain_;
  const std::string log_dir_;
  const int snapshot_every_, landscape_every_, threads_;
  const std::atomic<bool>& stop_ = binn::service::stop_requested();
  const lat::ArmSpec spec_;
  const std::vector<lat::Obstacle> statics_;
  const lat::Shape js_;
  lat::DynamicPlanner planner_;
  std::vector<std::uint8_t> occupancy_;
  std::vector<lat::Cell> target_cells_;
  std::map<std::string, bool> target_present_;
  ctl::Controller controller_;
  // Where the world has the arm: its start, or (restarted mid-run) its latest pose.
  std::array<double, 4> measured_;
  std::map<std::string, m::RobotPose> poses_;
  lat::Cell at_{};    // the cell the reference has reached
  lat::Cell next_{};  // the cell it walks to
  Eigen::Vector2d q_ref_, q_d_, v_d_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> waypoint_;  // the next cell's angles, near q_ref
  std::map<std::string, m::Obstacle> moving_;
  std::map<std::string, lat::Polygon> footprints_;
  std::set<std::string> bad_;
  std::vector<double> last_shapes_;  // the workspace last rasterised
  // The tracking log (every write checked: a failure is reported once, and the exit status is 3).
  binn::service::CheckedFile log_;
  bool write_failed_{false}, landscape_snapshots_{true};
  bool summary_seen_{false}, world_left_{false};
  std::uint64_t ticks_{0};
};

ArmRobot::ArmRobot(const binn::scenario::Scenario& sc, const std::string& id, RobotTopics& io, const m::WorldMap& map, int domain,
                   const std::string& log_dir, int snapshot_every, int landscape_every, int threads)
    : sc_(sc),
      id_(id),
      me_(sc.robot(id)),
      io_(io),
      domain_(domain),
      log_dir_(log_dir),
      snapshot_every_(snapshot_every),
      landscape_every_(landscape_every),
      threads_(threads),
      spec_(binn::scenario::arm_spec(me_)),
      statics_(static_obstacles(map, id)),
      js_(lat::arm_lattice(me_.joint_cells)),
      planner_(js_, me_.model, lat::NeighbourhoodSpec{}, threads),
      occupancy_(lat::arm_cspace(js_, spec_, std::span<const lat::Obstacle>(statics_), me_.clearance)),
      controller_(make_controller(me_)),
      measured_{me_.start_joints[0], me_.start_joints[1], 0.0, 0.0} {
  planner_.set_blocked(occupancy_);
  for (const auto& tid : me_.targets) target_present_[tid] = true;
  refresh_targets();
}

void ArmRobot::refresh_targets() {
  target_cells_.clear();
  for (const auto& tid : me_.targets)
    if (target_present_[tid]) {
      const auto& q = *sc_.target(tid).joints;
      target_cells_.push_back(joint_cell(js_, q[0], q[1]));
    }
  planner_.set_targets(target_cells_);
}

m::RobotState ArmRobot::state_of(std::uint64_t tick, m::RobotStatus status, const lat::Cell& next) const {
  m::RobotState st;
  st.robot_id(id_);
  st.tick(tick);
  st.kind(binn::scenario::kind_name(binn::scenario::RobotKind::Arm));
  // The links' hull in the frame of the world's pose of an arm (its tip, heading link 2's).
  const double th = measured_[0] + measured_[1];
  const lat::Vec2 tip = lat::arm_tip(spec_, measured_[0], measured_[1]);
  lat::Polygon fp = binn::scenario::arm_hull(me_, measured_[0], measured_[1]);
  for (auto& v : fp.v) {
    const double x = v.x + spec_.base.x - tip.x, y = v.y + spec_.base.y - tip.y;
    v = {std::cos(th) * x + std::sin(th) * y, -std::sin(th) * x + std::cos(th) * y};
  }
  st.footprint(binn::dds::to_wire(fp));
  st.pose().x(tip.x);
  st.pose().y(tip.y);
  st.pose().theta(th);
  const lat::Vec2 nt = lat::arm_tip(spec_, lat::joint_angle(js_, 0, next[0]), lat::joint_angle(js_, 1, next[1]));
  st.next().x(nt.x);
  st.next().y(nt.y);
  st.status(status);
  return st;
}

void ArmRobot::log_failed(const std::string& what) {
  if (!write_failed_) spdlog::error("robot {}: {}", id_, what);
  write_failed_ = true;
}

int ArmRobot::start() {
  if (!io_.clock.wait_for_writers(1, 30s)) {
    spdlog::error("robot {}: no world on domain {} within 30 s", id_, domain_);
    return 3;
  }
  spdlog::info("robot {}: arm, {}x{} joint lattice, model {}, controller law {}, {} thread{}, waiting for ticks", id_,
               js_.size(0), js_.size(1), lat::to_string(me_.model.model), me_.law == binn::scenario::ArmLaw::B ? "B" : "A", threads_,
               threads_ == 1 ? "" : "s");
  if (const auto q = io_.latest_pose(id_); q && q->joints().size() == 4) std::copy(q->joints().begin(), q->joints().end(), measured_.begin());
  next_ = at_ = joint_cell(js_, measured_[0], measured_[1]);
  io_.state.write(state_of(0, m::ROBOT_IDLE, at_));  // the hello (transient-local: written once)
  q_ref_ = q_d_ = Eigen::Vector2d(measured_[0], measured_[1]);
  if (!log_dir_.empty()) {
    log_ = binn::service::CheckedFile(log_dir_ + "/arm-" + id_ + ".csv");
    if (!log_.write("t,q1_d,q2_d,q1,q2,tau1_nn,tau2_nn,tau1_pd,tau2_pd,tau1,tau2,tip_x_d,tip_y_d,tip_x,tip_y\n"))
      log_failed(log_.error() + "; no tracking log");
  }
  return 0;
}

// Lockstep: this tick's poses and moving obstacles, all published before the tick.
bool ArmRobot::take_inputs(const m::ClockTick& now) {
  const std::uint64_t tick = now.tick();
  for (const auto& q : now.poses()) poses_[q.robot_id()] = q;
  for (const auto& o : io_.obstacles.take()) moving_[o.id()] = o;
  for (const auto& t : io_.targets.take())
    if (target_present_.count(t.id())) target_present_[t.id()] = t.present();
  for (const auto& r : sc_.robots) {
    const auto it = poses_.find(r.id);
    if (it == poses_.end() || it->second.tick() < tick) return false;
  }
  for (const auto& o : sc_.obstacles)
    if (o.dynamic() && (!moving_.count(o.id) || moving_.at(o.id).tick() < tick)) return false;
  return true;
}

// The workspace as it is now (static, present dynamic obstacles, peers at their poses) into the
// joint C-space, rasterised again only when it changed (its shapes' numbers, in order).
void ArmRobot::rasterise() {
  std::vector<lat::Obstacle> now = statics_;
  for (const auto& [oid, o] : moving_) {
    if (!o.present()) continue;
    if (const auto ob = binn::dds::to_obstacle(o.shape())) now.push_back(*ob);
    else if (bad_.insert(oid).second) spdlog::warn("robot {}: dropped a malformed shape of obstacle '{}'", id_, oid);
  }
  for (const auto& [pid, fp] : footprints_)
    if (const auto it = poses_.find(pid); it != poses_.end() && std::isfinite(it->second.pose().x()) && std::isfinite(it->second.pose().y()))
      now.push_back(lat::placed(fp, it->second.pose().x(), it->second.pose().y(), it->second.pose().theta()));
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
  if (shapes == last_shapes_) return;
  last_shapes_ = std::move(shapes);
  auto occ = lat::arm_cspace(js_, spec_, std::span<const lat::Obstacle>(now), me_.clearance);  // links grown by the clearance
  if (occ != occupancy_) {
    occupancy_ = std::move(occ);
    planner_.set_blocked(occupancy_);
  }
}

// The reference walks the lattice path: at a cell (or with the cell ahead blocked: run_ticks), it
// takes the cycle's move from there (eq. 2.8); between cells it goes on.
void ArmRobot::walk_reference(double dt, const lat::Move& mv) {
  if (!waypoint_) {
    next_ = mv.stay() ? at_ : mv.to;
    if (!mv.stay())
      waypoint_ = Eigen::Vector2d(unwrap_near(lat::joint_angle(js_, 0, next_[0]), q_ref_[0]),
                                  unwrap_near(lat::joint_angle(js_, 1, next_[1]), q_ref_[1]));
  }
  if (!waypoint_) return;
  const Eigen::Vector2d d = *waypoint_ - q_ref_;
  const double len = d.cwiseAbs().maxCoeff(), stepped = me_.speed * dt;
  if (len <= stepped) {
    q_ref_ = *waypoint_;
    at_ = next_;
    waypoint_.reset();
  } else {
    q_ref_ += d * (stepped / len);
  }
}

// The critically damped filter turns the reference into q_d, q̇_d, q̈_d; the controller
// (eq. 6.3–6.5 with 6.13, or 6.16–6.29) turns the measured joints into torques.
ctl::Torque ArmRobot::track(double dt) {
  const Eigen::Vector2d a_d = kFilter * kFilter * (q_ref_ - q_d_) - 2 * kFilter * v_d_;  // critically damped
  v_d_ += a_d * dt;
  q_d_ += v_d_ * dt;
  const ctl::Vec q = Eigen::Vector2d(measured_[0], measured_[1]), qdot = Eigen::Vector2d(measured_[2], measured_[3]);
  return controller_.step(q, qdot, q_d_, v_d_, a_d, dt);
}

void ArmRobot::answer(const m::ClockTick& tick, const ctl::Torque& tau) {
  m::Command cmd;
  cmd.robot_id(id_);
  cmd.tick(tick.tick());
  const lat::Vec2 nt = lat::arm_tip(spec_, lat::joint_angle(js_, 0, next_[0]), lat::joint_angle(js_, 1, next_[1]));
  cmd.next().x(nt.x);
  cmd.next().y(nt.y);
  cmd.next().theta(lat::joint_angle(js_, 0, next_[0]) + lat::joint_angle(js_, 1, next_[1]));
  const bool finite = tau.total.allFinite();
  cmd.joint_torques({finite ? tau.total[0] : 0.0, finite ? tau.total[1] : 0.0});
  if (!finite) spdlog::error("robot {}: tick {}: the controller diverged (non-finite torque); commanding zero", id_, tick.tick());
  io_.command.write(cmd);
  bool reached = false;  // the world's rule (at_target_joints), for every target present
  for (const auto& tid : me_.targets)
    if (target_present_[tid] && sc_.target(tid).joints)
      reached = reached || binn::scenario::at_target_joints(me_, measured_[0], measured_[1], *sc_.target(tid).joints);
  // Every tick: the links' hull changes with the joints, and peers rasterise it.
  io_.state.write(state_of(tick.tick(), reached ? m::ROBOT_REACHED : (waypoint_ ? m::ROBOT_MOVING : m::ROBOT_STUCK), next_));
}

void ArmRobot::log_tracking(const m::ClockTick& tick, const ctl::Torque& tau) {
  if (!log_.is_open() || write_failed_) return;
  const lat::Vec2 td = lat::arm_tip(spec_, q_d_[0], q_d_[1]), tm = lat::arm_tip(spec_, measured_[0], measured_[1]);
  std::ostringstream line;
  line << tick.time() << ',' << q_d_[0] << ',' << q_d_[1] << ',' << measured_[0] << ',' << measured_[1] << ',' << tau.nn[0] << ','
       << tau.nn[1] << ',' << tau.pd[0] << ',' << tau.pd[1] << ',' << tau.total[0] << ',' << tau.total[1] << ',' << td.x << ','
       << td.y << ',' << tm.x << ',' << tm.y << '\n';
  if (!log_.write(line.str())) log_failed(log_.error() + "; the tracking log stops here");
}

// For viewers: the whole joint lattice (θ1 across, θ2 up), best effort.
void ArmRobot::publish_landscape(std::uint64_t tick) {
  if (landscape_every_ <= 0 || tick % static_cast<std::uint64_t>(landscape_every_) != 0) return;
  m::LandscapeSlice ls;
  ls.robot_id(id_);
  ls.tick(tick);
  ls.width(static_cast<std::uint32_t>(js_.size(0)));
  ls.height(static_cast<std::uint32_t>(js_.size(1)));
  ls.heading(0);
  const auto act = planner_.network().activity();
  ls.activity().assign(act.begin(), act.end());
  io_.landscape.write(ls);
}

// The joint-space landscape, cell (i, j) = (θ1, θ2) = (i, j) · 360°/n, into the run folder.
void ArmRobot::write_snapshot(std::uint64_t tick) {
  if (log_dir_.empty() || !landscape_snapshots_ || snapshot_every_ <= 0 || tick % static_cast<std::uint64_t>(snapshot_every_) != 0) return;
  binn::service::Landscape l;
  l.robot = id_;
  l.tick = static_cast<long long>(tick);
  l.width = js_.size(0);
  l.height = js_.size(1);
  l.resolution = 360.0 / js_.size(0);
  l.activity = planner_.network().activity();
  try {
    binn::service::write_landscape(log_dir_ + "/" + binn::service::landscape_file_name(id_, l.tick), l);
  } catch (const binn::service::WriteError& e) {
    spdlog::error("robot {}: {}; no more landscape snapshots", id_, e.what());
    write_failed_ = true;
    landscape_snapshots_ = false;
  }
}

void ArmRobot::run_ticks() {
  for (;;) {
    const auto next_tick = io_.next_tick(stop_, id_, domain_);
    summary_seen_ = next_tick.what == RobotTopics::NextTick::What::Summary;
    world_left_ = next_tick.what == RobotTopics::NextTick::What::WorldLeft;
    if (next_tick.what != RobotTopics::NextTick::What::Tick) break;
    const m::ClockTick& tick = next_tick.tick;
    const double dt = tick.dt();
    io_.wait_for_tick([&] { return take_inputs(tick); }, stop_, id_, tick.tick());
    refresh_targets();
    io_.take_footprints(id_, footprints_);
    rasterise();
    // The planning cycle: integrated over the tick, then — the reference at a cell, or the cell
    // ahead blocked (re-plan from the cell it last reached, turning back at once) — the next move
    // from the cell it reached (its joint lattice is its motion rule).
    if (waypoint_ && occupancy_[static_cast<std::size_t>(lat::Indexer(js_).index(next_))]) waypoint_.reset();
    const auto d = planner_.cycle(dt, sc_.step, waypoint_ ? std::nullopt : std::optional<lat::Cell>(at_));
    if (const auto it = poses_.find(id_); it != poses_.end() && it->second.joints().size() == 4) {
      const auto& j = it->second.joints();
      if (std::all_of(j.begin(), j.end(), [](double x) { return std::isfinite(x); })) std::copy(j.begin(), j.end(), measured_.begin());
      else spdlog::warn("robot {}: tick {}: dropped non-finite joints", id_, tick.tick());
    }
    walk_reference(dt, d.move);
    const ctl::Torque tau = track(dt);
    answer(tick, tau);
    log_tracking(tick, tau);
    publish_landscape(tick.tick());
    write_snapshot(tick.tick());
    ++ticks_;
  }
}

int ArmRobot::finish() {
  spdlog::info("robot {}: {} ticks answered, {} skipped", id_, ticks_, io_.skipped_ticks());
  if (log_.is_open() && !log_.close()) log_failed(log_.error());
  if (summary_seen_ || !stop_) io_.state.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(stop_ ? 1.0 : 2.0));
  return write_failed_ || world_left_ ? 3 : 0;
}

}  // namespace

int run_arm(const binn::scenario::Scenario& sc, const std::string& id, int domain, const std::string& profile,
            const std::string& log_dir, int snapshot_every, int landscape_every, int threads) {
  RobotTopics io(domain, profile, binn::dds::Filter{}, std::nullopt, binn::dds::lease_for(sc.robots.size()));
  const auto map = io.wait_for_map(binn::service::stop_requested(), id);
  if (!map) return 0;
  ArmRobot arm(sc, id, io, *map, domain, log_dir, snapshot_every, landscape_every, threads);
  if (const int rc = arm.start(); rc != 0) return rc;
  arm.run_ticks();
  return arm.finish();
}

}  // namespace binn::robot
