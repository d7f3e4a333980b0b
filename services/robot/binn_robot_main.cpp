// binn-robot --id ID SCENARIO — one robot's planning service: its neural lattice over the
// workspace, static obstacles from binn/world/map and its peers (binn/robot/state) rasterised
// as moving obstacles; on every clock tick it integrates the lattice, takes the next move
// (eq. 2.8) from its cell and commands that cell's centre.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <csignal>
#include <map>
#include <set>
#include <numbers>

#include "arm_robot.hpp"
#include "robot_io.hpp"
#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "binn/world/files.hpp"
#include "binn/world/service.hpp"
#include "binn/lattice/coordination.hpp"
#include "binn/lattice/cspace.hpp"
#include "binn/lattice/error.hpp"
#include "binn/lattice/threads.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/world/landscape.hpp"
#include "binn/world/scenario.hpp"

namespace {

std::atomic<bool>& g_stop = binn::world::stop_requested();

using namespace std::chrono_literals;
namespace m = binn::msg;
namespace lat = binn::lattice;

// The footprint of a peer this robot must give way to: one cell larger all round.
lat::Polygon grown(binn::world::ScenarioRobot r, double by) {
  r.radius += by;
  r.length += 2 * by;
  r.width += 2 * by;
  return binn::world::footprint(r);
}

// The landscape's maximum over θ, cell (x, y) at x + width·y (a 2-D lattice: its only plane):
// what the published slices and the snapshots show.
std::vector<double> max_over_heading(const std::vector<double>& act, const lat::Shape& shape) {
  const std::size_t plane = static_cast<std::size_t>(shape.size(0)) * static_cast<std::size_t>(shape.size(1));
  std::vector<double> top(act.begin(), act.begin() + static_cast<std::ptrdiff_t>(plane));
  for (int z = 1; z < (shape.axes() == 3 ? shape.size(2) : 1); ++z)
    for (std::size_t i = 0; i < plane; ++i) top[i] = std::max(top[i], act[static_cast<std::size_t>(z) * plane + i]);
  return top;
}

struct Snapshots {
  std::string dir;  // empty: none
  int every{0};     // ticks
};

// landscape_every > 0: a landscape slice (best effort) every that many ticks; 0: none.
// Snapshots: the whole landscape (max over θ) into a file every that many ticks.
// threads: the lattice step's OpenMP threads.
int run(const binn::world::Scenario& sc, const std::string& id, int domain, const std::string& profile,
        int landscape_every, int state_every, const Snapshots& snap, int threads) {
  std::optional<m::RobotState> last_state;  // the latest state, written or not
  bool state_written = false;
  const auto& me = sc.robot(id);
  // The poses and states this robot plans from: its own and those of the peers it treats as
  // moving obstacles. A coordinating robot knows its coordinating peers from their intents, so
  // it does not read their poses or footprints: their writers filter them out (k, not k²,
  // samples per tick; docs/performance.md).
  std::vector<std::string> pose_ids;  // empty: every robot's
  std::size_t team_size = 0;
  if (sc.coordinates(me))
    for (const auto& r : sc.robots) {
      if (r.id == id || !sc.coordinates(r)) pose_ids.push_back(r.id);
      if (sc.coordinates(r)) ++team_size;
    }
  binn::robot::RobotTopics io(domain, profile, binn::dds::one_of("robot_id", pose_ids),
                              binn::robot::intent_heartbeat_for(team_size), binn::dds::lease_for(sc.robots.size()));
  auto reads_pose_of = [&](const std::string& rid) {
    return pose_ids.empty() || std::find(pose_ids.begin(), pose_ids.end(), rid) != pose_ids.end();
  };
  const auto map = io.wait_for_map(g_stop, id);
  if (!map) return 0;
  const m::WorldMap& wm = *map;
  const double res = me.cell_size(wm.resolution());  // its own lattice resolution, or the world's
  const bool holonomic = me.has_heading();  // holonomic robots and cars: x, y, θ lattices
  const lat::Shape shape = binn::world::planning_lattice(me, wm.width(), wm.height(), wm.resolution());
  const int nx = shape.size(0), ny = shape.size(1);
  const lat::Polygon body = binn::world::footprint(me);
  lat::CSpace cs(shape, body, me.clearance);  // the footprint grown by the robot's clearance
  // The world's boundary is a wall: slabs just outside it.
  const double W = wm.width(), H = wm.height(), slab_t = 1.0;
  for (const auto& slab : {lat::rectangle(-slab_t, -slab_t, W + slab_t, 0), lat::rectangle(-slab_t, H, W + slab_t, H + slab_t),
                           lat::rectangle(-slab_t, -slab_t, 0, H + slab_t), lat::rectangle(W, -slab_t, W + slab_t, H + slab_t)})
    cs.add(slab);
  for (const auto& o : binn::robot::static_obstacles(wm, id)) cs.add(o);
  // A car connects only along its six motion primitives per heading bin (thesis ch. 5); every
  // other robot to its neighbours. The planner's lattice is connected by the robot's motion
  // rule, and every command is checked against that rule (a copy of it, held apart from the
  // planner's): a planner that breaks it is caught here, and again by the world.
  const lat::Neighbourhood rule = binn::world::motion_rule(me, shape);
  lat::DynamicPlanner planner(shape, me.model, binn::world::motion_rule(me, shape), threads);
  int broken_moves = 0;  // planned moves that were not one of the rule's (commanded as a stay)
  planner.set_blocked(cs.blocked());
  (void)cs.take_changes();
  std::map<std::string, int> peer_ids;                 // robot id -> its obstacle in the C-space
  std::map<std::string, m::RobotPose> poses;           // latest world pose of every robot
  std::map<std::string, lat::Polygon> footprints;      // peers' footprints from their states
  // This robot's targets (one, or several to catch the closest or all of): the latest sample
  // of each, and the cells of those present, which excite its lattice.
  std::map<std::string, m::Target> my_targets;
  std::vector<lat::Cell> target_cells;
  auto mine = [&](const std::string& tid) { return std::find(me.targets.begin(), me.targets.end(), tid) != me.targets.end(); };
  // The coordinating peers' targets (their goals: dead ends holding one are goal pockets, which
  // this robot is pushed into last; docs/multi-robot.md).
  std::set<std::string> peer_target_ids;
  if (sc.coordinates(me))
    for (const auto& r : sc.robots)
      if (r.id != id && sc.coordinates(r)) peer_target_ids.insert(r.targets.begin(), r.targets.end());
  std::map<std::string, m::Target> peer_targets;
  auto keep_target = [&](const m::Target& t) {
    if (mine(t.id())) my_targets[t.id()] = t;
    if (peer_target_ids.count(t.id())) peer_targets[t.id()] = t;
  };
  auto refresh_target_cells = [&] {
    target_cells.clear();
    for (const auto& [tid, t] : my_targets)
      if (t.present())
        if (const auto c = binn::dds::to_cell(shape, t.pose())) target_cells.push_back(*c);
  };
  std::map<std::string, m::Obstacle> moving;           // latest sample of every moving obstacle
  std::map<std::string, int> obstacle_ids;             // moving obstacle -> its obstacle in the C-space
  std::set<std::string> bad_shapes;
  std::optional<m::Pose2D> pose;
  // Coordination (docs/multi-robot.md): this robot and its coordinating peers decide their next
  // cells jointly, every one of them running the same rule on the same intents of the tick.
  const bool coordinating = sc.coordinates(me);
  std::vector<std::size_t> team;  // scenario indices of the coordinating robots, this one included
  std::size_t my_slot = 0;
  for (std::size_t i = 0; i < sc.robots.size(); ++i)
    if (sc.coordinates(sc.robots[i])) {
      if (sc.robots[i].id == id) my_slot = team.size();
      team.push_back(i);
    }
  std::map<std::string, m::Intent> intents;  // latest intent of every coordinating robot
  std::map<std::string, std::pair<std::uint64_t, lat::Vec2>> decided;  // each teammate's latest joint decision: tick, cell
  std::set<std::string> silent;              // peers whose intents stopped coming (not waited for)
  std::optional<lat::Cell> commanded;        // the cell this robot last commanded
  std::uint64_t off_goal_since = 0;          // tick since which it has been off its target (priority)
  std::size_t pushed_ticks = 0, vetoes = 0;
  bool write_failed = false;  // a landscape snapshot could not be written (exit 3)
  int snap_every = snap.every;
  spdlog::info("robot {}: {}x{}{} lattice, model {}, {} thread{}, {}, waiting for ticks", id, nx, ny,
               holonomic ? fmt::format("x{}", me.headings) : std::string(), lat::to_string(me.model.model), threads,
               threads == 1 ? "" : "s",
               coordinating ? fmt::format("coordinating with {} peer(s) over binn/robot/intent", team.size() - 1)
                            : std::string("peers as moving obstacles"));
  // Ready: once the world's clock and poses reach this robot and its target is known, say so
  // (the world starts on it; a target arriving a few ticks late would change the run).
  // As long as the world waits for its robots (30 s + 1.5 s per robot: discovery of many
  // processes on few cores takes its time).
  const auto start_wait = std::chrono::milliseconds(30000 + 1500 * static_cast<long>(sc.robots.size()));
  if (!io.clock.wait_for_writers(1, start_wait) || !io.poses.wait_for_writers(1, start_wait)) {
    spdlog::error("robot {}: no world on domain {} within {} s", id, domain, start_wait.count() / 1000);
    return 3;
  }
  // Coordinating: every teammate's intent writer and reader matched before the first tick (the
  // topic is volatile: an intent sent before the match would never arrive). Its own count too.
  const int team_n = static_cast<int>(team.size());
  if (coordinating && !binn::dds::wait_until([&] { return io.intents.matched() >= team_n && io.intent.matched() >= team_n; }, start_wait)) {
    spdlog::error("robot {}: only {} of {} coordinating robots' intents matched within {} s", id, io.intents.matched(), team_n,
                  start_wait.count() / 1000);
    return 3;
  }
  const bool have_target = binn::dds::wait_until([&] {
    for (const auto& t : io.targets.take()) keep_target(t);
    refresh_target_cells();
    return my_targets.size() == me.targets.size() && !target_cells.empty();
  }, start_wait);  // the world announces them every second until the run starts
  if (!have_target) {
    spdlog::error("robot {}: its target(s) not published within {} s", id, start_wait.count() / 1000);
    return 3;
  }
  m::RobotState hello;
  {
    // Hello from where the world has this robot: its start, or — restarted mid-run — the pose
    // its body holds (the world's latest pose of it, if one has arrived).
    hello.robot_id(id);
    hello.kind(binn::world::kind_name(me.kind));
    hello.footprint(binn::dds::to_wire(body));
    hello.status(m::ROBOT_IDLE);
    hello.pose().x(me.start.x);
    hello.pose().y(me.start.y);
    hello.pose().theta(me.start_heading);
    for (const auto& q : io.poses.take()) poses[q.robot_id()] = q;
    if (const auto it = poses.find(id); it != poses.end()) hello.pose(it->second.pose());
    hello.next(hello.pose());
    io.state.write(hello);
    // Until the world's pose of it arrives, it is where it said hello from (a command without
    // a pose went out as (0, 0): the world drove 26 robots of a k = 64 run at the origin
    // through the walls, when their own pose of tick 0 came late).
    pose = hello.pose();
  }
  // The cells of the coordinating peers' goals (their targets as the world publishes them).
  auto peer_goal_cells = [&] {
    const lat::Indexer dix(shape);
    std::vector<std::size_t> goals;
    for (const auto& [tid, t] : peer_targets)
      if (t.present())
        if (const auto c = binn::dds::to_cell(shape, t.pose())) goals.push_back(static_cast<std::size_t>(dix.index(*c)));
    return goals;
  };
  // The dead ends of this robot's lattice as it is now (static and moving obstacles; its
  // coordinating peers are not in it), marked where they hold one of `goals`.
  auto goal_pockets = [&](const std::vector<std::size_t>& goals) {
    const lat::Indexer dix(shape);
    const auto& net = planner.network();
    const auto& offsets = net.neighbourhood().offsets();
    if (goals.empty()) return lat::coord::DeadEnds{};  // no pocket to flag
    return lat::coord::dead_ends(shape.cells(), [&](std::size_t v, std::vector<std::size_t>& out) {
      const lat::Cell c = dix.cell(static_cast<std::int64_t>(v));
      if (net.blocked(c)) return;
      for (std::size_t k = 0; k < offsets.size(); ++k)
        if (net.legal_move(c, k)) out.push_back(static_cast<std::size_t>(dix.index(lat::shifted(shape, c, offsets[k].delta))));
    }, goals);
  };
  // One step of the coordination rule at tick k from cell `cur`: publish this robot's intent;
  // in transit it goes on to the cell it commanded; at rest it waits for every coordinating
  // peer's intent of tick k (a silent peer is an obstacle where the world has it, and not
  // waited for again until it speaks) and takes its own part of the joint decision.
  auto coordinate = [&](const lat::Cell& cur, bool on_goal_cell, std::uint64_t k) -> lat::Cell {
    const auto here = binn::dds::to_pose(shape, cur);
    const bool at_centre = std::hypot(pose->x() - here.x(), pose->y() - here.y()) < 1e-3 * res;
    const bool at_rest = at_centre && (!commanded || ((*commanded)[0] == cur[0] && (*commanded)[1] == cur[1]));
    m::Intent own;
    own.robot_id(id);
    own.tick(k);
    own.at_rest(at_rest);
    own.at().x(at_rest ? here.x() : pose->x());
    own.at().y(at_rest ? here.y() : pose->y());
    // Off a cell centre with no command of its own yet (restarted while its body was held
    // between nodes): in transit to the nearest node, where the world takes its body first.
    const lat::Cell going = commanded ? *commanded : cur;
    const auto dest = at_rest ? here : binn::dds::to_pose(shape, going);
    own.to().x(dest.x());
    own.to().y(dest.y());
    own.has_goal(target_cells.size() == 1);  // one target: its cell (pushed peers keep off it)
    if (own.has_goal()) {
      const auto g = binn::dds::to_pose(shape, target_cells[0]);
      own.goal().x(g.x());
      own.goal().y(g.y());
    }
    if (at_rest) {
      const auto pockets = goal_pockets(peer_goal_cells());
      const lat::Indexer dix(shape);
      for (const auto& mv : planner.network().ranked_moves(cur)) {
        const auto q = binn::dds::to_pose(shape, mv.to);
        m::Vec2 v;
        v.x(q.x());
        v.y(q.y());
        own.candidates().push_back(v);
        const auto to = static_cast<std::size_t>(dix.index(mv.to));
        own.pocket().push_back(pockets.into_goal_pocket(static_cast<std::size_t>(dix.index(cur)), to));
      }
    }
    // PIBT's priority: how long it has been off its target, and a fixed tie-break in (0, 1).
    const double tie = static_cast<double>(team.size() - my_slot) / static_cast<double>(team.size() + 1);
    own.priority((on_goal_cell ? 0.0 : static_cast<double>(k + 1 - std::min(k + 1, off_goal_since))) + tie);
    io.intent.write(own);
    intents[id] = own;
    if (!at_rest) return going;
    auto complete = [&] {
      for (const auto& x : io.intents.take()) {
        if (x.robot_id() == id) continue;  // its own, echoed by its reader
        const auto it = intents.find(x.robot_id());
        if (it != intents.end() && it->second.tick() > x.tick()) continue;  // never back in time
        if (x.tick() >= k && silent.erase(x.robot_id())) spdlog::info("robot {}: peer {} coordinates again", id, x.robot_id());
        intents[x.robot_id()] = x;
      }
      for (const std::size_t i : team) {
        const auto& pid = sc.robots[i].id;
        if (silent.count(pid)) continue;
        const auto it = intents.find(pid);
        if (it == intents.end() || it->second.tick() < k) return false;
      }
      return true;
    };
    // A slow peer on a loaded host is waited for (lockstep: the world waits for this robot's
    // answer); it counts as silent once the world has moved on without this robot (a newer
    // tick is in: the world's late timeout), or after 10 s.
    // (The first tick as long as the start may take: the world waits as long for it.)
    const auto deadline = std::chrono::steady_clock::now() + (k == 0 ? std::max<std::chrono::milliseconds>(start_wait, 10s) : 10s);
    bool all = complete();
    while (!all && std::chrono::steady_clock::now() < deadline && !g_stop && io.clock.get()->get_unread_count() == 0) {
      io.intents.wait(2ms);
      all = complete();
    }
    std::vector<lat::coord::Agent> agents;
    for (const std::size_t i : team) {
      const auto& r = sc.robots[i];
      lat::coord::Agent a;
      a.radius = r.radius;
      a.speed = r.speed;
      a.grid_speed = r.grid_speed;
      const auto it = intents.find(r.id);
      if (it != intents.end() && it->second.tick() >= k) {
        const auto& x = it->second;
        a.at = {x.at().x(), x.at().y()};
        a.at_rest = x.at_rest();
        a.to = {x.to().x(), x.to().y()};
        for (const auto& c : x.candidates()) a.candidates.push_back({c.x(), c.y()});
        a.pocket.assign(x.pocket().begin(), x.pocket().end());
        if (x.has_goal()) a.goal = lat::Vec2{x.goal().x(), x.goal().y()};
        a.priority = x.priority();
      } else {  // silent: a fixed obstacle on its last known way (it may be going on to it)
        if (!silent.count(r.id)) {
          silent.insert(r.id);
          spdlog::warn("robot {}: tick {}: no intent from peer {} (latest: {}); keeping clear of where it is going", id, k,
                       r.id, it == intents.end() ? std::string("none") : "tick " + std::to_string(it->second.tick()));
        }
        a.at_rest = false;
        if (it != intents.end()) {
          a.at = {it->second.at().x(), it->second.at().y()};
          a.to = {it->second.to().x(), it->second.to().y()};
          // At rest in its last intent: it went where the joint decision of that tick sent it.
          if (const auto dit = decided.find(r.id); it->second.at_rest() && dit != decided.end() && dit->second.first == it->second.tick())
            a.to = dit->second.second;
        } else {
          a.at = a.to = lat::Vec2{r.start.x, r.start.y};
        }
      }
      agents.push_back(std::move(a));
    }
    const auto d = lat::coord::decide(agents, binn::world::Scenario::kCoordinationMargin);
    for (std::size_t j = 0; j < team.size(); ++j) decided[sc.robots[team[j]].id] = {k, d.next[j]};
    vetoes += d.vetoed;
    if (d.pushed[my_slot]) ++pushed_ticks;
    m::Pose2D q;
    q.x(d.next[my_slot].x);
    q.y(d.next[my_slot].y);
    q.theta(0.0);
    const auto c = binn::dds::to_cell(shape, q);
    return c ? *c : cur;
  };
  bool ticking = false;
  std::vector<double> answer_ms;  // per tick: the tick taken -> the command written
  bool summary_seen = false, world_left = false;
  while (!g_stop) {
    if (!io.summary.take().empty()) {
      summary_seen = true;
      break;
    }
    if (!io.clock.wait(200ms)) {
      // Until the first tick, say hello again: the world's state reader may not have matched
      // this writer when the first one went out (volatile: it would never arrive).
      if (!ticking) io.state.write(hello);
      // The world gone mid-run (its clock writer unmatched: it exited, or its participant's
      // lease expired after a kill) and no summary: nothing will tick again.
      if (ticking && io.clock.matched() == 0) {
        if (!io.summary.take().empty()) {
          summary_seen = true;
          break;
        }
        spdlog::error("robot {}: the world left domain {} without a summary (its clock writer is gone); stopping", id, domain);
        world_left = true;
        break;
      }
      continue;
    }
    ticking = true;
    const auto ticks = io.clock.take();
    if (ticks.empty()) continue;
    const m::ClockTick tick = ticks.back();
    const auto tick_in = std::chrono::steady_clock::now();
    // Lockstep: plan tick k from the world's poses, moving obstacles and moving target of tick
    // k — all published before the tick — so a run is the same run every time (peers' states
    // only add their footprint).
    auto inputs_of_tick = [&] {
      for (const auto& q : io.poses.take()) poses[q.robot_id()] = q;
      for (const auto& o : io.obstacles.take()) moving[o.id()] = o;
      for (const auto& t : io.targets.take()) keep_target(t);
      for (const auto& r : sc.robots) {
        if (!reads_pose_of(r.id)) continue;
        const auto it = poses.find(r.id);
        if (it == poses.end() || it->second.tick() < tick.tick()) return false;
      }
      for (const auto& o : sc.obstacles) {
        if (!o.dynamic()) continue;
        const auto it = moving.find(o.id);
        if (it == moving.end() || it->second.tick() < tick.tick()) return false;
      }
      for (const auto& tid : me.targets) {
        if (!sc.target(tid).dynamic()) continue;  // dynamic ones come every tick
        const auto it = my_targets.find(tid);
        if (it == my_targets.end() || it->second.tick() < tick.tick()) return false;
      }
      return true;
    };
    io.wait_for_tick(inputs_of_tick, g_stop, id, tick.tick(), tick.tick() == 0 ? std::max<std::chrono::milliseconds>(start_wait, 2s) : 2s);
    refresh_target_cells();
    // Dynamic obstacles into the C-space (a malformed shape: dropped, one line, the last
    // stands); one that is not present (a scenario event removed it, or not yet added) out.
    for (const auto& [oid, o] : moving) {
      if (!o.present()) {
        if (const auto it = obstacle_ids.find(oid); it != obstacle_ids.end()) {
          cs.remove(it->second);
          obstacle_ids.erase(it);
        }
        continue;
      }
      const auto ob = binn::dds::to_obstacle(o.shape());
      if (!ob) {
        if (bad_shapes.insert(oid).second) spdlog::warn("robot {}: dropped a malformed shape of obstacle '{}'", id, oid);
        continue;
      }
      if (const auto it = obstacle_ids.find(oid); it == obstacle_ids.end())
        obstacle_ids[oid] = cs.add(*ob);
      else
        cs.move(it->second, *ob);
    }
    if (const auto it = poses.find(id); it != poses.end()) pose = it->second.pose();
    io.take_footprints(id, footprints);
    // Peers are moving obstacles within the robot's peer horizon; farther ones are left out
    // (they will have moved by the time they matter, and a peer parked on this robot's
    // target must not erase the whole landscape: two robots swapping places would deadlock).
    for (const auto& r : sc.robots) {
      if (r.id == id || (coordinating && sc.coordinates(r))) continue;  // the rule keeps clear of those
      const auto it = poses.find(r.id);
      if (it == poses.end() || !std::isfinite(it->second.pose().x()) || !std::isfinite(it->second.pose().y())) continue;
      const double px = it->second.pose().x(), py = it->second.pose().y(), pth = it->second.pose().theta();
      const bool near = pose && std::hypot(px - pose->x(), py - pose->y()) <= me.peer_horizon;
      // Priority by id breaks the mirror symmetry of lockstep (two robots that see each other
      // the same way would dodge the same way forever): a robot keeps an extra cell of
      // clearance from peers whose id sorts before its own.
      const auto fit = footprints.find(r.id);
      const lat::Polygon b = r.id < id ? grown(r, res)
                                       : (fit != footprints.end() ? fit->second : binn::world::footprint(r));
      // Out of the horizon: parked far outside the world, where it blocks nothing.
      const lat::Obstacle at = near ? lat::placed(b, px, py, std::isfinite(pth) ? pth : 0.0) : lat::placed(b, -1e3, -1e3, 0);
      if (const auto pit = peer_ids.find(r.id); pit == peer_ids.end())
        peer_ids[r.id] = cs.add(at);
      else
        cs.move(pit->second, at);
    }
    planner.apply_changes(cs.take_changes(), cs.blocked());
    planner.set_targets(target_cells);  // none present (left, or caught): no excitation
    planner.integrate(tick.dt(), sc.step);  // time.step (0.01 s): sub-steps of a longer tick
    m::Command cmd;
    cmd.robot_id(id);
    cmd.tick(tick.tick());
    m::RobotState st;
    st.robot_id(id);
    st.tick(tick.tick());
    st.kind(binn::world::kind_name(me.kind));
    st.footprint(binn::dds::to_wire(body));
    st.status(m::ROBOT_IDLE);
    if (pose) {
      auto cur = binn::dds::to_cell(shape, *pose);
      // Half-way between two cell centres the pose is as near the one it heads to as the one it
      // left: it plans from the one it heads to, as the world drives it (Simulation::command).
      if (cur && commanded && *cur != *commanded) {
        const auto a = binn::dds::to_pose(shape, *cur), b = binn::dds::to_pose(shape, *commanded);
        if (std::hypot(pose->x() - b.x(), pose->y() - b.y()) <= std::hypot(pose->x() - a.x(), pose->y() - a.y()) + 1e-4 * res) {
          (*cur)[0] = (*commanded)[0];
          (*cur)[1] = (*commanded)[1];
        }
      }
      m::Pose2D next = *pose;
      if (cur) {
        // On its goal cell (the lattice's target: the coordination rule's priority), which is
        // not "reached": that is the world's rule (at_target), which the status below reports.
        const bool on_goal_cell = std::find(target_cells.begin(), target_cells.end(), *cur) != target_cells.end();
        if (on_goal_cell) off_goal_since = tick.tick() + 1;
        lat::Cell to = *cur;
        if (coordinating) {
          to = coordinate(*cur, on_goal_cell, tick.tick());
        } else {
          const lat::Move mv = planner.next_move(*cur);
          if (!mv.stay()) to = mv.to;
          if (to != *cur && !lat::connecting_offset(shape, rule, *cur, to)) {
            // A planner fault: the body cannot make this move (a car's is not one of its
            // primitives). It stays, and the robot's exit status says so.
            if (broken_moves++ < 3)
              spdlog::error("robot {}: tick {}: the planner's move from cell ({}, {}, {}) to ({}, {}, {}) is not {}; staying", id,
                            tick.tick(), (*cur)[0], (*cur)[1], (*cur)[2], to[0], to[1], to[2],
                            me.kind == binn::world::RobotKind::Car ? "one of its motion primitives" : "one step to a neighbour");
            to = *cur;
          }
        }
        commanded = to;
        next = binn::dds::to_pose(shape, to);
        bool reached = false;
        for (const auto& [tid, t] : my_targets)
          reached = reached || (t.present() && binn::world::at_target(me, wm.resolution(), {pose->x(), pose->y()}, pose->theta(),
                                                                      {t.pose().x(), t.pose().y()}, t.pose().theta(), sc.success.together));
        st.status(reached ? m::ROBOT_REACHED : (to == *cur ? m::ROBOT_STUCK : m::ROBOT_MOVING));
      }
      cmd.next(next);
      st.pose(*pose);
      st.next(next);
    }
    // The command first: the world's tick waits on it (the state fans out to every peer and
    // tool). The state goes out when its status changes and every state_every ticks: peers
    // need only its footprint (their poses come from the world), and writing it every tick
    // to every peer cost half the 4-robot tick round trip (docs/performance.md).
    io.command.write(cmd);
    if (!last_state || st.status() != last_state->status() || tick.tick() % static_cast<std::uint64_t>(state_every) == 0) {
      io.state.write(st);
      state_written = true;
    } else {
      state_written = false;
    }
    last_state = st;
    // For viewers: the landscape's maximum over θ (a 2-D lattice: its only plane) after this
    // tick's integration, as the snapshots below; `heading` names the θ-plane the robot is in.
    // Best effort; never delays the answer above.
    if (landscape_every > 0 && tick.tick() % static_cast<std::uint64_t>(landscape_every) == 0) {
      int plane = 0;
      if (pose && shape.axes() == 3)
        if (const auto cur = binn::dds::to_cell(shape, *pose)) plane = (*cur)[2];
      const auto top = max_over_heading(planner.network().activity(), shape);
      m::LandscapeSlice ls;
      ls.robot_id(id);
      ls.tick(tick.tick());
      ls.width(static_cast<std::uint32_t>(shape.size(0)));
      ls.height(static_cast<std::uint32_t>(shape.size(1)));
      ls.heading(static_cast<std::uint32_t>(plane));
      ls.activity().resize(top.size());
      std::transform(top.begin(), top.end(), ls.activity().begin(), [](double a) { return static_cast<float>(a); });
      io.landscape.write(ls);
    }
    answer_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tick_in).count());
    // After the answer: a landscape snapshot for the run folder's pictures (binn render).
    if (!snap.dir.empty() && snap_every > 0 && tick.tick() % static_cast<std::uint64_t>(snap_every) == 0) {
      const auto& act = planner.network().activity();
      binn::world::Landscape l;
      l.robot = id;
      l.tick = static_cast<long long>(tick.tick());
      l.width = shape.size(0);
      l.height = shape.size(1);
      l.resolution = res;
      const auto top = max_over_heading(act, shape);
      l.activity.assign(top.begin(), top.end());
      try {
        binn::world::write_landscape(snap.dir + "/" + binn::world::landscape_file_name(id, l.tick), l);
      } catch (const binn::world::WriteError& e) {
        // The run goes on (its verdict is the world's); the robot's exit status says a file is missing.
        spdlog::error("robot {}: {}; no more landscape snapshots", id, e.what());
        snap_every = 0;
        write_failed = true;
      }
    }
  }
  if (coordinating)
    spdlog::info("robot {}: coordination: pushed aside in {} decision(s), {} move(s) vetoed by the safety pass", id,
                 pushed_ticks, vetoes);
  if (!answer_ms.empty())
    spdlog::info("robot {}: {} ticks answered; tick in -> command out: median {:.3f} ms, p99 {:.3f} ms", id,
                 answer_ms.size(), binn::lattice::percentile(answer_ms, 0.5), binn::lattice::percentile(answer_ms, 0.99));
  if (broken_moves > 0)
    spdlog::error("robot {}: {} planned move(s) broke its motion rule and were not commanded (a planner fault)", id, broken_moves);
  if (last_state && !state_written) io.state.write(*last_state);  // the final state, always
  // The last state reaches its readers before this writer goes away (lossy links included),
  // also when a stop signal came after the run's end (a launcher stopping what is left); not
  // when it stopped the run itself: the launcher that sent it waits 5 s before SIGKILL.
  if (summary_seen || !g_stop) io.state.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(g_stop ? 1.0 : 2.0));
  return world_left || write_failed || broken_moves > 0 ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_pattern("binn-robot: %^%l%$: %v");
  CLI::App app{"binn-robot — one robot's neural-lattice planning service over DDS"};
  app.footer("Exit codes: 0 the run ended (the world's summary came), 2 bad input (the scenario, an option, an unknown --id, "
             "--security credentials that cannot be used: the file named), "
             "3 a world, DDS or file failure (no world within the start's wait, the world left mid-run without a summary, or a "
             "landscape snapshot or log that could not be written: the message names the file and why; or a planner fault: a planned "
             "move that broke the robot's motion rule, which it did not command).");
  std::string scenario, id, profile;
  int domain = 0;
  app.add_option("scenario", scenario, "scenario file (YAML): the robot's kind, speed, target, model")->required();
  app.add_option("--id", id, "robot id in the scenario")->required();
  std::string run_id;
  app.add_option("--run-id", run_id,
                 "take only the world of this run (binn/world/map's run id, 1 to 16 hex digits; binn launch gives one); "
                 "default: the first world whose map arrives")
      ->check(binn::world::check_run_id);
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profile", profile, binn::dds::kProfileOptionHelp);
  int landscape_every = 10;
  app.add_option("--landscape-every", landscape_every,
                 "publish a landscape slice (binn/robot/landscape, best effort) every N ticks; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  int state_every = 10;
  app.add_option("--state-every", state_every,
                 "publish binn/robot/state every N ticks, and whenever its status changes (and the last one); arms: every tick")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  Snapshots snap;
  app.add_option("--snapshot-dir", snap.dir,
                 "write landscape snapshots (landscape-ID-TICK.csv, max over heading) into this folder");
  app.add_option("--snapshot-every", snap.every, "ticks between landscape snapshots (with --snapshot-dir)")
      ->check(CLI::PositiveNumber);
  int threads = 1;
  app.add_option("--threads", threads,
                 "threads of the lattice step (OpenMP): more on a robot's own multi-core computer; keep 1 when robots share a host's cores; capped at the cores this process may run on, with a warning")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  std::string security;
  app.add_option("--security", security, binn::dds::kSecurityOptionHelp);
  return binn::world::service_main(app, argc, argv, scenario, [&](const binn::world::Scenario& sc) {
    const bool arm = sc.robot(id).is_arm();  // an unknown --id: exit 2 first
    if (binn::dds::use_security_option(security, binn::dds::Identity::robot_id(id)))
      spdlog::info("robot {}: DDS Security: joining as robot.{} with the credentials in {}", id, id, binn::dds::security_in_use()->dir.string());
    if (!run_id.empty()) binn::robot::expect_run(std::stoull(run_id, nullptr, 16));
    if (const auto tc = binn::lattice::cap_threads(threads); !tc.warning.empty()) {
      spdlog::warn("{}", tc.warning);
      threads = tc.threads;
    }
    if (!snap.dir.empty() && snap.every == 0) snap.every = 100;
    if (!snap.dir.empty()) std::filesystem::create_directories(snap.dir);
    binn::dds::set_participant_name("binn-robot " + id);  // what discovery shows (binn echo --list --live)
    if (arm)
      return binn::robot::run_arm(sc, id, domain, profile, snap.dir, snap.every, landscape_every, threads);
    return run(sc, id, domain, profile, landscape_every, state_every, snap, threads);
  });
}
