// binn-robot for a mobile robot, step by step (issue 19: its 530-line run() split): the team it
// coordinates with (Team), its lattice built from the map (MobileRobot's constructor), the
// start (wait_for_start, say_hello), then per tick: the tick's inputs (take_inputs), the C-space
// (update_cspace), the integration, the decision (decide: its lattice's next move checked
// against its motion rule, or the coordination rule's, coordinate), the command and state
// (answer), the landscape for viewers and snapshots; at the end its reports (finish).
#include "mobile_robot.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "binn/lattice/coordination.hpp"
#include "binn/lattice/cspace.hpp"
#include "binn/lattice/scene.hpp"
#include "binn/lattice/statistics.hpp"
#include "binn/service/files.hpp"
#include "binn/service/landscape.hpp"
#include "binn/service/service.hpp"
#include "robot_io.hpp"

namespace binn::robot {
namespace {

using namespace std::chrono_literals;
namespace m = binn::msg;
namespace lat = binn::lattice;
using binn::scenario::RobotKind;

// The footprint of a peer this robot must give way to: one cell larger all round.
lat::Polygon grown(binn::scenario::ScenarioRobot r, double by) {
  r.radius += by;
  r.length += 2 * by;
  r.width += 2 * by;
  return binn::scenario::footprint(r);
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

// The robots this one coordinates with, and whose poses and states it uses. A coordinating robot
// knows its coordinating peers from their intents (relayed by the world), so it does not use
// their poses (every robot's come with the tick) or read their states: their writers filter
// them out (k, not k², samples; docs/performance.md).
struct Team {
  bool coordinating{false};
  std::vector<std::size_t> members;   // scenario indices of the coordinating robots, this one included
  std::size_t my_slot{0};
  std::vector<std::string> pose_ids;  // the robots whose poses and states it uses; empty: every robot's
  std::set<std::string> peer_target_ids;  // the coordinating peers' targets (their goals)
  std::set<std::string> member_ids;

  Team(const binn::scenario::Scenario& sc, const std::string& id) : coordinating(sc.coordinates(sc.robot(id))) {
    if (!coordinating) return;
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      const auto& r = sc.robots[i];
      if (r.id == id || !sc.coordinates(r)) pose_ids.push_back(r.id);
      if (!sc.coordinates(r)) continue;
      if (r.id == id) my_slot = members.size();
      members.push_back(i);
      member_ids.insert(r.id);
      if (r.id != id) peer_target_ids.insert(r.targets.begin(), r.targets.end());
    }
  }
  bool has(const std::string& rid) const { return member_ids.count(rid) > 0; }
  /// Whose states it reads (their footprints): every peer's, or — coordinating — only those of
  /// peers that do not coordinate (none: no reader at all).
  std::optional<binn::dds::Filter> state_filter(const std::string& id) const {
    if (pose_ids.empty()) return binn::dds::Filter{};
    std::vector<std::string> others;
    for (const auto& r : pose_ids)
      if (r != id) others.push_back(r);
    if (others.empty()) return std::nullopt;
    return binn::dds::robot_id_in(others);
  }
  bool reads_pose_of(const std::string& rid) const {
    return pose_ids.empty() || std::find(pose_ids.begin(), pose_ids.end(), rid) != pose_ids.end();
  }
};

class MobileRobot {
 public:
  MobileRobot(const binn::scenario::Scenario& sc, const std::string& id, const MobileOptions& o, const Team& team, RobotTopics& io,
              const m::WorldMap& wm);
  /// Until the world's clock and poses, the teammates' intents and its targets are in. @returns
  /// 0, or the exit code (3).
  int wait_for_start();
  void say_hello();
  /// The ticks, until the world's summary, the world's end or a stop signal.
  void run_ticks();
  /// @returns the exit code.
  int finish();

 private:
  void keep_target(const m::Target& t);
  void refresh_target_cells();
  bool take_inputs(const m::ClockTick& now);
  void update_cspace();
  std::optional<lat::Cell> planning_cell() const;
  lat::Cell decide(lat::Cell cur, std::uint64_t tick, const lat::DynamicPlanner::Decision& d);
  lat::Cell coordinate(const lat::Cell& cur, bool on_goal_cell, std::uint64_t k);
  std::optional<bool> absorb_intent_sets(std::uint64_t k);
  bool gather_intents(std::uint64_t k);
  std::vector<lat::coord::Agent> team_agents(std::uint64_t k);
  std::vector<std::size_t> peer_goal_cells() const;
  lat::coord::DeadEnds goal_pockets(const std::vector<std::size_t>& goals) const;
  /// goal_pockets(goals), computed again only when the lattice's blocked cells or the goals
  /// changed (a walk over every cell and move: at k = 24, 3 % of the host's CPU when it ran at
  /// every robot's every decision).
  const lat::coord::DeadEnds& pockets_for(const std::vector<std::size_t>& goals);
  void answer(const m::ClockTick& tick, std::chrono::steady_clock::time_point tick_in, const std::optional<lat::Cell>& cur,
              const lat::DynamicPlanner::Decision& d);
  void publish_landscape(std::uint64_t tick);
  void write_snapshot(std::uint64_t tick);

  const binn::scenario::Scenario& sc_;
  const std::string id_;
  const binn::scenario::ScenarioRobot& me_;
  const MobileOptions& o_;
  const Team& team_;
  RobotTopics& io_;
  const m::WorldMap& wm_;
  const std::atomic<bool>& stop_ = binn::service::stop_requested();
  const double res_;  // its own lattice resolution, or the world's
  const lat::Shape shape_;
  const lat::Polygon body_;
  lat::CSpace cs_;
  // The moves it may make (motion_rule), held apart from the planner's lattice: every move the
  // planner makes is checked against it, so a planner that breaks it is caught here (and again
  // by the world).
  const lat::Neighbourhood rule_;
  lat::DynamicPlanner planner_;
  const std::chrono::milliseconds start_wait_;
  int snap_every_;
  std::map<std::string, int> peer_ids_;             // robot id -> its obstacle in the C-space
  std::map<std::string, m::RobotPose> poses_;       // latest world pose of every robot
  std::map<std::string, lat::Polygon> footprints_;  // peers' footprints from their states
  // This robot's targets (one, or several to catch the closest or all of): the latest sample
  // of each, and the cells of those present, which excite its lattice.
  std::map<std::string, m::Target> my_targets_;
  std::vector<lat::Cell> target_cells_;
  std::map<std::string, m::Target> peer_targets_;   // coordinating peers' targets (goal pockets)
  std::map<std::string, m::Obstacle> moving_;       // latest sample of every moving obstacle
  std::map<std::string, int> obstacle_ids_;         // moving obstacle -> its obstacle in the C-space
  std::set<std::string> bad_shapes_;
  std::optional<m::Pose2D> pose_;
  std::map<std::string, m::Intent> intents_;  // latest intent of every coordinating robot
  std::map<std::string, std::pair<std::uint64_t, lat::Vec2>> decided_;  // each teammate's latest joint decision: tick, cell
  std::set<std::string> silent_;              // peers whose intents stopped coming (not waited for)
  std::optional<lat::coord::DeadEnds> pockets_;  // pockets_for's: of pockets_goals_ on the lattice as it was
  std::vector<std::size_t> pockets_goals_;
  std::optional<lat::Cell> commanded_;        // the cell this robot last commanded
  std::uint64_t off_goal_since_{0};           // tick since which it has been off its target (priority)
  std::size_t pushed_ticks_{0}, vetoes_{0};
  std::size_t stayed_unset_{0};  // decisions it sat out: its tick's intent set without its own, or none
  int broken_moves_{0};         // planned moves that broke its motion rule (commanded as a stay)
  bool write_failed_{false};    // a landscape snapshot could not be written (exit 3)
  std::optional<m::RobotState> last_state_;  // the latest state, written or not
  bool state_written_{false};
  std::vector<double> answer_ms_;  // per tick: the tick taken -> the command written
  bool summary_seen_{false}, world_left_{false};
};

MobileRobot::MobileRobot(const binn::scenario::Scenario& sc, const std::string& id, const MobileOptions& o, const Team& team,
                         RobotTopics& io, const m::WorldMap& wm)
    : sc_(sc),
      id_(id),
      me_(sc.robot(id)),
      o_(o),
      team_(team),
      io_(io),
      wm_(wm),
      res_(me_.cell_size(wm.resolution())),
      shape_(binn::scenario::planning_lattice(me_, wm.width(), wm.height(), wm.resolution())),
      body_(binn::scenario::footprint(me_)),
      cs_(shape_, body_, me_.clearance),  // the footprint grown by the robot's clearance
      rule_(binn::scenario::motion_rule(me_, shape_)),
      // A car connects only along its six motion primitives per heading bin (thesis ch. 5);
      // every other robot to its neighbours.
      planner_(shape_, me_.model, binn::scenario::motion_rule(me_, shape_), o.threads),
      // As long as the world waits for its robots (30 s + 1.5 s per robot: discovery of many
      // processes on few cores takes its time).
      start_wait_(30000 + 1500 * static_cast<long>(sc.robots.size())),
      snap_every_(o.snapshot_every) {
  // The world's boundary is a wall: slabs just outside it.
  const double W = wm.width(), H = wm.height(), slab_t = 1.0;
  for (const auto& slab : {lat::rectangle(-slab_t, -slab_t, W + slab_t, 0), lat::rectangle(-slab_t, H, W + slab_t, H + slab_t),
                           lat::rectangle(-slab_t, -slab_t, 0, H + slab_t), lat::rectangle(W, -slab_t, W + slab_t, H + slab_t)})
    cs_.add(slab);
  for (const auto& ob : static_obstacles(wm, id)) cs_.add(ob);
  planner_.set_blocked(cs_.blocked());
  (void)cs_.take_changes();
  spdlog::info("robot {}: {}x{}{} lattice, model {}, {} thread{}, {}, waiting for ticks", id, shape_.size(0), shape_.size(1),
               me_.has_heading() ? fmt::format("x{}", me_.headings) : std::string(), lat::to_string(me_.model.model), o.threads,
               o.threads == 1 ? "" : "s",
               team.coordinating ? fmt::format("coordinating with {} peer(s) over binn/robot/intent, relayed by the world", team.members.size() - 1)
                                 : std::string("peers as moving obstacles"));
}

void MobileRobot::keep_target(const m::Target& t) {
  if (std::find(me_.targets.begin(), me_.targets.end(), t.id()) != me_.targets.end()) my_targets_[t.id()] = t;
  if (team_.peer_target_ids.count(t.id())) peer_targets_[t.id()] = t;
}

void MobileRobot::refresh_target_cells() {
  target_cells_.clear();
  for (const auto& [tid, t] : my_targets_)
    if (t.present())
      if (const auto c = binn::dds::to_cell(shape_, t.pose())) target_cells_.push_back(*c);
}

// Ready: once the world's clock and poses reach this robot and its target is known, say so
// (the world starts on it; a target arriving a few ticks late would change the run).
int MobileRobot::wait_for_start() {
  if (!io_.clock.wait_for_writers(1, start_wait_)) {
    spdlog::error("robot {}: no world on domain {} within {} s", id_, o_.domain, start_wait_.count() / 1000);
    return 3;
  }
  // Coordinating: its intent writer matched with the world's reader, the relay, before the first
  // tick (the topic is volatile: a sample written before the match would never reach it). The
  // world waits for its intent-set writer to match every coordinating robot's reader.
  if (team_.coordinating && !binn::dds::wait_until([&] { return io_.intent->matched_by(*io_.world_); }, start_wait_)) {
    spdlog::error("robot {}: its intent writer not matched with the world's reader (participant {}) within {} s", id_,
                  binn::dds::to_string(*io_.world_), start_wait_.count() / 1000);
    return 3;
  }
  const bool have_target = binn::dds::wait_until([&] {
    for (const auto& t : io_.targets.take()) keep_target(t);
    refresh_target_cells();
    return my_targets_.size() == me_.targets.size() && !target_cells_.empty();
  }, start_wait_);  // the world announces them every second until the run starts
  if (!have_target) {
    spdlog::error("robot {}: its target(s) not published within {} s", id_, start_wait_.count() / 1000);
    return 3;
  }
  return 0;
}

// Hello from where the world has this robot: its start, or — restarted mid-run — the pose its
// body holds (the world's latest pose of it, if one has arrived).
void MobileRobot::say_hello() {
  m::RobotState hello;  // written once: binn/robot/state is transient-local (docs/topics.md)
  hello.robot_id(id_);
  hello.kind(binn::scenario::kind_name(me_.kind));
  hello.footprint(binn::dds::to_wire(body_));
  hello.status(m::ROBOT_IDLE);
  hello.pose().x(me_.start.x);
  hello.pose().y(me_.start.y);
  hello.pose().theta(me_.start_heading);
  if (const auto q = io_.latest_pose(id_)) hello.pose(q->pose());
  hello.next(hello.pose());
  io_.state.write(hello);
  // Until the world's pose of it arrives, it is where it said hello from (a command without a
  // pose went out as (0, 0): the world drove 26 robots of a k = 64 run at the origin through
  // the walls, when their own pose of tick 0 came late).
  pose_ = hello.pose();
}

// The cells of the coordinating peers' goals (their targets as the world publishes them).
std::vector<std::size_t> MobileRobot::peer_goal_cells() const {
  const lat::Indexer dix(shape_);
  std::vector<std::size_t> goals;
  for (const auto& [tid, t] : peer_targets_)
    if (t.present())
      if (const auto c = binn::dds::to_cell(shape_, t.pose())) goals.push_back(static_cast<std::size_t>(dix.index(*c)));
  return goals;
}

// The dead ends of this robot's lattice as it is now (static and moving obstacles; its
// coordinating peers are not in it), marked where they hold one of `goals`.
lat::coord::DeadEnds MobileRobot::goal_pockets(const std::vector<std::size_t>& goals) const {
  const lat::Indexer dix(shape_);
  const auto& net = planner_.network();
  const auto& offsets = net.neighbourhood().offsets();
  if (goals.empty()) return lat::coord::DeadEnds{};  // no pocket to flag
  return lat::coord::dead_ends(shape_.cells(), [&](std::size_t v, std::vector<std::size_t>& out) {
    const lat::Cell c = dix.cell(static_cast<std::int64_t>(v));
    if (net.blocked(c)) return;
    for (std::size_t k = 0; k < offsets.size(); ++k)
      if (net.legal_move(c, k)) out.push_back(static_cast<std::size_t>(dix.index(lat::shifted(shape_, c, offsets[k].delta))));
  }, goals);
}

const lat::coord::DeadEnds& MobileRobot::pockets_for(const std::vector<std::size_t>& goals) {
  if (!pockets_ || goals != pockets_goals_) {
    pockets_ = goal_pockets(goals);
    pockets_goals_ = goals;
  }
  return *pockets_;
}

// The world's intent sets (binn-world relays every coordinating robot's intent of a tick as one
// set): each peer's latest intent kept, whatever the tick (in transit too, so a peer that falls
// silent is where its latest intent had it). @returns whether the set of tick k came, and then
// whether it held this robot's own intent.
std::optional<bool> MobileRobot::absorb_intent_sets(std::uint64_t k) {
  std::optional<bool> got;
  for (const auto& set : io_.intent_sets->take()) {
    bool own = false;
    for (const auto& x : set.intents()) {
      if (x.robot_id() == id_) {
        own = true;
        continue;
      }
      if (!team_.has(x.robot_id())) continue;
      const auto it = intents_.find(x.robot_id());
      if (it != intents_.end() && it->second.tick() > x.tick()) continue;  // never back in time
      if (x.tick() >= k && silent_.erase(x.robot_id())) spdlog::info("robot {}: peer {} coordinates again", id_, x.robot_id());
      intents_[x.robot_id()] = x;
    }
    if (set.tick() == k) got = own;
  }
  return got;
}

// The set of tick k, waited for until the world moves on without this robot (a newer tick is
// in: the world's late timeout), or 10 s (the first tick as long as the start may take: the
// world waits as long for it). A peer missing from it is silent (team_agents). @returns whether
// it came with this robot's own intent in it: if not, the others decide with this robot as a
// fixed obstacle where it is, and it stays.
bool MobileRobot::gather_intents(std::uint64_t k) {
  const auto deadline = std::chrono::steady_clock::now() + (k == 0 ? std::max<std::chrono::milliseconds>(start_wait_, 10s) : 10s);
  auto got = absorb_intent_sets(k);
  while (!got && std::chrono::steady_clock::now() < deadline && !stop_ && io_.clock.get()->get_unread_count() == 0) {
    io_.intent_sets->wait(2ms);
    got = absorb_intent_sets(k);
  }
  if (!got.value_or(false) && ++stayed_unset_ <= 3)  // then counted (finish)
    spdlog::warn("robot {}: tick {}: {}; it stays", id_, k,
                 got ? "its own intent came too late for the world's set of intents" : "the world's set of intents did not come");
  return got.value_or(false);
}

// The team as the coordination rule sees it at tick k: each teammate from its intent of the
// tick, or — silent — a fixed obstacle on its last known way (it may be going on to it).
std::vector<lat::coord::Agent> MobileRobot::team_agents(std::uint64_t k) {
  std::vector<lat::coord::Agent> agents;
  for (const std::size_t i : team_.members) {
    const auto& r = sc_.robots[i];
    lat::coord::Agent a;
    a.radius = r.radius;
    a.speed = r.speed;
    a.grid_speed = r.grid_speed;
    const auto it = intents_.find(r.id);
    if (it != intents_.end() && it->second.tick() >= k) {
      const auto& x = it->second;
      a.at = {x.at().x(), x.at().y()};
      a.at_rest = x.at_rest();
      a.to = {x.to().x(), x.to().y()};
      for (const auto& c : x.candidates()) a.candidates.push_back({c.x(), c.y()});
      a.pocket.assign(x.pocket().begin(), x.pocket().end());
      if (x.has_goal()) a.goal = lat::Vec2{x.goal().x(), x.goal().y()};
      a.priority = x.priority();
    } else {
      if (!silent_.count(r.id)) {
        silent_.insert(r.id);
        spdlog::warn("robot {}: tick {}: no intent from peer {} (latest: {}); keeping clear of where it is going", id_, k, r.id,
                     it == intents_.end() ? std::string("none") : "tick " + std::to_string(it->second.tick()));
      }
      a.at_rest = false;
      if (it != intents_.end()) {
        a.at = {it->second.at().x(), it->second.at().y()};
        a.to = {it->second.to().x(), it->second.to().y()};
        // At rest in its last intent: it went where the joint decision of that tick sent it.
        if (const auto dit = decided_.find(r.id); it->second.at_rest() && dit != decided_.end() && dit->second.first == it->second.tick())
          a.to = dit->second.second;
      } else {
        a.at = a.to = lat::Vec2{r.start.x, r.start.y};
      }
    }
    agents.push_back(std::move(a));
  }
  return agents;
}

// One step of the coordination rule at tick k from cell `cur`: publish this robot's intent; in
// transit it goes on to the cell it commanded; at rest it waits for every coordinating peer's
// intent of tick k (gather_intents) and takes its own part of the joint decision.
lat::Cell MobileRobot::coordinate(const lat::Cell& cur, bool on_goal_cell, std::uint64_t k) {
  const auto here = binn::dds::to_pose(shape_, cur);
  const bool at_centre = std::hypot(pose_->x() - here.x(), pose_->y() - here.y()) < 1e-3 * res_;
  const bool at_rest = at_centre && (!commanded_ || ((*commanded_)[0] == cur[0] && (*commanded_)[1] == cur[1]));
  m::Intent own;
  own.robot_id(id_);
  own.tick(k);
  own.at_rest(at_rest);
  own.at().x(at_rest ? here.x() : pose_->x());
  own.at().y(at_rest ? here.y() : pose_->y());
  // Off a cell centre with no command of its own yet (restarted while its body was held
  // between nodes): in transit to the nearest node, where the world takes its body first.
  const lat::Cell going = commanded_ ? *commanded_ : cur;
  const auto dest = at_rest ? here : binn::dds::to_pose(shape_, going);
  own.to().x(dest.x());
  own.to().y(dest.y());
  own.has_goal(target_cells_.size() == 1);  // one target: its cell (pushed peers keep off it)
  if (own.has_goal()) {
    const auto g = binn::dds::to_pose(shape_, target_cells_[0]);
    own.goal().x(g.x());
    own.goal().y(g.y());
  }
  if (at_rest) {
    const auto& pockets = pockets_for(peer_goal_cells());
    const lat::Indexer dix(shape_);
    for (const auto& mv : planner_.network().ranked_moves(cur)) {
      const auto q = binn::dds::to_pose(shape_, mv.to);
      m::Vec2 v;
      v.x(q.x());
      v.y(q.y());
      own.candidates().push_back(v);
      const auto to = static_cast<std::size_t>(dix.index(mv.to));
      own.pocket().push_back(pockets.into_goal_pocket(static_cast<std::size_t>(dix.index(cur)), to));
    }
  }
  // PIBT's priority: how long it has been off its target, and a fixed tie-break in (0, 1).
  const std::size_t n = team_.members.size();
  const double tie = static_cast<double>(n - team_.my_slot) / static_cast<double>(n + 1);
  own.priority((on_goal_cell ? 0.0 : static_cast<double>(k + 1 - std::min(k + 1, off_goal_since_))) + tie);
  io_.intent->write(own);
  intents_[id_] = own;
  if (!at_rest) {
    (void)absorb_intent_sets(k);  // the latest of every peer, should one fall silent
    return going;
  }
  if (!gather_intents(k)) return cur;
  const auto d = lat::coord::decide(team_agents(k), binn::scenario::Scenario::kCoordinationMargin);
  for (std::size_t j = 0; j < n; ++j) decided_[sc_.robots[team_.members[j]].id] = {k, d.next[j]};
  vetoes_ += d.vetoed;
  if (d.pushed[team_.my_slot]) ++pushed_ticks_;
  m::Pose2D q;
  q.x(d.next[team_.my_slot].x);
  q.y(d.next[team_.my_slot].y);
  q.theta(0.0);
  const auto c = binn::dds::to_cell(shape_, q);
  return c ? *c : cur;
}

// Lockstep: plan tick k from the world's poses, moving obstacles and moving target of tick k —
// all published before the tick — so a run is the same run every time (peers' states only add
// their footprint). @returns whether every one of them is in.
bool MobileRobot::take_inputs(const m::ClockTick& now) {
  const std::uint64_t tick = now.tick();
  for (const auto& q : now.poses()) poses_[q.robot_id()] = q;
  for (const auto& ob : io_.obstacles.take()) moving_[ob.id()] = ob;
  for (const auto& t : io_.targets.take()) keep_target(t);
  for (const auto& r : sc_.robots) {
    if (!team_.reads_pose_of(r.id)) continue;
    const auto it = poses_.find(r.id);
    if (it == poses_.end() || it->second.tick() < tick) return false;
  }
  for (const auto& ob : sc_.obstacles) {
    if (!ob.dynamic()) continue;
    const auto it = moving_.find(ob.id);
    if (it == moving_.end() || it->second.tick() < tick) return false;
  }
  for (const auto& tid : me_.targets) {
    if (!sc_.target(tid).dynamic()) continue;  // dynamic ones come every tick
    const auto it = my_targets_.find(tid);
    if (it == my_targets_.end() || it->second.tick() < tick) return false;
  }
  return true;
}

// The tick's obstacles into the C-space: dynamic ones (a malformed shape: dropped, one line, the
// last stands; one not present — a scenario event removed it, or not yet added — out), and the
// peers it treats as moving obstacles.
void MobileRobot::update_cspace() {
  for (const auto& [oid, ob] : moving_) {
    if (!ob.present()) {
      if (const auto it = obstacle_ids_.find(oid); it != obstacle_ids_.end()) {
        cs_.remove(it->second);
        obstacle_ids_.erase(it);
      }
      continue;
    }
    const auto shape = binn::dds::to_obstacle(ob.shape());
    if (!shape) {
      if (bad_shapes_.insert(oid).second) spdlog::warn("robot {}: dropped a malformed shape of obstacle '{}'", id_, oid);
      continue;
    }
    if (const auto it = obstacle_ids_.find(oid); it == obstacle_ids_.end())
      obstacle_ids_[oid] = cs_.add(*shape);
    else
      cs_.move(it->second, *shape);
  }
  if (const auto it = poses_.find(id_); it != poses_.end()) pose_ = it->second.pose();
  io_.take_footprints(id_, footprints_);
  // Peers are moving obstacles within the robot's peer horizon; farther ones are left out (they
  // will have moved by the time they matter, and a peer parked on this robot's target must not
  // erase the whole landscape: two robots swapping places would deadlock).
  for (const auto& r : sc_.robots) {
    if (r.id == id_ || (team_.coordinating && sc_.coordinates(r))) continue;  // the rule keeps clear of those
    const auto it = poses_.find(r.id);
    if (it == poses_.end() || !std::isfinite(it->second.pose().x()) || !std::isfinite(it->second.pose().y())) continue;
    const double px = it->second.pose().x(), py = it->second.pose().y(), pth = it->second.pose().theta();
    const bool near = pose_ && std::hypot(px - pose_->x(), py - pose_->y()) <= me_.peer_horizon;
    // Priority by id breaks the mirror symmetry of lockstep (two robots that see each other the
    // same way would dodge the same way forever): a robot keeps an extra cell of clearance from
    // peers whose id sorts before its own.
    const auto fit = footprints_.find(r.id);
    const lat::Polygon b = r.id < id_ ? grown(r, res_) : (fit != footprints_.end() ? fit->second : binn::scenario::footprint(r));
    // Out of the horizon: parked far outside the world, where it blocks nothing.
    const lat::Obstacle at = near ? lat::placed(b, px, py, std::isfinite(pth) ? pth : 0.0) : lat::placed(b, -1e3, -1e3, 0);
    if (const auto pit = peer_ids_.find(r.id); pit == peer_ids_.end())
      peer_ids_[r.id] = cs_.add(at);
    else
      cs_.move(pit->second, at);
  }
}

// The cell to command from `cur`: the coordination rule's, or the planning cycle's move, which
// must be one of its motion rule's (a planner fault otherwise: it stays, and its exit status
// says so).
lat::Cell MobileRobot::decide(lat::Cell cur, std::uint64_t tick, const lat::DynamicPlanner::Decision& d) {
  // On its goal cell (the lattice's target: the coordination rule's priority), which is not
  // "reached": that is the world's rule (at_target), which the robot's status reports.
  const bool on_goal_cell = std::find(target_cells_.begin(), target_cells_.end(), cur) != target_cells_.end();
  if (on_goal_cell) off_goal_since_ = tick + 1;
  if (team_.coordinating) return coordinate(cur, on_goal_cell, tick);
  if (!d.broke_rule) return d.move.stay() ? cur : d.move.to;
  if (broken_moves_++ < 3)
    spdlog::error("robot {}: tick {}: the planner's move from cell ({}, {}, {}) to ({}, {}, {}) is not {}; staying", id_, tick,
                  cur[0], cur[1], cur[2], d.move.to[0], d.move.to[1], d.move.to[2],
                  me_.kind == RobotKind::Car ? "one of its motion primitives" : "one step to a neighbour");
  return cur;
}

// The cell it plans from: the one nearest its pose — or, half-way between two cell centres,
// the one it heads to, as the world drives it (Simulation::command). None without a pose.
std::optional<lat::Cell> MobileRobot::planning_cell() const {
  if (!pose_) return std::nullopt;
  auto cur = binn::dds::to_cell(shape_, *pose_);
  if (cur && commanded_ && *cur != *commanded_) {
    const auto a = binn::dds::to_pose(shape_, *cur), b = binn::dds::to_pose(shape_, *commanded_);
    if (std::hypot(pose_->x() - b.x(), pose_->y() - b.y()) <= std::hypot(pose_->x() - a.x(), pose_->y() - a.y()) + 1e-4 * res_) {
      (*cur)[0] = (*commanded_)[0];
      (*cur)[1] = (*commanded_)[1];
    }
  }
  return cur;
}

// The command of the tick, then its state. The command first: the world's tick waits on it (the
// state fans out to every peer and tool). The state goes out when its status changes and every
// state_every ticks: peers need only its footprint (their poses come from the world), and
// writing it every tick to every peer cost half the 4-robot tick round trip (docs/performance.md).
void MobileRobot::answer(const m::ClockTick& tick, std::chrono::steady_clock::time_point tick_in, const std::optional<lat::Cell>& cur,
                         const lat::DynamicPlanner::Decision& d) {
  m::Command cmd;
  cmd.robot_id(id_);
  cmd.tick(tick.tick());
  m::RobotState st;
  st.robot_id(id_);
  st.tick(tick.tick());
  st.kind(binn::scenario::kind_name(me_.kind));
  st.footprint(binn::dds::to_wire(body_));
  st.status(m::ROBOT_IDLE);
  if (pose_) {
    m::Pose2D next = *pose_;
    if (cur) {
      const lat::Cell to = decide(*cur, tick.tick(), d);
      commanded_ = to;
      next = binn::dds::to_pose(shape_, to);
      bool reached = false;
      for (const auto& [tid, t] : my_targets_)
        reached = reached || (t.present() && binn::scenario::at_target(me_, wm_.resolution(), {pose_->x(), pose_->y()}, pose_->theta(),
                                                                    {t.pose().x(), t.pose().y()}, t.pose().theta(), sc_.success.together));
      st.status(reached ? m::ROBOT_REACHED : (to == *cur ? m::ROBOT_STUCK : m::ROBOT_MOVING));
    }
    cmd.next(next);
    st.pose(*pose_);
    st.next(next);
  }
  io_.command.write(cmd);
  if (!last_state_ || st.status() != last_state_->status() || tick.tick() % static_cast<std::uint64_t>(o_.state_every) == 0) {
    io_.state.write(st);
    state_written_ = true;
  } else {
    state_written_ = false;
  }
  last_state_ = st;
  publish_landscape(tick.tick());
  answer_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tick_in).count());
}

// For viewers: the landscape's maximum over θ (a 2-D lattice: its only plane) after this tick's
// integration, as the snapshots; `heading` names the θ-plane the robot is in. Best effort; never
// delays the answer (written after the command).
void MobileRobot::publish_landscape(std::uint64_t tick) {
  if (o_.landscape_every <= 0 || tick % static_cast<std::uint64_t>(o_.landscape_every) != 0) return;
  int plane = 0;
  if (pose_ && shape_.axes() == 3)
    if (const auto cur = binn::dds::to_cell(shape_, *pose_)) plane = (*cur)[2];
  const auto top = max_over_heading(planner_.network().activity(), shape_);
  m::LandscapeSlice ls;
  ls.robot_id(id_);
  ls.tick(tick);
  ls.width(static_cast<std::uint32_t>(shape_.size(0)));
  ls.height(static_cast<std::uint32_t>(shape_.size(1)));
  ls.heading(static_cast<std::uint32_t>(plane));
  ls.activity().resize(top.size());
  std::transform(top.begin(), top.end(), ls.activity().begin(), [](double a) { return static_cast<float>(a); });
  io_.landscape.write(ls);
}

// After the answer: a landscape snapshot for the run folder's pictures (binn render).
void MobileRobot::write_snapshot(std::uint64_t tick) {
  if (o_.snapshot_dir.empty() || snap_every_ <= 0 || tick % static_cast<std::uint64_t>(snap_every_) != 0) return;
  binn::service::Landscape l;
  l.robot = id_;
  l.tick = static_cast<long long>(tick);
  l.width = shape_.size(0);
  l.height = shape_.size(1);
  l.resolution = res_;
  const auto top = max_over_heading(planner_.network().activity(), shape_);
  l.activity.assign(top.begin(), top.end());
  try {
    binn::service::write_landscape(o_.snapshot_dir + "/" + binn::service::landscape_file_name(id_, l.tick), l);
  } catch (const binn::service::WriteError& e) {
    // The run goes on (its verdict is the world's); the robot's exit status says a file is missing.
    spdlog::error("robot {}: {}; no more landscape snapshots", id_, e.what());
    snap_every_ = 0;
    write_failed_ = true;
  }
}

void MobileRobot::run_ticks() {
  for (;;) {
    const auto next = io_.next_tick(stop_, id_, o_.domain);
    summary_seen_ = next.what == RobotTopics::NextTick::What::Summary;
    world_left_ = next.what == RobotTopics::NextTick::What::WorldLeft;
    if (next.what != RobotTopics::NextTick::What::Tick) break;
    const m::ClockTick& tick = next.tick;
    const auto tick_in = std::chrono::steady_clock::now();
    io_.wait_for_tick([&] { return take_inputs(tick); }, stop_, id_, tick.tick(),
                      tick.tick() == 0 ? std::max<std::chrono::milliseconds>(start_wait_, 2s) : 2s);
    refresh_target_cells();
    update_cspace();
    const auto changed = cs_.take_changes();
    if (!changed.empty()) pockets_.reset();  // the dead ends may be others now
    planner_.apply_changes(changed, cs_.blocked());
    planner_.set_targets(target_cells_);  // none present (left, or caught): no excitation
    // The planning cycle: integrated over the tick (time.step, 0.01 s: sub-steps of a longer
    // tick), then the next move from its cell, checked against its motion rule (a coordinating
    // robot's move is the coordination rule's: integrated only).
    const auto cur = planning_cell();
    const auto d = planner_.cycle(tick.dt(), sc_.step, team_.coordinating ? std::nullopt : cur, &rule_);
    answer(tick, tick_in, cur, d);
    write_snapshot(tick.tick());
  }
}

int MobileRobot::finish() {
  if (team_.coordinating)
    spdlog::info("robot {}: coordination: pushed aside in {} decision(s), {} move(s) vetoed by the safety pass, {} sat out "
                 "(its intent missed the world's set)", id_, pushed_ticks_, vetoes_, stayed_unset_);
  if (!answer_ms_.empty())
    spdlog::info("robot {}: {} ticks answered, {} skipped; tick in -> command out: median {:.3f} ms, p99 {:.3f} ms", id_,
                 answer_ms_.size(), io_.skipped_ticks(), lat::percentile(answer_ms_, 0.5), lat::percentile(answer_ms_, 0.99));
  if (broken_moves_ > 0)
    spdlog::error("robot {}: {} planned move(s) broke its motion rule and were not commanded (a planner fault)", id_, broken_moves_);
  if (last_state_ && !state_written_) io_.state.write(*last_state_);  // the final state, always
  // The last state reaches its readers before this writer goes away (lossy links included),
  // also when a stop signal came after the run's end (a launcher stopping what is left); not
  // when it stopped the run itself: the launcher that sent it waits 5 s before SIGKILL.
  if (summary_seen_ || !stop_) io_.state.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(stop_ ? 1.0 : 2.0));
  return world_left_ || write_failed_ || broken_moves_ > 0 ? 3 : 0;
}

}  // namespace

int run_mobile(const binn::scenario::Scenario& sc, const std::string& id, const MobileOptions& o) {
  const Team team(sc, id);
  RobotTopics io(o.domain, o.profile, team.state_filter(id),
                 team.coordinating ? std::optional(binn::dds::intent_heartbeat_for(team.members.size())) : std::nullopt,
                 binn::dds::lease_for(sc.robots.size()));
  const auto map = io.wait_for_map(binn::service::stop_requested(), id);
  if (!map) return 0;
  MobileRobot robot(sc, id, o, team, io, *map);
  if (const int rc = robot.wait_for_start(); rc != 0) return rc;
  robot.say_hello();
  robot.run_ticks();
  return robot.finish();
}

}  // namespace binn::robot
