// One run of binn-world, step by step: the run folder (prepare_run_folder), the DDS entities and
// the map (WorldRun's constructor), the robots' hellos (wait_for_robots), then per tick: events,
// the dynamic obstacles and targets, the poses and catches, the clock tick, the robots' answers
// (collect_answers), the Box2D step and its contacts; at the end the verdict and the summary
// (finish).
#include "world_run.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <numeric>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/service/files.hpp"
#include "binn/service/service.hpp"
#include "binn/world/simulation.hpp"

namespace binn::world {
using namespace binn::scenario;  // the scenario's types, read as the world's own
namespace {

using namespace std::chrono_literals;
namespace m = binn::msg;
using Clock = std::chrono::steady_clock;

// The run folder holds its own copy of the scenario (binn render draws from it), and its map
// beside it. @returns 0, or the exit code: 2 a folder that cannot be made (a file, under a
// file, no permission: bad input, before any DDS), 3 a copy that failed (a full disk).
int prepare_run_folder(const Scenario& sc, const std::string& out_dir) {
  if (out_dir.empty()) return 0;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    spdlog::error("world: --out {}: a file, not a folder", out_dir);
    return 2;
  }
  fs::create_directories(out_dir, ec);
  if (ec) {
    spdlog::error("world: --out {}: cannot create the folder: {}", out_dir, ec.message());
    return 2;
  }
  const fs::path copy = fs::path(out_dir) / "scenario.yaml";
  // A relative path inside the folder (no ".."), where the copy's relative reference points.
  auto inside = [](const fs::path& p) { return p.is_relative() && std::find(p.begin(), p.end(), fs::path("..")) == p.end(); };
  auto copy_over = [](const fs::path& from, const fs::path& to) {
    if (!fs::exists(to) || !fs::equivalent(from, to)) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  };
  try {
    if (fs::exists(copy) && fs::equivalent(sc.file, copy)) return 0;
    fs::copy_file(sc.file, copy, fs::copy_options::overwrite_existing);
    // Its map beside it, where the copy's relative `map.file` points (binn render reads it).
    if (!sc.map || !inside(fs::path(sc.map->written))) return 0;
    const fs::path map = fs::path(out_dir) / sc.map->written;
    fs::create_directories(map.parent_path());
    copy_over(sc.map->file, map);
    // A Nav2 map's image beside its YAML, where the YAML's relative `image` points.
    const fs::path iw(sc.map->image_written);
    if (sc.map->occupancy && inside(iw)) {
      const fs::path im = map.parent_path() / iw;
      fs::create_directories(im.parent_path());
      copy_over(sc.map->image, im);
    }
  } catch (const fs::filesystem_error& e) {  // a full disk: a system failure, before any DDS
    spdlog::error("world: --out {}: cannot copy the scenario into the run folder: {}", out_dir, e.what());
    return 3;
  }
  return 0;
}

std::vector<std::size_t> coordinating_robots(const Scenario& sc) {
  std::vector<std::size_t> team;
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    if (sc.coordinates(sc.robots[i])) team.push_back(i);
  return team;
}

class WorldRun {
 public:
  WorldRun(const Scenario& sc, const WorldOptions& o, binn::dds::Participant& p, binn::dds::WriterPresence<m::ClockTick>& clocks);
  /// Until every robot said hello and every reader and writer matched (and --observers).
  bool wait_for_robots();
  /// The ticks, until every robot reached, time.max or a stop signal.
  void run_ticks();
  /// The verdict, summary.json and binn/world/summary. @returns the exit code.
  int finish();

 private:
  void announce();
  void observers_have_tick_0();
  void follow_robots(std::uint64_t tick, double t);
  int live_count() const { return static_cast<int>(std::count(alive_.begin(), alive_.end(), true)); }
  int ready() const {
    return static_cast<int>(std::count_if(writer_of_.begin(), writer_of_.end(), [](const auto& w) { return w.has_value(); }));
  }
  int done() const { return static_cast<int>(std::count(reached_.begin(), reached_.end(), true)); }
  bool target_present(const ScenarioTarget& tg, double at) const { return tg.present(at) && !gone_.count(tg.id); }
  void fire_events(double t);
  void publish_obstacles_and_targets(double t);
  void publish_poses(double t);
  void judge_arrival(std::size_t i, const lattice::Vec2& q, const std::array<double, 4>& jq, double t);
  void collect_answers(double t);
  void relay_intents(Clock::time_point until, double t);
  bool take_intent(const m::Intent& x, const binn::dds::WriterKey& w, std::vector<std::optional<m::Intent>>& got);
  bool take_command(const m::Command& c, const binn::dds::WriterKey& cw, std::vector<bool>& answered);
  void step(double t);
  /// --end-fd: "ended" to the supervisor's pipe, before the summary is published.
  void announce_end() const;
  nlohmann::json summary_json(const m::RunSummary& s, const Verdict& verdict, bool success, const nlohmann::json& checks,
                              const nlohmann::json& refused_by, const std::string& ended) const;

  const Scenario& sc_;
  const WorldOptions& o_;
  binn::dds::Participant& p_;
  binn::dds::WriterPresence<m::ClockTick>& clocks_;
  const binn::dds::ParticipantKey own_;
  const int n_;
  binn::dds::Writer<m::WorldMap> map_w_;
  binn::dds::Writer<m::Target> target_w_;
  binn::dds::Writer<m::Obstacle> obst_w_;
  binn::dds::Writer<m::ClockTick> clock_w_;
  binn::dds::Writer<m::RobotPose> pose_w_;
  binn::dds::Writer<m::CollisionEvent> coll_w_;
  binn::dds::Writer<m::RunSummary> sum_w_;
  // Every command sample until taken (not the topic's keep-last 1 per robot_id): commands keyed
  // like a robot's from another writer (a stranger) would otherwise replace the robot's own before
  // the world took it, and hold a lockstep tick — or tick 0 — for its whole patience.
  binn::dds::Reader<m::Command> cmd_r_;
  binn::dds::Reader<m::RobotState> state_r_;
  // The coordination relay (docs/multi-robot.md): every coordinating robot's intent of a tick in,
  // one set of them out to every coordinating robot — k, not k², deliveries per tick.
  const std::vector<std::size_t> team_;  // scenario indices of the coordinating robots
  binn::dds::Reader<m::Intent> intent_r_;
  binn::dds::Writer<m::IntentSet> intents_w_;
  std::set<binn::dds::WriterKey> rejected_intents_;  // each logged once
  int partial_sets_{0};
  m::WorldMap wm_;
  Simulation sim_;
  std::map<std::string, std::size_t> index_;
  // Which state writer speaks for which robot: the first hello's participant's, while it lives;
  // then a restarted robot's (follow_robots).
  std::vector<std::optional<binn::dds::WriterKey>> writer_of_;
  std::set<binn::dds::WriterKey> ignored_hellos_, rejected_commands_, other_worlds_seen_;  // each logged once
  std::vector<bool> alive_;
  std::vector<int> refused_;  // commands that were not one lattice step (or a car's motion primitive)
  std::vector<bool> reached_;
  std::vector<double> reached_at_;
  // Catches: per robot the targets it caught (in order); targets gone (caught, and vanishing).
  std::vector<std::vector<std::string>> caught_;
  std::set<std::string> gone_;
  nlohmann::json catches_ = nlohmann::json::array();
  // Scenario events: each fires once, at its time or when its robot enters its region.
  std::map<std::string, bool> present_;  // switched obstacles
  std::vector<bool> fired_;
  nlohmann::json events_fired_ = nlohmann::json::array();
  std::vector<nlohmann::json> traj_;
  nlohmann::json arm_joints_ = nlohmann::json::object();  // arm robots: [t, q1, q2, q̇1, q̇2] per tick
  std::vector<double> least_clearance_;
  nlohmann::json collisions_ = nlohmann::json::array(), lost_ = nlohmann::json::array(), rejoined_ = nlohmann::json::array();
  int late_{0};
  std::vector<int> late_by_;  // per robot: ticks its answer did not come in time
  // Real time: the schedule (tick k due at origin_ + k·dt / factor; origin_ set once tick 0 is
  // answered) and how often and how far it slipped: a tick published over half a tick after it
  // was due moves the schedule on by as much, so that the robots still get a whole tick to answer.
  Clock::time_point origin_;
  int slipped_{0};
  double slip_s_{0.0};
  std::vector<double> round_trip_ms_;  // tick published -> every live robot's answer in (answered ticks)
  std::uint64_t k_{0};
  std::vector<m::RobotPose> tick_poses_;  // tick k's, for its ClockTick
  Clock::time_point run_start_, last_progress_, last_late_log_;
};

WorldRun::WorldRun(const Scenario& sc, const WorldOptions& o, binn::dds::Participant& p, binn::dds::WriterPresence<m::ClockTick>& clocks)
    : sc_(sc),
      o_(o),
      p_(p),
      clocks_(clocks),
      own_(p.key()),
      n_(static_cast<int>(sc.robots.size())),
      map_w_(p, "binn/world/map"),
      target_w_(p, "binn/world/targets"),
      obst_w_(p, "binn/world/obstacles"),
      clock_w_(p, "binn/clock"),
      pose_w_(p, "binn/world/robot_pose"),
      coll_w_(p, "binn/world/collisions"),
      sum_w_(p, "binn/world/summary"),
      cmd_r_(p, "binn/robot/command", false, {}, binn::dds::History::KeepAll),
      state_r_(p, "binn/robot/state", /*watch_liveliness=*/true),
      team_(coordinating_robots(sc)),
      intent_r_(p, "binn/robot/intent"),
      intents_w_(p, "binn/world/intents", binn::dds::intent_heartbeat_for(team_.size())),
      sim_(sc),
      writer_of_(sc.robots.size()),
      alive_(sc.robots.size(), true),
      refused_(sc.robots.size(), 0),
      reached_(sc.robots.size(), false),
      reached_at_(sc.robots.size(), -1.0),
      caught_(sc.robots.size()),
      fired_(sc.events.size(), false),
      traj_(sc.robots.size(), nlohmann::json::array()),
      least_clearance_(sc.robots.size(), std::numeric_limits<double>::infinity()),
      late_by_(sc.robots.size(), 0) {
  wm_.run_id(o.run_id);
  wm_.scenario(sc.name);
  wm_.width(sc.width);
  wm_.height(sc.height);
  wm_.resolution(sc.resolution);
  for (const auto& ob : sc.obstacles)
    if (!ob.dynamic()) wm_.static_obstacles().push_back(std::visit([](const auto& s) { return binn::dds::to_wire(s); }, ob.shape));
  announce();
  for (std::size_t i = 0; i < sc.robots.size(); ++i) index_[sc.robots[i].id] = i;
  for (const auto& ob : sc.obstacles)
    if (ob.switched) present_[ob.id] = ob.present;
  spdlog::info("world '{}': run {:016x}, waiting for {} robot(s) on domain {}", sc.name, o.run_id, n_, o.domain);
}

// The map and the targets at tick 0 (transient-local: late joiners get them too).
void WorldRun::announce() {
  map_w_.write(wm_);
  for (const auto& t : sc_.targets) {
    m::Target mt;
    mt.id(t.id);
    mt.pose().x(t.at.x);
    mt.pose().y(t.at.y);
    mt.pose().theta(t.heading);
    mt.present(true);
    target_w_.write(mt);
  }
}

// Robots' hellos and liveliness: lost when the writer that speaks for a robot loses its
// liveliness (lease: topics.cpp); back when a state arrives from a new writer for its id.
void WorldRun::follow_robots(std::uint64_t tick, double t) {
  for (const auto& [st, w] : state_r_.take_with_writer()) {
    const auto it = index_.find(st.robot_id());
    if (it == index_.end()) {
      spdlog::warn("world: dropped a state of unknown robot '{}'", st.robot_id());
      continue;
    }
    const std::size_t i = it->second;
    // With DDS Security, a state as robot ID only from a writer in the partition robot.ID,
    // where only robot ID's identity may write (binn/dds/security.hpp).
    if (!p_.writer_speaks_for(w, st.robot_id())) {
      if (ignored_hellos_.insert(w).second)
        spdlog::warn("world: ignored states as robot {} from writer {}: not written in partition {} (only robot {}'s identity "
                     "may write there)", st.robot_id(), binn::dds::to_string(w), binn::dds::robot_partition(st.robot_id()), st.robot_id());
      continue;
    }
    // A robot id belongs to the participant that said hello as it first, as long as that
    // one lives: another participant's hello (a stranger, a second robot with the same id,
    // a restart before its predecessor's lease ran out) is ignored until then (issue 16).
    if (writer_of_[i] && alive_[i] && binn::dds::participant_of(*writer_of_[i]) != binn::dds::participant_of(w)) {
      if (ignored_hellos_.insert(w).second)
        spdlog::warn("world: ignored a hello as robot {} from writer {}: {} is participant {}'s while it lives",
                     st.robot_id(), binn::dds::to_string(w), st.robot_id(), binn::dds::to_string(binn::dds::participant_of(*writer_of_[i])));
      continue;
    }
    writer_of_[i] = w;
    if (alive_[i]) continue;
    alive_[i] = true;
    rejoined_.push_back({{"robot", sc_.robots[i].id}, {"tick", tick}, {"time", t}});
    spdlog::info("world: robot {} rejoined at tick {} (t = {:.2f} s) from its pose ({:.2f}, {:.2f})", sc_.robots[i].id,
                 tick, t, sim_.position(i).x, sim_.position(i).y);
  }
  for (const auto& ch : state_r_.liveliness_changes()) {
    if (ch.alive) continue;
    for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
      if (!alive_[i] || writer_of_[i] != ch.writer) continue;  // an old writer of a restarted robot: no news
      alive_[i] = false;
      if (sim_.is_arm(i)) sim_.brake(i);  // an arm's joints brake and hold
      else sim_.hold(i);  // its body holds where it stands
      lost_.push_back({{"robot", sc_.robots[i].id}, {"tick", tick}, {"time", t}});
      spdlog::warn("world: robot {} lost at tick {} (t = {:.2f} s): liveliness expired; its body holds at ({:.2f}, {:.2f})",
                   sc_.robots[i].id, tick, t, sim_.position(i).x, sim_.position(i).y);
    }
  }
}

// A robot is ready when it says so (a state sample), which it does once its clock and pose
// readers have matched this world: tick 0 is then not lost to a half-finished discovery.
bool WorldRun::wait_for_robots() {
  auto last_announce = Clock::now();
  bool said_waiting = false;
  const bool all = binn::dds::wait_until([&] {
        follow_robots(0, 0.0);
        // Announced again every second until the run starts: on a lossy link (the 30 %-loss
        // test) a late-joining robot was seen to wait 30 s for the transient-local targets'
        // repair; a fresh sample reaches it at once. Robots keep only the latest sample.
        if (Clock::now() - last_announce > 1s) {
          announce();
          last_announce = Clock::now();
        }
        const int team_n = static_cast<int>(team_.size());
        const bool robots = ready() >= n_ && cmd_r_.matched() >= n_ && clock_w_.matched() >= n_ &&
                            intent_r_.matched() >= team_n && intents_w_.matched() >= team_n;
        // --observers: readers beside the robots (a recorder, a DDS tool) that must have every
        // tick from tick 0.
        const bool observers = clock_w_.matched() >= n_ + o_.observers && pose_w_.matched() >= o_.observers &&
                               obst_w_.matched() >= o_.observers;
        if (robots && !observers && !said_waiting) {
          said_waiting = true;
          spdlog::info("world: every robot ready; waiting for {} observer(s) before tick 0 (readers of binn/clock, "
                       "binn/world/robot_pose and binn/world/obstacles beside the robots')", o_.observers);
        }
        return robots && observers;
      }, std::chrono::milliseconds(static_cast<long>(o_.ready_wait * 1000)));
  if (all && !service::stop_requested()) return true;
  std::string missing;
  int shown = 0;
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (!writer_of_[i]) {
      if (shown++ < 20) missing += (missing.empty() ? "" : ", ") + sc_.robots[i].id;
    }
  if (shown > 20) missing += fmt::format(" and {} more", shown - 20);
  spdlog::error("world: only {} of {} robots ready within {} s{}{}; matched: {} command writer(s), {} clock reader(s){}{}",
                ready(), n_, o_.ready_wait, missing.empty() ? "" : "; not ready: ", missing, cmd_r_.matched(), clock_w_.matched(),
                team_.empty() ? std::string()
                              : fmt::format(", {} intent writer(s) and {} intent-set reader(s) of {} coordinating robots",
                                            intent_r_.matched(), intents_w_.matched(), team_.size()),
                o_.observers ? fmt::format(" ({} robots and {} observer(s) expected)", n_, o_.observers) : "");
  return false;
}

void WorldRun::fire_events(double t) {
  for (std::size_t e = 0; e < sc_.events.size(); ++e) {
    const auto& ev = sc_.events[e];
    if (fired_[e]) continue;
    const bool due = ev.at ? t + 1e-9 >= *ev.at : ev.enters->contains(sim_.position(index_.at(ev.robot)));
    if (!due) continue;
    fired_[e] = true;
    for (const auto& id : ev.obstacles) {
      present_[id] = ev.add;
      sim_.set_present(id, ev.add);
    }
    events_fired_.push_back({{"event", ev.text}, {"tick", k_}, {"time", t}});
    spdlog::info("world: tick {} (t = {:.2f} s): event {}", k_, t, ev.text);
  }
}

// Dynamic obstacles (moving, switched) and moving targets of tick k, before its poses and the
// tick itself.
void WorldRun::publish_obstacles_and_targets(double t) {
  for (const auto& ob : sc_.obstacles) {
    if (!ob.dynamic()) continue;
    m::Obstacle mo;
    mo.id(ob.id);
    mo.tick(k_);
    mo.shape(std::visit([](const auto& x) { return binn::dds::to_wire(x); }, ob.at(t)));
    if (ob.moving()) {
      const auto a = ob.motion->at(t), b = ob.motion->at(t + sc_.dt);
      mo.velocity().x((b[0] - a[0]) / sc_.dt);
      mo.velocity().y((b[1] - a[1]) / sc_.dt);
    }
    mo.present(ob.moving() || present_.at(ob.id));
    obst_w_.write(mo);
  }
  for (const auto& tg : sc_.targets) {
    if (!tg.dynamic()) continue;
    const auto q = tg.position(t);
    m::Target mt;
    mt.id(tg.id);
    mt.tick(k_);
    mt.pose().x(q.x);
    mt.pose().y(q.y);
    mt.pose().theta(tg.heading);
    mt.present(target_present(tg, t));
    target_w_.write(mt);
  }
}

// Every robot's pose of tick k (an arm's: its tip, with its joints), its trajectory, its least
// clearance, and whether it reached (judge_arrival).
void WorldRun::publish_poses(double t) {
  tick_poses_.clear();
  for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
    const auto q = sim_.position(i);
    m::RobotPose rp;
    rp.robot_id(sc_.robots[i].id);
    rp.tick(k_);
    rp.pose().x(q.x);
    rp.pose().y(q.y);
    rp.pose().theta(sim_.heading(i));
    std::array<double, 4> jq{};
    if (sim_.is_arm(i)) {  // an arm: pose is its tip (heading: link 2's), joints q1, q2, q̇1, q̇2
      jq = sim_.joints(i);
      rp.joints().assign(jq.begin(), jq.end());
      arm_joints_[sc_.robots[i].id].push_back({t, jq[0], jq[1], jq[2], jq[3]});
    }
    pose_w_.write(rp);
    tick_poses_.push_back(std::move(rp));
    traj_[i].push_back({t, q.x, q.y, sim_.heading(i)});
    const auto& rb = sc_.robots[i];
    if (rb.is_arm() || rb.kind == RobotKind::Point)  // its least clearance from the obstacles there now
      for (const auto& ob : sc_.obstacles)
        if (ob.moving() || (ob.switched ? present_.at(ob.id) : ob.present))
          least_clearance_[i] = std::min(least_clearance_[i], clearance(rb, q, jq[0], jq[1], ob.at(t)));
    judge_arrival(i, q, jq, t);
  }
}

// Robot i's catches and arrival at tick k, by the one rule of "reached" (at_target).
void WorldRun::judge_arrival(std::size_t i, const lattice::Vec2& q, const std::array<double, 4>& jq, double t) {
  const auto& rb = sc_.robots[i];
  if (sc_.success.together) {  // on its (one) target now, or not
    // At its target's cell centre (a tenth of a cell): arrived, not passing by.
    const auto& tg = sc_.target(rb.targets[0]);
    const bool on = at_target(rb, sc_.resolution, q, sim_.heading(i), tg.position(t), tg.heading, true);
    if (on && !reached_[i]) {
      reached_[i] = true, reached_at_[i] = t;
      if (caught_[i].empty()) caught_[i].push_back(rb.targets[0]);
      catches_.push_back({{"robot", rb.id}, {"target", rb.targets[0]}, {"tick", k_}, {"time", t}});
    } else if (!on && reached_[i]) {
      reached_[i] = false, reached_at_[i] = -1.0;
      catches_.push_back({{"robot", rb.id}, {"target", rb.targets[0]}, {"tick", k_}, {"time", t}, {"left", true}});
    }
    return;
  }
  if (reached_[i]) return;
  for (const auto& tid : rb.targets) {
    const auto& tg = sc_.target(tid);
    if (!target_present(tg, t) || std::find(caught_[i].begin(), caught_[i].end(), tid) != caught_[i].end()) continue;
    const bool at = rb.is_arm() ? at_target_joints(rb, jq[0], jq[1], *tg.joints)
                                : at_target(rb, sc_.resolution, q, sim_.heading(i), tg.position(t), tg.heading);
    if (!at) continue;
    caught_[i].push_back(tid);
    catches_.push_back({{"robot", rb.id}, {"target", tid}, {"tick", k_}, {"time", t}});
    spdlog::info("world: tick {} (t = {:.2f} s): {} caught {}", k_, t, rb.id, tid);
    if (tg.vanish_when_caught) gone_.insert(tid);  // (every target of a catch-all robot: the loader marks them)
  }
  const bool done_i = rb.catch_mode == ScenarioRobot::Catch::All ? caught_[i].size() == rb.targets.size() : !caught_[i].empty();
  if (done_i) reached_[i] = true, reached_at_[i] = t;
}

// One command: from the robot's own participant (and partition), for this tick, one lattice
// step (a car: one of its primitives) — or refused, and its body holds. @returns whether it
// answered this tick.
bool WorldRun::take_command(const m::Command& c, const binn::dds::WriterKey& cw, std::vector<bool>& answered) {
  const auto it = index_.find(c.robot_id());
  if (it == index_.end() || !std::isfinite(c.next().x()) || !std::isfinite(c.next().y())) {
    spdlog::warn("world: dropped a command from '{}' (unknown robot or non-finite)", c.robot_id());
    return false;
  }
  const std::size_t i = it->second;
  const auto& tq = c.joint_torques();
  if (sim_.is_arm(i) && (tq.size() != 2 || !std::isfinite(tq[0]) || !std::isfinite(tq[1]))) {
    spdlog::warn("world: dropped a command from arm '{}': expected two finite joint torques, got {}", c.robot_id(), tq.size());
    return false;
  }
  // Only the participant that said hello as the robot commands it (issue 16), and with DDS
  // Security only from the robot's partition.
  if (!p_.writer_speaks_for(cw, c.robot_id())) {
    if (rejected_commands_.insert(cw).second)
      spdlog::warn("world: rejected commands for robot {} from writer {}: not written in partition {} (only robot {}'s "
                   "identity may write there)", c.robot_id(), binn::dds::to_string(cw), binn::dds::robot_partition(c.robot_id()), c.robot_id());
    return false;
  }
  if (const auto& owner = writer_of_[i]; !owner || binn::dds::participant_of(*owner) != binn::dds::participant_of(cw)) {
    if (rejected_commands_.insert(cw).second)
      spdlog::warn("world: rejected commands for robot {} from writer {}: not from participant {}, which said hello as {}",
                   c.robot_id(), binn::dds::to_string(cw), owner ? binn::dds::to_string(binn::dds::participant_of(*owner)) : "(none yet)",
                   c.robot_id());
    return false;
  }
  if (c.tick() != k_ || answered[i] || !alive_[i]) return false;
  answered[i] = true;
  if (sim_.is_arm(i)) {
    sim_.torque(i, tq[0], tq[1]);
  } else if (!sim_.one_step(i, {c.next().x(), c.next().y()}, c.next().theta())) {
    // Not one lattice step from where its body is (a car: not one of its motion
    // primitives): a planner's fault (or a stranger's sample); executing it would drive the
    // body straight through whatever lies between, or sideways. The body holds, the
    // command is counted, and the run fails.
    if (refused_[i]++ < 3) {
      const auto at = sim_.position(i);
      if (sc_.robots[i].kind == RobotKind::Car)
        spdlog::error("world: tick {}: refused a command of '{}' to ({:.3f}, {:.3f}, {:.1f}°): not one of its motion primitives "
                      "from its body's node at ({:.3f}, {:.3f}, {:.1f}°); it holds",
                      k_, c.robot_id(), c.next().x(), c.next().y(), c.next().theta() * 180 / std::numbers::pi, at.x, at.y,
                      sim_.heading(i) * 180 / std::numbers::pi);
      else
        spdlog::error("world: tick {}: refused a command of '{}' to ({:.3f}, {:.3f}): not a neighbouring cell of its body's at "
                      "({:.3f}, {:.3f}); it holds",
                      k_, c.robot_id(), c.next().x(), c.next().y(), at.x, at.y);
    }
    sim_.hold(i);
  } else {
    sim_.command(i, {c.next().x(), c.next().y()}, c.next().theta());
  }
  return true;
}

// Publishes tick k and takes the robots' answers. Lockstep: waits for every live robot (up to
// the late timeout; tick 0 as long as the start may take: the first samples between every pair
// of 64 robots took over 5 s on two cores, and a robot late at tick 0 was decided for as a
// fixed obstacle by its peers). Real time: until the next tick is due on the wall clock
// (tick 0 as in lockstep: the clock starts once it is answered); whoever has not answered
// keeps its last command. A world that falls behind slips its schedule (origin_).
void WorldRun::collect_answers(double t) {
  m::ClockTick tick;
  tick.tick(k_);
  tick.time(t);
  tick.dt(sc_.dt);
  tick.poses(tick_poses_);
  const auto published = Clock::now();
  clock_w_.write(tick);
  std::vector<bool> answered(sc_.robots.size(), false);
  int answers = 0;
  const double patience = k_ == 0 ? std::max(o_.late_timeout, o_.ready_wait) : o_.late_timeout;
  const bool paced = o_.real_time > 0 && k_ > 0;  // tick 0 (the start) waits as in lockstep
  const auto wall = [&](double sim) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim / o_.real_time));
  };
  if (paced && published - (origin_ + wall(t)) > wall(sc_.dt / 2)) {
    // Behind its schedule (a stalled or starved world): the schedule slips, rather than
    // publishing the missed ticks back to back with no time left to answer them (every robot
    // late, its commands dropped: session 14's collapse from k = 20 robots).
    const auto behind = published - (origin_ + wall(t));
    origin_ += behind;
    ++slipped_;
    slip_s_ += std::chrono::duration<double>(behind).count();
    if (Clock::now() - last_late_log_ > 1s) {
      spdlog::warn("world: tick {}: {:.3f} s behind the wall clock; the schedule slips ({} tick(s), {:.2f} s so far)", k_,
                   std::chrono::duration<double>(behind).count(), slipped_, slip_s_);
      last_late_log_ = Clock::now();
    }
  }
  const auto deadline = paced ? origin_ + wall(t + sc_.dt)
                              : Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(patience));
  follow_robots(k_, t);
  for (const auto& w : clocks_.others(own_))  // another world came up beside this run (it should refuse to start)
    if (other_worlds_seen_.insert(w).second)
      spdlog::warn("world: another binn/clock writer {} (participant {}) on domain {}: this run ignores it", binn::dds::to_string(w),
                   binn::dds::to_string(binn::dds::participant_of(w)), o_.domain);
  // Coordinating robots at rest answer only once they have the tick's intents: relay them first
  // (commands meanwhile queue in the reader). Real time: a set goes out by three quarters of the
  // window at the latest, so that the robots at rest can still answer.
  if (!team_.empty()) relay_intents(paced ? published + (deadline - published) * 3 / 4 : deadline, t);
  while (answers < live_count() && Clock::now() < deadline && !service::stop_requested()) {
    cmd_r_.wait(5ms);
    follow_robots(k_, t);
    for (const auto& [c, cw] : cmd_r_.take_with_writer())
      if (take_command(c, cw, answered)) ++answers;
  }
  if (answers >= live_count())
    round_trip_ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - published).count());
  if (answers < live_count()) {
    ++late_;
    for (std::size_t i = 0; i < sc_.robots.size(); ++i)
      if (alive_[i] && !answered[i]) ++late_by_[i];
    if (o_.real_time <= 0 || Clock::now() - last_late_log_ > 1s) {
      spdlog::warn("world: tick {}: {} robot(s) late; their last commands stand", k_, live_count() - answers);
      last_late_log_ = Clock::now();
    }
  }
  // Real time: the step happens when the tick is due, not before; the clock starts with tick 0's answers.
  if (paced) std::this_thread::sleep_until(deadline);
  else if (o_.real_time > 0) origin_ = Clock::now() - wall(t + sc_.dt);
}

// One intent: from the participant that said hello as its robot (with DDS Security, written in
// its partition), of this tick, from a coordinating robot — or dropped (a stranger's: logged once
// per writer). @returns whether it was taken.
bool WorldRun::take_intent(const m::Intent& x, const binn::dds::WriterKey& w, std::vector<std::optional<m::Intent>>& got) {
  const auto it = index_.find(x.robot_id());
  const auto slot = it == index_.end() ? team_.end() : std::find(team_.begin(), team_.end(), it->second);
  const auto& owner = slot == team_.end() ? std::optional<binn::dds::WriterKey>() : writer_of_[*slot];
  if (slot == team_.end() || !p_.writer_speaks_for(w, x.robot_id()) || !owner ||
      binn::dds::participant_of(*owner) != binn::dds::participant_of(w)) {
    if (rejected_intents_.insert(w).second)
      spdlog::warn("world: not relaying intents as robot '{}' from writer {}: {}", x.robot_id(), binn::dds::to_string(w),
                   slot == team_.end() ? "not a coordinating robot of this run"
                   : owner ? fmt::format("not from participant {}, which said hello as {}", binn::dds::to_string(binn::dds::participant_of(*owner)), x.robot_id())
                           : std::string("that robot has not said hello"));
    return false;
  }
  if (x.tick() != k_) return false;  // a late one of an earlier tick (its set has gone out)
  got[static_cast<std::size_t>(slot - team_.begin())] = x;
  return true;
}

// The coordination relay of tick k: every live coordinating robot's intent of the tick in (until
// `until`), then one IntentSet of them out, in the scenario's order; a partial set says so.
void WorldRun::relay_intents(Clock::time_point until, double t) {
  std::vector<std::optional<m::Intent>> got(team_.size());
  auto missing = [&] {
    int n = 0;
    for (std::size_t s = 0; s < team_.size(); ++s)
      if (alive_[team_[s]] && !got[s]) ++n;
    return n;
  };
  auto take = [&] {
    for (const auto& [x, w] : intent_r_.take_with_writer()) take_intent(x, w, got);
  };
  take();
  while (missing() > 0 && Clock::now() < until && !service::stop_requested()) {
    intent_r_.wait(2ms);
    follow_robots(k_, t);
    take();
  }
  m::IntentSet set;
  set.tick(k_);
  const int left = missing();
  set.complete(left == 0);
  for (auto& x : got)
    if (x) set.intents().push_back(std::move(*x));
  intents_w_.write(set);
  if (left > 0 && partial_sets_++ < 5)
    spdlog::warn("world: tick {}: relayed the intents of {} of {} coordinating robots ({} missing when the set was due)", k_,
                 set.intents().size(), team_.size(), left);
}

// The Box2D step of tick k; its contacts as collision events.
void WorldRun::step(double t) {
  for (const auto& ct : sim_.step(sc_.dt)) {
    m::CollisionEvent e;
    e.tick(k_);
    e.time(t);
    e.robot_id(ct.robot);
    e.other_id(ct.other);
    e.point().x(ct.point.x);
    e.point().y(ct.point.y);
    coll_w_.write(e);
    collisions_.push_back({{"tick", k_}, {"time", t}, {"robot", ct.robot}, {"other", ct.other}});
    spdlog::warn("world: collision at t = {:.2f}: {} with {}", t, ct.robot, ct.other);
  }
}

// --observers: a reader the world's writer has matched may not yet have matched the writer on
// its side, and then drops what it is sent; tick 0 stays in the writers' history (keep-last)
// and is sent again once it has, but a later tick would replace it. So before tick 1 every
// matched reader acknowledges tick 0's obstacles, poses and clock tick: from then on the
// observers hear every tick (without it, a test observer's first tick was once tick 68).
void WorldRun::observers_have_tick_0() {
  if (o_.observers == 0) return;
  const eprosima::fastrtps::Duration_t patience(o_.ready_wait);
  const bool acked = obst_w_.get()->wait_for_acknowledgments(patience) == binn::dds::RETCODE_OK_ &&
                     pose_w_.get()->wait_for_acknowledgments(patience) == binn::dds::RETCODE_OK_ &&
                     clock_w_.get()->wait_for_acknowledgments(patience) == binn::dds::RETCODE_OK_;
  if (!acked)
    spdlog::warn("world: tick 0 not acknowledged by every observer within {} s; an observer may miss ticks", o_.ready_wait);
  else
    spdlog::info("world: tick 0 acknowledged by every reader, the {} observer(s) included", o_.observers);
}

void WorldRun::run_ticks() {
  run_start_ = last_progress_ = Clock::now();
  last_late_log_ = run_start_ - 1h;
  if (o_.real_time > 0) spdlog::info("world: real-time mode, {}x the wall clock", o_.real_time);
  for (;; ++k_) {
    const double t = static_cast<double>(k_) * sc_.dt;
    fire_events(t);
    publish_obstacles_and_targets(t);
    publish_poses(t);
    if (k_ == 0) observers_have_tick_0();
    if (done() == n_ || t >= sc_.max_time || service::stop_requested()) break;
    collect_answers(t);
    step(t);
    if (const auto now = Clock::now(); now - last_progress_ > 1s) {
      spdlog::info("world: tick {} (t = {:.1f} s), {}/{} reached, {} collision(s), {} lost", k_, t, done(), n_, collisions_.size(),
                   n_ - live_count());
      last_progress_ = now;
    }
  }
}

// A robot ends once it has the summary; a supervisor that reads this line first knows that a
// robot ending from now on ended after the run's end (summary.json, the other sign, may be
// unwritable: a full disk). SIGPIPE is held back for the write: a supervisor gone is a warning.
void WorldRun::announce_end() const {
  if (o_.end_fd < 0) return;
  sigset_t pipe_sig, old;
  sigemptyset(&pipe_sig);
  sigaddset(&pipe_sig, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_sig, &old);
  static constexpr char kLine[] = "ended\n";
  if (write(o_.end_fd, kLine, sizeof kLine - 1) != static_cast<ssize_t>(sizeof kLine - 1))
    spdlog::warn("world: --end-fd {}: cannot write: {}", o_.end_fd, std::strerror(errno));
  const timespec now{0, 0};
  while (sigtimedwait(&pipe_sig, nullptr, &now) == SIGPIPE) {
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  close(o_.end_fd);
}

nlohmann::json WorldRun::summary_json(const m::RunSummary& s, const Verdict& verdict, bool success, const nlohmann::json& checks,
                                      const nlohmann::json& refused_by, const std::string& ended) const {
  nlohmann::json j{{"scenario", sc_.name},  {"ticks", k_},           {"time", s.time()},     {"success", success}, {"deviations", verdict.deviations},
                   {"reached", s.reached()}, {"collisions", collisions_}, {"late_ticks", late_}, {"slipped_ticks", slipped_}, {"slip_s", slip_s_}, {"mode", o_.real_time > 0 ? "real-time" : "lockstep"}, {"real_time_factor", o_.real_time},
                   {"wall_s", std::chrono::duration<double>(Clock::now() - run_start_).count()}, {"lost", lost_}, {"rejoined", rejoined_}, {"detail", s.detail()},
                   {"refused_commands", refused_by}, {"ended", ended}};
  nlohmann::json lb = nlohmann::json::object();  // which robots were late, how often
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (late_by_[i] > 0) lb[sc_.robots[i].id] = late_by_[i];
  j["late_by_robot"] = lb;
  j["partial_intent_sets"] = partial_sets_;
  j["round_trip_ms"] = {{"median", binn::lattice::percentile(round_trip_ms_, 0.5)},
                        {"p99", binn::lattice::percentile(round_trip_ms_, 0.99)},
                        {"max", binn::lattice::percentile(round_trip_ms_, 1.0)},
                        {"ticks", round_trip_ms_.size()}};
  nlohmann::json robots;
  for (std::size_t i = 0; i < sc_.robots.size(); ++i) robots[sc_.robots[i].id] = traj_[i];
  j["trajectories"] = robots;
  nlohmann::json ra = nlohmann::json::object();  // when each robot reached (together: last arrived at) its target
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (reached_[i]) ra[sc_.robots[i].id] = reached_at_[i];
  j["reached_at"] = ra;
  if (!arm_joints_.empty()) j["joints"] = arm_joints_;
  nlohmann::json cl = nlohmann::json::object();  // arms and point robots: least clearance from the obstacles, m
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (std::isfinite(least_clearance_[i])) cl[sc_.robots[i].id] = least_clearance_[i];
  j["clearance"] = cl;
  j["checks"] = checks;
  j["events"] = events_fired_;
  j["catches"] = catches_;
  return j;
}

int WorldRun::finish() {
  const int done_n = done();
  // Why the run ended: by itself (every robot reached, or time.max), or stopped by a signal
  // (the launcher's SIGTERM when a robot crashed or on Ctrl-C; it adds which, `stopped_by`).
  const int sig = service::stop_signal();
  const std::string ended = service::stop_requested() ? std::string("stopped by signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")"
                            : done_n == n_   ? "every robot reached its target"
                                             : "time.max (" + fmt::format("{}", sc_.max_time) + " s)";
  RunRecord record;
  for (const auto& tr : traj_) {
    record.trajectories.emplace_back();
    for (const auto& q : tr) record.trajectories.back().push_back({q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()});
  }
  record.reached_at = reached_at_;
  record.collisions = collisions_.size();
  record.caught = caught_;
  record.clearance = least_clearance_;
  record.refused = refused_;
  const auto verdict = judge(sc_, record);
  const int refused_total = std::accumulate(refused_.begin(), refused_.end(), 0);
  const bool success = verdict.success && refused_total == 0;
  nlohmann::json checks = nlohmann::json::array();
  std::string failed;
  nlohmann::json refused_by = nlohmann::json::object();
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (refused_[i] > 0) refused_by[sc_.robots[i].id] = refused_[i];
  if (refused_total > 0) {
    failed = std::to_string(refused_total) + " command(s) refused: not one lattice step or motion primitive (" + refused_by.dump() + ")";
    spdlog::warn("world: {}", failed);
  }
  for (const auto& c : verdict.checks) {
    nlohmann::json cj{{"check", c.what}, {"status", c.status_name()}, {"passed", c.status == Check::Status::Passed}, {"measured", c.detail}};
    if (!c.thesis.empty()) cj["thesis"] = c.thesis, cj["why"] = c.why;
    checks.push_back(cj);
    switch (c.status) {
      case Check::Status::Passed: spdlog::info("world: check passed: {} ({})", c.what, c.detail); break;
      case Check::Status::Deviation:
        spdlog::warn("world: check DEVIATES from the thesis: {} ({}); why: {}", c.what, c.detail, c.why);
        break;
      case Check::Status::Failed:
        spdlog::warn("world: check FAILED: {} ({})", c.what, c.detail);
        failed += (failed.empty() ? "" : "; ") + c.what + " (" + c.detail + ")";
        break;
    }
  }
  m::RunSummary s;
  s.scenario(sc_.name);
  s.ticks(k_);
  s.time(static_cast<double>(k_) * sc_.dt);
  for (std::size_t i = 0; i < sc_.robots.size(); ++i)
    if (reached_[i]) s.reached().push_back(sc_.robots[i].id);
  s.collisions(static_cast<std::uint32_t>(collisions_.size()));
  s.success(success);
  const std::string tally = std::to_string(done_n) + "/" + std::to_string(n_) + " reached, " +
                            std::to_string(collisions_.size()) + " collision(s)";
  s.deviations(static_cast<std::uint32_t>(verdict.deviations));
  const std::string deviating = verdict.deviations == 0 ? std::string()
                                : "; " + std::to_string(verdict.deviations) + " check(s) deviate from the thesis, as the scenario states";
  s.detail(success ? (done_n == n_ && collisions_.empty() ? std::string("every robot reached its target without collision")
                                                          : tally + "; every check held") + deviating
                   : tally + "; failed: " + failed);
  bool summary_lost = false;  // summary.json could not be written (exit 3)
  if (!o_.out_dir.empty()) {
    std::error_code mkdir_ec;
    std::filesystem::create_directories(o_.out_dir, mkdir_ec);  // gone meanwhile: the write below says why
    // Written whole (a temporary file, renamed) before the summary is published: a launcher
    // that finds this run's summary.json knows the run has ended.
    try {
      service::write_file_atomically(std::filesystem::path(o_.out_dir) / "summary.json",
                            summary_json(s, verdict, success, checks, refused_by, ended).dump(2) + "\n");
    } catch (const service::WriteError& e) {
      spdlog::error("world: {}; the run's summary is only on binn/world/summary", e.what());
      summary_lost = true;
    }
  }
  announce_end();
  sum_w_.write(s);
  spdlog::info("world: done at t = {:.2f} s: {}", s.time(), s.detail());
  // Every collision event and the summary reach the readers before this writer goes away
  // (reliable: lost packets are repaired; bounded, so a dead reader cannot hold the world).
  // (Shorter when stopped by a signal: the launcher that sent it waits 5 s before SIGKILL.)
  const eprosima::fastrtps::Duration_t patience(service::stop_requested() ? 1.0 : 3.0);
  coll_w_.get()->wait_for_acknowledgments(patience);
  sum_w_.get()->wait_for_acknowledgments(patience);
  return summary_lost ? 3 : !success ? 1 : verdict.deviations > 0 ? kExitDeviation : 0;
}

}  // namespace

int run_world(const Scenario& sc, const WorldOptions& o) {
  if (const int rc = prepare_run_folder(sc, o.out_dir); rc != 0) return rc;
  binn::dds::set_participant_name("binn-world " + sc.name);  // what discovery shows (binn echo --list --live)
  binn::dds::Participant p(o.domain, o.profile.empty() ? binn::dds::default_profile_file() : o.profile, "",
                           binn::dds::lease_for(sc.robots.size()));
  if (sc.map && sc.map->occupancy)
    spdlog::info("world: map {}: {}x{} cells of {} m; a point of the map's frame is this world's point + ({}, {}) m",
                 sc.map->written, sc.map->width, sc.map->height, sc.map->cell, sc.map->frame_offset.x, sc.map->frame_offset.y);
  if (sc.map && sc.map->unknown_grey_read_as_free > 0)
    spdlog::warn("world: map {}: {} pixel(s) of map_saver's unknown grey (205) read as free, as Nav2 reads them with its "
                 "free_thresh above 0.196; set free_thresh: 0.196 in the map's YAML to keep unexplored space blocked",
                 sc.map->written, sc.map->unknown_grey_read_as_free);
  // One world per domain (issue 16): a second one would take the first's robots' hellos and
  // commands, and its robots the first's ticks. Before this world writes anything, it looks
  // for another participant's binn/clock writer; one still there a lease later (this run's
  // lease + 1 s: a world killed lately vanishes when its lease runs out) makes it refuse to
  // start (exit 2).
  binn::dds::WriterPresence<m::ClockTick> clocks(p, "binn/clock");
  if (const auto other = binn::dds::lingering_writer(clocks, p.key(), o.exclusive_wait, binn::dds::lease_for(sc.robots.size()) + 1.0)) {
    spdlog::error("world: another binn-world is running on domain {} (its binn/clock writer {}): refusing to start; give this "
                  "run its own --domain (a world killed lately counts until its lease runs out)",
                  o.domain, binn::dds::to_string(*other));
    return 2;
  }
  WorldRun run(sc, o, p, clocks);
  if (!run.wait_for_robots()) return 3;
  run.run_ticks();
  return run.finish();
}

}  // namespace binn::world
