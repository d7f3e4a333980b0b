// binn-world — the Box2D world of a scenario over DDS, in lockstep: publish tick k with every
// robot's pose, wait until every live robot has answered k (or a timeout: the robot is
// reported late and its last command stands), step, report contacts, repeat; then a summary.
// A robot whose state writer loses liveliness (killed, hung, cut off) is reported lost: its
// body holds where it stands, the world stops waiting for it, and the peers keep avoiding it
// (they see its pose); a robot with the same id that says hello again rejoins from there.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <numeric>
#include <cstring>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <map>
#include <set>
#include <numbers>
#include <optional>
#include <thread>
#include <nlohmann/json.hpp>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/world/files.hpp"
#include "binn/world/service.hpp"
#include "binn/world/simulation.hpp"

namespace {

std::atomic<bool>& g_stop = binn::world::stop_requested();

using namespace std::chrono_literals;
namespace m = binn::msg;

// real_time > 0: real-time mode, simulated time runs at real_time x the wall clock; 0: lockstep.
int run(const binn::world::Scenario& sc, int domain, const std::string& profile, const std::string& out_dir,
        double late_timeout, double real_time, double ready_wait, int observers, double exclusive_wait, std::uint64_t run_id) {
  // The run folder holds its own copy of the scenario (binn render draws from it). One that
  // cannot be made (a file, under a file, no permission) is bad input: exit 2, before any DDS.
  if (!out_dir.empty()) {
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
    try {
    if (!fs::exists(copy) || !fs::equivalent(sc.file, copy)) {
      fs::copy_file(sc.file, copy, fs::copy_options::overwrite_existing);
      // Its map beside it, where the copy's relative `map.file` points (binn render reads it).
      const auto& w = sc.map ? fs::path(sc.map->written) : fs::path();
      if (sc.map && w.is_relative() && std::find(w.begin(), w.end(), fs::path("..")) == w.end()) {
        const fs::path m = fs::path(out_dir) / sc.map->written;
        fs::create_directories(m.parent_path());
        if (!fs::exists(m) || !fs::equivalent(sc.map->file, m)) fs::copy_file(sc.map->file, m, fs::copy_options::overwrite_existing);
        // A Nav2 map's image beside its YAML, where the YAML's relative `image` points.
        const fs::path iw(sc.map->image_written);
        if (sc.map->occupancy && iw.is_relative() && std::find(iw.begin(), iw.end(), fs::path("..")) == iw.end()) {
          const fs::path im = m.parent_path() / iw;
          fs::create_directories(im.parent_path());
          if (!fs::exists(im) || !fs::equivalent(sc.map->image, im)) fs::copy_file(sc.map->image, im, fs::copy_options::overwrite_existing);
        }
      }
    }
    } catch (const fs::filesystem_error& e) {  // a full disk: a system failure, before any DDS
      spdlog::error("world: --out {}: cannot copy the scenario into the run folder: {}", out_dir, e.what());
      return 3;
    }
  }
  binn::dds::set_participant_name("binn-world " + sc.name);  // what discovery shows (binn echo --list --live)
  binn::dds::Participant p(domain, profile.empty() ? binn::dds::default_profile_file() : profile, "",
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
  const binn::dds::ParticipantKey own = p.key();
  if (const auto other = binn::dds::lingering_writer(clocks, own, exclusive_wait, binn::dds::lease_for(sc.robots.size()) + 1.0)) {
    spdlog::error("world: another binn-world is running on domain {} (its binn/clock writer {}): refusing to start; give this "
                  "run its own --domain (a world killed lately counts until its lease runs out)",
                  domain, binn::dds::to_string(*other));
    return 2;
  }
  std::set<binn::dds::WriterKey> other_worlds_seen;
  binn::dds::Writer<m::WorldMap> map_w(p, "binn/world/map");
  binn::dds::Writer<m::Target> target_w(p, "binn/world/targets");
  binn::dds::Writer<m::Obstacle> obst_w(p, "binn/world/obstacles");
  binn::dds::Writer<m::ClockTick> clock_w(p, "binn/clock");
  binn::dds::Writer<m::RobotPose> pose_w(p, "binn/world/robot_pose");
  binn::dds::Writer<m::CollisionEvent> coll_w(p, "binn/world/collisions");
  binn::dds::Writer<m::RunSummary> sum_w(p, "binn/world/summary");
  binn::dds::Reader<m::Command> cmd_r(p, "binn/robot/command");
  binn::dds::Reader<m::RobotState> state_r(p, "binn/robot/state", /*watch_liveliness=*/true);

  m::WorldMap wm;
  wm.run_id(run_id);
  wm.scenario(sc.name);
  wm.width(sc.width);
  wm.height(sc.height);
  wm.resolution(sc.resolution);
  for (const auto& o : sc.obstacles)
    if (!o.dynamic()) wm.static_obstacles().push_back(std::visit([](const auto& s) { return binn::dds::to_wire(s); }, o.shape));
  // The map and the targets at tick 0 (transient-local: late joiners get them too).
  auto announce = [&] {
    map_w.write(wm);
    for (const auto& t : sc.targets) {
      m::Target mt;
      mt.id(t.id);
      mt.pose().x(t.at.x);
      mt.pose().y(t.at.y);
      mt.pose().theta(t.heading);
      mt.present(true);
      target_w.write(mt);
    }
  };
  announce();
  const int n = static_cast<int>(sc.robots.size());
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < sc.robots.size(); ++i) index[sc.robots[i].id] = i;
  // Which state writer speaks for which robot: the first hello's participant's, while it lives; then a
  // restarted robot's (follow_robots).
  std::vector<std::optional<binn::dds::WriterKey>> writer_of(sc.robots.size());
  std::set<binn::dds::WriterKey> ignored_hellos, rejected_commands;  // each logged once
  std::vector<bool> alive(sc.robots.size(), true);
  std::vector<int> refused(sc.robots.size(), 0);  // commands that were not one lattice step
  spdlog::info("world '{}': run {:016x}, waiting for {} robot(s) on domain {}", sc.name, run_id, n, domain);
  binn::world::Simulation sim(sc);
  std::vector<bool> reached(sc.robots.size(), false);
  std::vector<double> reached_at(sc.robots.size(), -1.0);
  // Catches: per robot the targets it caught (in order); targets gone (caught, and vanishing).
  std::vector<std::vector<std::string>> caught(sc.robots.size());
  std::set<std::string> gone;
  nlohmann::json catches = nlohmann::json::array();
  auto target_present = [&](const binn::world::ScenarioTarget& tg, double at) { return tg.present(at) && !gone.count(tg.id); };
  // Scenario events: each fires once, at its time or when its robot enters its region.
  std::map<std::string, bool> present;  // switched obstacles
  for (const auto& o : sc.obstacles)
    if (o.switched) present[o.id] = o.present;
  std::vector<bool> fired(sc.events.size(), false);
  nlohmann::json events_fired = nlohmann::json::array();
  std::vector<nlohmann::json> traj(sc.robots.size(), nlohmann::json::array());
  nlohmann::json arm_joints = nlohmann::json::object();  // arm robots: [t, q1, q2, q̇1, q̇2] per tick
  std::vector<double> least_clearance(sc.robots.size(), std::numeric_limits<double>::infinity());
  nlohmann::json collisions = nlohmann::json::array(), lost = nlohmann::json::array(), rejoined = nlohmann::json::array();
  int late = 0;
  std::vector<double> round_trip_ms;  // tick published -> every live robot's answer in (answered ticks)
  std::uint64_t k = 0;
  // Robots' hellos and liveliness: lost when the writer that speaks for a robot loses its
  // liveliness (lease: topics.cpp); back when a state arrives from a new writer for its id.
  auto follow_robots = [&](std::uint64_t tick, double t) {
    for (const auto& [st, w] : state_r.take_with_writer()) {
      const auto it = index.find(st.robot_id());
      if (it == index.end()) {
        spdlog::warn("world: dropped a state of unknown robot '{}'", st.robot_id());
        continue;
      }
      const std::size_t i = it->second;
      // With DDS Security, a state as robot ID only from a writer in the partition robot.ID,
      // where only robot ID's identity may write (binn/dds/security.hpp).
      if (!p.writer_speaks_for(w, st.robot_id())) {
        if (ignored_hellos.insert(w).second)
          spdlog::warn("world: ignored states as robot {} from writer {}: not written in partition {} (only robot {}'s identity "
                       "may write there)", st.robot_id(), binn::dds::to_string(w), binn::dds::robot_partition(st.robot_id()), st.robot_id());
        continue;
      }
      // A robot id belongs to the participant that said hello as it first, as long as that
      // one lives: another participant's hello (a stranger, a second robot with the same id,
      // a restart before its predecessor's lease ran out) is ignored until then (issue 16).
      if (writer_of[i] && alive[i] && binn::dds::participant_of(*writer_of[i]) != binn::dds::participant_of(w)) {
        if (ignored_hellos.insert(w).second)
          spdlog::warn("world: ignored a hello as robot {} from writer {}: {} is participant {}'s while it lives",
                       st.robot_id(), binn::dds::to_string(w), st.robot_id(), binn::dds::to_string(binn::dds::participant_of(*writer_of[i])));
        continue;
      }
      writer_of[i] = w;
      if (alive[i]) continue;
      alive[i] = true;
      rejoined.push_back({{"robot", sc.robots[i].id}, {"tick", tick}, {"time", t}});
      spdlog::info("world: robot {} rejoined at tick {} (t = {:.2f} s) from its pose ({:.2f}, {:.2f})", sc.robots[i].id,
                   tick, t, sim.position(i).x, sim.position(i).y);
    }
    for (const auto& ch : state_r.liveliness_changes()) {
      if (ch.alive) continue;
      for (std::size_t i = 0; i < sc.robots.size(); ++i) {
        if (!alive[i] || writer_of[i] != ch.writer) continue;  // an old writer of a restarted robot: no news
        alive[i] = false;
        if (sim.is_arm(i)) sim.brake(i);  // an arm's joints brake and hold
        else sim.hold(i);  // its body holds where it stands
        lost.push_back({{"robot", sc.robots[i].id}, {"tick", tick}, {"time", t}});
        spdlog::warn("world: robot {} lost at tick {} (t = {:.2f} s): liveliness expired; its body holds at ({:.2f}, {:.2f})",
                     sc.robots[i].id, tick, t, sim.position(i).x, sim.position(i).y);
      }
    }
  };
  auto live_count = [&] { return static_cast<int>(std::count(alive.begin(), alive.end(), true)); };
  // A robot is ready when it says so (a state sample), which it does once its clock and pose
  // readers have matched this world: tick 0 is then not lost to a half-finished discovery.
  auto last_announce = std::chrono::steady_clock::now();
  auto ready = [&] {
    return static_cast<int>(std::count_if(writer_of.begin(), writer_of.end(), [](const auto& w) { return w.has_value(); }));
  };
  if (!binn::dds::wait_until([&] {
        follow_robots(0, 0.0);
        // Announced again every second until the run starts: on a lossy link (the 30 %-loss
        // test) a late-joining robot was seen to wait 30 s for the transient-local targets'
        // repair; a fresh sample reaches it at once. Robots keep only the latest sample.
        if (std::chrono::steady_clock::now() - last_announce > 1s) {
          announce();
          last_announce = std::chrono::steady_clock::now();
        }
        // --observers: readers beside the robots (a recorder) that must have every tick from tick 0.
        return ready() >= n && cmd_r.matched() >= n && clock_w.matched() >= n + observers &&
               pose_w.matched() >= n + observers && obst_w.matched() >= observers;
      }, std::chrono::milliseconds(static_cast<long>(ready_wait * 1000))) || g_stop) {
    std::string missing;
    int shown = 0;
    for (std::size_t i = 0; i < sc.robots.size(); ++i)
      if (!writer_of[i]) {
        if (shown++ < 20) missing += (missing.empty() ? "" : ", ") + sc.robots[i].id;
      }
    if (shown > 20) missing += fmt::format(" and {} more", shown - 20);
    spdlog::error("world: only {} of {} robots ready within {} s{}{}; matched: {} command writer(s), {} clock and {} pose reader(s){}",
                  ready(), n, ready_wait, missing.empty() ? "" : "; not ready: ", missing, cmd_r.matched(), clock_w.matched(), pose_w.matched(),
                  observers ? fmt::format(" ({} robots and {} observer(s) expected)", n, observers) : "");
    return 3;
  }
  auto last_progress = std::chrono::steady_clock::now();
  auto last_late_log = last_progress - 1h;
  const auto run_start = std::chrono::steady_clock::now();
  if (real_time > 0) spdlog::info("world: real-time mode, {}x the wall clock", real_time);
  for (;; ++k) {
    const double t = static_cast<double>(k) * sc.dt;
    for (std::size_t e = 0; e < sc.events.size(); ++e) {
      const auto& ev = sc.events[e];
      if (fired[e]) continue;
      const bool due = ev.at ? t + 1e-9 >= *ev.at : ev.enters->contains(sim.position(index.at(ev.robot)));
      if (!due) continue;
      fired[e] = true;
      for (const auto& id : ev.obstacles) {
        present[id] = ev.add;
        sim.set_present(id, ev.add);
      }
      events_fired.push_back({{"event", ev.text}, {"tick", k}, {"time", t}});
      spdlog::info("world: tick {} (t = {:.2f} s): event {}", k, t, ev.text);
    }
    // Dynamic obstacles (moving, switched) and moving targets of tick k, before its poses and
    // the tick itself.
    for (const auto& o : sc.obstacles) {
      if (!o.dynamic()) continue;
      m::Obstacle mo;
      mo.id(o.id);
      mo.tick(k);
      mo.shape(std::visit([](const auto& x) { return binn::dds::to_wire(x); }, o.at(t)));
      if (o.moving()) {
        const auto a = o.motion->at(t), b = o.motion->at(t + sc.dt);
        mo.velocity().x((b[0] - a[0]) / sc.dt);
        mo.velocity().y((b[1] - a[1]) / sc.dt);
      }
      mo.present(o.moving() || present.at(o.id));
      obst_w.write(mo);
    }
    for (const auto& tg : sc.targets) {
      if (!tg.dynamic()) continue;
      const auto q = tg.position(t);
      m::Target mt;
      mt.id(tg.id);
      mt.tick(k);
      mt.pose().x(q.x);
      mt.pose().y(q.y);
      mt.pose().theta(tg.heading);
      mt.present(target_present(tg, t));
      target_w.write(mt);
    }
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      const auto q = sim.position(i);
      m::RobotPose rp;
      rp.robot_id(sc.robots[i].id);
      rp.tick(k);
      rp.pose().x(q.x);
      rp.pose().y(q.y);
      rp.pose().theta(sim.heading(i));
      std::array<double, 4> jq{};
      if (sim.is_arm(i)) {  // an arm: pose is its tip (heading: link 2's), joints q1, q2, q̇1, q̇2
        jq = sim.joints(i);
        rp.joints().assign(jq.begin(), jq.end());
        arm_joints[sc.robots[i].id].push_back({t, jq[0], jq[1], jq[2], jq[3]});
      }
      pose_w.write(rp);
      traj[i].push_back({t, q.x, q.y, sim.heading(i)});
      const auto& rb = sc.robots[i];
      if (rb.is_arm() || rb.kind == binn::world::RobotKind::Point)  // its least clearance from the obstacles there now
        for (const auto& o : sc.obstacles)
          if (o.moving() || (o.switched ? present.at(o.id) : o.present))
            least_clearance[i] = std::min(least_clearance[i], binn::world::clearance(rb, q, jq[0], jq[1], o.at(t)));
      if (sc.success.together) {  // on its (one) target now, or not
        // At its target's cell centre (a tenth of a cell): arrived, not passing by.
        const auto& tg = sc.target(rb.targets[0]);
        const bool on = binn::world::at_target(rb, sc.resolution, q, sim.heading(i), tg.position(t), tg.heading, true);
        if (on && !reached[i]) {
          reached[i] = true, reached_at[i] = t;
          if (caught[i].empty()) caught[i].push_back(rb.targets[0]);
          catches.push_back({{"robot", rb.id}, {"target", rb.targets[0]}, {"tick", k}, {"time", t}});
        } else if (!on && reached[i]) {
          reached[i] = false, reached_at[i] = -1.0;
          catches.push_back({{"robot", rb.id}, {"target", rb.targets[0]}, {"tick", k}, {"time", t}, {"left", true}});
        }
        continue;
      }
      if (reached[i]) continue;
      for (const auto& tid : rb.targets) {
        const auto& tg = sc.target(tid);
        if (!target_present(tg, t) || std::find(caught[i].begin(), caught[i].end(), tid) != caught[i].end()) continue;
        const bool at = rb.is_arm() ? binn::world::at_target_joints(rb, jq[0], jq[1], *tg.joints)
                                    : binn::world::at_target(rb, sc.resolution, q, sim.heading(i), tg.position(t), tg.heading);
        if (!at) continue;
        caught[i].push_back(tid);
        catches.push_back({{"robot", rb.id}, {"target", tid}, {"tick", k}, {"time", t}});
        spdlog::info("world: tick {} (t = {:.2f} s): {} caught {}", k, t, rb.id, tid);
        if (tg.vanish_when_caught) gone.insert(tid);  // (every target of a catch-all robot: the loader marks them)
      }
      const bool done_i = rb.catch_mode == binn::world::ScenarioRobot::Catch::All ? caught[i].size() == rb.targets.size()
                                                                                  : !caught[i].empty();
      if (done_i) reached[i] = true, reached_at[i] = t;
    }
    const int done = static_cast<int>(std::count(reached.begin(), reached.end(), true));
    if (done == n || t >= sc.max_time || g_stop) break;
    m::ClockTick tick;
    tick.tick(k);
    tick.time(t);
    tick.dt(sc.dt);
    const auto published = std::chrono::steady_clock::now();
    clock_w.write(tick);
    std::vector<bool> answered(sc.robots.size(), false);
    int answers = 0;
    // Lockstep: wait for every live robot (up to the late timeout; tick 0 as long as the start
    // may take: the first samples between every pair of 64 robots took over 5 s on two cores,
    // and a robot late at tick 0 was decided for as a fixed obstacle by its peers). Real time:
    // until the next tick is due on the wall clock; whoever has not answered keeps its last command.
    const double patience = k == 0 ? std::max(late_timeout, ready_wait) : late_timeout;
    const auto deadline = real_time > 0 ? run_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>((t + sc.dt) / real_time))
                                        : std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                                 std::chrono::duration<double>(patience));
    follow_robots(k, t);
    for (const auto& w : clocks.others(own))  // another world came up beside this run (it should refuse to start)
      if (other_worlds_seen.insert(w).second)
        spdlog::warn("world: another binn/clock writer {} (participant {}) on domain {}: this run ignores it", binn::dds::to_string(w),
                     binn::dds::to_string(binn::dds::participant_of(w)), domain);
    while (answers < live_count() && std::chrono::steady_clock::now() < deadline && !g_stop) {
      cmd_r.wait(5ms);
      follow_robots(k, t);
      for (const auto& [c, cw] : cmd_r.take_with_writer()) {
        const auto it = index.find(c.robot_id());
        if (it == index.end() || !std::isfinite(c.next().x()) || !std::isfinite(c.next().y())) {
          spdlog::warn("world: dropped a command from '{}' (unknown robot or non-finite)", c.robot_id());
          continue;
        }
        const auto& tq = c.joint_torques();
        if (sim.is_arm(it->second) && (tq.size() != 2 || !std::isfinite(tq[0]) || !std::isfinite(tq[1]))) {
          spdlog::warn("world: dropped a command from arm '{}': expected two finite joint torques, got {}", c.robot_id(), tq.size());
          continue;
        }
        // Only the participant that said hello as the robot commands it (issue 16), and with DDS
        // Security only from the robot's partition.
        if (!p.writer_speaks_for(cw, c.robot_id())) {
          if (rejected_commands.insert(cw).second)
            spdlog::warn("world: rejected commands for robot {} from writer {}: not written in partition {} (only robot {}'s "
                         "identity may write there)", c.robot_id(), binn::dds::to_string(cw), binn::dds::robot_partition(c.robot_id()), c.robot_id());
          continue;
        }
        if (const auto& owner = writer_of[it->second]; !owner || binn::dds::participant_of(*owner) != binn::dds::participant_of(cw)) {
          if (rejected_commands.insert(cw).second)
            spdlog::warn("world: rejected commands for robot {} from writer {}: not from participant {}, which said hello as {}",
                         c.robot_id(), binn::dds::to_string(cw), owner ? binn::dds::to_string(binn::dds::participant_of(*owner)) : "(none yet)",
                         c.robot_id());
          continue;
        }
        if (c.tick() != k || answered[it->second] || !alive[it->second]) continue;
        answered[it->second] = true;
        ++answers;
        if (sim.is_arm(it->second)) {
          sim.torque(it->second, tq[0], tq[1]);
        } else if (!sim.one_step(it->second, {c.next().x(), c.next().y()}, c.next().theta())) {
          // Not one lattice step from where its body is (a car: not one of its motion
          // primitives): a planner's fault (or a stranger's sample); executing it would drive the
          // body straight through whatever lies between, or sideways. The body holds, the
          // command is counted, and the run fails.
          if (refused[it->second]++ < 3) {
            const auto at = sim.position(it->second);
            if (sc.robots[it->second].kind == binn::world::RobotKind::Car)
              spdlog::error("world: tick {}: refused a command of '{}' to ({:.3f}, {:.3f}, {:.1f}°): not one of its motion primitives "
                            "from its body's node at ({:.3f}, {:.3f}, {:.1f}°); it holds",
                            k, c.robot_id(), c.next().x(), c.next().y(), c.next().theta() * 180 / std::numbers::pi, at.x, at.y,
                            sim.heading(it->second) * 180 / std::numbers::pi);
            else
              spdlog::error("world: tick {}: refused a command of '{}' to ({:.3f}, {:.3f}): not a neighbouring cell of its body's at "
                            "({:.3f}, {:.3f}); it holds",
                            k, c.robot_id(), c.next().x(), c.next().y(), at.x, at.y);
          }
          sim.hold(it->second);
        } else {
          sim.command(it->second, {c.next().x(), c.next().y()}, c.next().theta());
        }
      }
    }
    if (answers >= live_count())
      round_trip_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - published).count());
    if (answers < live_count()) {
      ++late;
      if (real_time <= 0 || std::chrono::steady_clock::now() - last_late_log > 1s) {
        spdlog::warn("world: tick {}: {} robot(s) late; their last commands stand", k, live_count() - answers);
        last_late_log = std::chrono::steady_clock::now();
      }
    }
    // Real time: the step happens when the tick is due, not before.
    if (real_time > 0) std::this_thread::sleep_until(deadline);
    for (const auto& ct : sim.step(sc.dt)) {
      m::CollisionEvent e;
      e.tick(k);
      e.time(t);
      e.robot_id(ct.robot);
      e.other_id(ct.other);
      e.point().x(ct.point.x);
      e.point().y(ct.point.y);
      coll_w.write(e);
      collisions.push_back({{"tick", k}, {"time", t}, {"robot", ct.robot}, {"other", ct.other}});
      spdlog::warn("world: collision at t = {:.2f}: {} with {}", t, ct.robot, ct.other);
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_progress > 1s) {
      spdlog::info("world: tick {} (t = {:.1f} s), {}/{} reached, {} collision(s), {} lost", k, t, done, n,
                   collisions.size(), n - live_count());
      last_progress = now;
    }
  }
  const int done = static_cast<int>(std::count(reached.begin(), reached.end(), true));
  // Why the run ended: by itself (every robot reached, or time.max), or stopped by a signal
  // (the launcher's SIGTERM when a robot crashed or on Ctrl-C; it adds which, `stopped_by`).
  const int sig = binn::world::stop_signal();
  const std::string ended = g_stop ? std::string("stopped by signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")"
                            : done == n ? "every robot reached its target"
                                        : "time.max (" + fmt::format("{}", sc.max_time) + " s)";
  binn::world::RunRecord record;
  for (const auto& tr : traj) {
    record.trajectories.emplace_back();
    for (const auto& q : tr) record.trajectories.back().push_back({q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>()});
  }
  record.reached_at = reached_at;
  record.collisions = collisions.size();
  record.caught = caught;
  record.clearance = least_clearance;
  record.refused = refused;
  const auto verdict = binn::world::judge(sc, record);
  const int refused_total = std::accumulate(refused.begin(), refused.end(), 0);
  const bool success = verdict.success && refused_total == 0;
  nlohmann::json checks = nlohmann::json::array();
  std::string failed;
  nlohmann::json refused_by = nlohmann::json::object();
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    if (refused[i] > 0) refused_by[sc.robots[i].id] = refused[i];
  if (refused_total > 0) {
    failed = std::to_string(refused_total) + " command(s) refused: not one lattice step or motion primitive (" + refused_by.dump() + ")";
    spdlog::warn("world: {}", failed);
  }
  for (const auto& c : verdict.checks) {
    nlohmann::json cj{{"check", c.what}, {"status", c.status_name()}, {"passed", c.status == binn::world::Check::Status::Passed}, {"measured", c.detail}};
    if (!c.thesis.empty()) cj["thesis"] = c.thesis, cj["why"] = c.why;
    checks.push_back(cj);
    switch (c.status) {
      case binn::world::Check::Status::Passed: spdlog::info("world: check passed: {} ({})", c.what, c.detail); break;
      case binn::world::Check::Status::Deviation:
        spdlog::warn("world: check DEVIATES from the thesis: {} ({}); why: {}", c.what, c.detail, c.why);
        break;
      case binn::world::Check::Status::Failed:
        spdlog::warn("world: check FAILED: {} ({})", c.what, c.detail);
        failed += (failed.empty() ? "" : "; ") + c.what + " (" + c.detail + ")";
        break;
    }
  }
  m::RunSummary s;
  s.scenario(sc.name);
  s.ticks(k);
  s.time(static_cast<double>(k) * sc.dt);
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    if (reached[i]) s.reached().push_back(sc.robots[i].id);
  s.collisions(static_cast<std::uint32_t>(collisions.size()));
  s.success(success);
  const std::string tally = std::to_string(done) + "/" + std::to_string(n) + " reached, " +
                            std::to_string(collisions.size()) + " collision(s)";
  s.deviations(static_cast<std::uint32_t>(verdict.deviations));
  const std::string deviating = verdict.deviations == 0 ? std::string()
                                : "; " + std::to_string(verdict.deviations) + " check(s) deviate from the thesis, as the scenario states";
  s.detail(success ? (done == n && collisions.empty() ? std::string("every robot reached its target without collision")
                                                      : tally + "; every check held") + deviating
                   : tally + "; failed: " + failed);
  bool summary_lost = false;  // summary.json could not be written (exit 3)
  if (!out_dir.empty()) {
    std::error_code mkdir_ec;
    std::filesystem::create_directories(out_dir, mkdir_ec);  // gone meanwhile: the write below says why
    nlohmann::json j{{"scenario", sc.name},  {"ticks", k},           {"time", s.time()},     {"success", success}, {"deviations", verdict.deviations},
                     {"reached", s.reached()}, {"collisions", collisions}, {"late_ticks", late}, {"mode", real_time > 0 ? "real-time" : "lockstep"}, {"real_time_factor", real_time},
                     {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count()}, {"lost", lost}, {"rejoined", rejoined}, {"detail", s.detail()},
                     {"refused_commands", refused_by}, {"ended", ended}};
    j["round_trip_ms"] = {{"median", binn::lattice::percentile(round_trip_ms, 0.5)},
                          {"p99", binn::lattice::percentile(round_trip_ms, 0.99)},
                          {"max", binn::lattice::percentile(round_trip_ms, 1.0)},
                          {"ticks", round_trip_ms.size()}};
    nlohmann::json robots;
    for (std::size_t i = 0; i < sc.robots.size(); ++i) robots[sc.robots[i].id] = traj[i];
    j["trajectories"] = robots;
    nlohmann::json ra = nlohmann::json::object();  // when each robot reached (together: last arrived at) its target
    for (std::size_t i = 0; i < sc.robots.size(); ++i)
      if (reached[i]) ra[sc.robots[i].id] = reached_at[i];
    j["reached_at"] = ra;
    if (!arm_joints.empty()) j["joints"] = arm_joints;
    nlohmann::json cl = nlohmann::json::object();  // arms and point robots: least clearance from the obstacles, m
    for (std::size_t i = 0; i < sc.robots.size(); ++i)
      if (std::isfinite(least_clearance[i])) cl[sc.robots[i].id] = least_clearance[i];
    j["clearance"] = cl;
    j["checks"] = checks;
    j["events"] = events_fired;
    j["catches"] = catches;
    // Written whole (a temporary file, renamed) before the summary is published: a launcher
    // that finds this run's summary.json knows the run has ended.
    try {
      binn::world::write_file_atomically(std::filesystem::path(out_dir) / "summary.json", j.dump(2) + "\n");
    } catch (const binn::world::WriteError& e) {
      spdlog::error("world: {}; the run's summary is only on binn/world/summary", e.what());
      summary_lost = true;
    }
  }
  sum_w.write(s);
  spdlog::info("world: done at t = {:.2f} s: {}", s.time(), s.detail());
  // Every collision event and the summary reach the readers before this writer goes away
  // (reliable: lost packets are repaired; bounded, so a dead reader cannot hold the world).
  // (Shorter when stopped by a signal: the launcher that sent it waits 5 s before SIGKILL.)
  const eprosima::fastrtps::Duration_t patience(g_stop ? 1.0 : 3.0);
  coll_w.get()->wait_for_acknowledgments(patience);
  sum_w.get()->wait_for_acknowledgments(patience);
  return summary_lost ? 3 : !success ? 1 : verdict.deviations > 0 ? binn::world::kExitDeviation : 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_pattern("binn-world: %^%l%$: %v");
  CLI::App app{"binn-world — the Box2D world of a scenario over DDS (lockstep)"};
  app.footer("Exit codes: 0 the scenario succeeded, 1 it did not, 4 every check held but some are deviations from the thesis "
             "(the scenario's `deviation:` claims: binn measures something else than the thesis states), 2 bad input (the scenario, an option, an --out that cannot be a "
             "run folder, a --domain where another world runs, --security credentials that cannot be used: the file named), 3 a world, DDS or file failure (robots not ready within --ready-timeout; the run folder's "
             "scenario copy or summary.json could not be written: the message names the file and why).");
  std::string scenario, profile, out;
  int domain = 0;
  double late = 0.0, real_time = 0.0;
  app.add_option("scenario", scenario, "scenario file (YAML)")->required();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profile", profile, binn::dds::kProfileOptionHelp);
  app.add_option("--out", out,
                 "run folder: scenario.yaml (a copy) and summary.json (trajectories, collisions, the checks of the "
                 "scenario's success criteria and expectations, events)");
  app.add_option("--late-timeout", late,
                 "lockstep: seconds to wait for a robot's answer to a tick (default: 2 + 0.05 per robot: a tick of many "
                 "robot processes on few cores takes longer)")
      ->check(CLI::PositiveNumber);
  double ready_wait = 0;
  app.add_option("--ready-timeout", ready_wait,
                 "seconds to wait for every robot to be discovered and ready before the first tick (default: 30 + 1.5 per robot)")
      ->check(CLI::PositiveNumber);
  app.add_option("--real-time", real_time,
                 "real-time mode: simulated time runs at FACTOR x the wall clock (ticks due on the clock; a robot "
                 "that has not answered keeps its last command); default: lockstep")
      ->check(CLI::PositiveNumber);
  int observers = 0;
  app.add_option("--observers", observers,
                 "readers beside the robots that must have matched the clock, pose and obstacle writers before tick 0 "
                 "(binn launch --record's recorder: 1), so that they get every tick")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  double exclusive_wait = 1.0;
  app.add_option("--exclusive-wait", exclusive_wait,
                 "seconds to look for another world's binn/clock writer on the domain before starting (found and still there "
                 "after a lease: refuse to start, exit 2); 0: do not look")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string run_id_text;
  app.add_option("--run-id", run_id_text,
                 "this run's id, 1 to 16 hex digits (binn launch gives the world and its robots one; default: random), "
                 "carried in binn/world/map: a robot started with --run-id takes only the world of its run")
      ->check(binn::world::check_run_id);
  std::string security;
  app.add_option("--security", security, binn::dds::kSecurityOptionHelp);
  return binn::world::service_main(app, argc, argv, scenario, [&](const binn::world::Scenario& sc) {
    if (binn::dds::use_security_option(security, binn::dds::Identity::world()))
      spdlog::info("world: DDS Security: joining as world with the credentials in {}", binn::dds::security_in_use()->dir.string());
    const auto n = static_cast<double>(sc.robots.size());
    return run(sc, domain, profile, out, late > 0 ? late : 2.0 + 0.05 * n, real_time, ready_wait > 0 ? ready_wait : 30.0 + 1.5 * n,
               observers, exclusive_wait, run_id_text.empty() ? binn::dds::random_run_id() : std::stoull(run_id_text, nullptr, 16));
  });
}
