#include "robot_io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <variant>

#include "binn/dds/convert.hpp"

namespace binn::robot {

using namespace std::chrono_literals;

RobotTopics::RobotTopics(int domain, const std::string& profile, const std::optional<binn::dds::Filter>& peer_states,
                         std::optional<std::chrono::milliseconds> intent_heartbeat, double lease)
    : participant(domain, profile.empty() ? binn::dds::default_profile_file() : profile, "", lease),
      map(participant, "binn/world/map"),
      targets(participant, "binn/world/targets"),
      obstacles(participant, "binn/world/obstacles"),
      clock(participant, "binn/clock"),
      summary(participant, "binn/world/summary"),
      command(participant, "binn/robot/command"),
      state(participant, "binn/robot/state"),
      landscape(participant, "binn/robot/landscape") {
  if (intent_heartbeat) {
    intent_sets = std::make_unique<binn::dds::Reader<binn::msg::IntentSet>>(participant, "binn/world/intents");
    intent = std::make_unique<binn::dds::Writer<binn::msg::Intent>>(participant, "binn/robot/intent", *intent_heartbeat);
  }
  // With DDS Security, a peer's state only from that peer's own partition: an authenticated
  // robot cannot pose as another (binn/dds/security.hpp). Intents: the world relays only each
  // robot's own (binn-world).
  if (peer_states) {
    peers = std::make_unique<binn::dds::Reader<binn::msg::RobotState>>(participant, "binn/robot/state", false, *peer_states);
    peers->require_robot_writer([](const binn::msg::RobotState& s) { return s.robot_id(); });
  }
}

namespace {
std::optional<std::uint64_t> g_run;  // binn-robot --run-id
}  // namespace

void expect_run(std::uint64_t run_id) { g_run = run_id; }

std::optional<binn::msg::WorldMap> RobotTopics::wait_for_map(const std::atomic<bool>& stop, const std::string& id) {
  std::set<binn::dds::WriterKey> other_runs;  // each logged once
  while (!stop) {
    map.wait(200ms);
    for (const auto& [m, w] : map.take_with_writer()) {
      if (g_run && m.run_id() != *g_run) {  // another run's world on this domain (issue 16)
        if (other_runs.insert(w).second)
          spdlog::warn("robot {}: ignoring the map of run {:016x} from writer {}: this robot belongs to run {:016x}", id,
                       m.run_id(), binn::dds::to_string(w), *g_run);
        continue;
      }
      bind_world(binn::dds::participant_of(w));
      return m;
    }
  }
  return std::nullopt;
}

// The world topics are taken only from the participant whose map came (issue 16): a
// stranger's clock, summary, obstacles or targets, or a second world's, change nothing.
void RobotTopics::bind_world(const binn::dds::ParticipantKey& world) {
  world_ = world;
  map.accept_only(world);
  targets.accept_only(world);
  obstacles.accept_only(world);
  clock.accept_only(world);
  if (intent_sets) intent_sets->accept_only(world);
  summary.accept_only(world);
}

void RobotTopics::log_strangers(const std::string& id) {
  if (!world_) return;
  auto note = [&](auto& reader) {
    for (const auto& w : reader.take_rejected())
      spdlog::warn("robot {}: ignoring {} from writer {}: not this run's world (participant {})", id, reader.spec().name,
                   binn::dds::to_string(w), binn::dds::to_string(*world_));
  };
  note(map);
  note(targets);
  note(obstacles);
  note(clock);
  if (intent_sets) note(*intent_sets);
  note(summary);
  auto impostor = [&](auto& reader) {
    for (const auto& w : reader.take_rejected())
      spdlog::warn("robot {}: ignoring {} from writer {}: it wrote as a robot whose partition it is not in (DDS Security)", id,
                   reader.spec().name, binn::dds::to_string(w));
  };
  if (peers) impostor(*peers);
}

bool RobotTopics::wait_for_tick(const std::function<bool()>& complete, const std::atomic<bool>& stop,
                                const std::string& id, std::uint64_t tick, std::chrono::milliseconds patience) {
  log_strangers(id);
  // Blocking on the obstacle reader (woken by the next moving obstacle), not polling: this is the
  // tick's latency (poses come with the tick; a moving target is polled every 2 ms).
  const auto deadline = std::chrono::steady_clock::now() + patience;
  bool done = complete();
  while (!done && std::chrono::steady_clock::now() < deadline && !stop) {
    obstacles.wait(2ms);
    done = complete();
  }
  if (!done) spdlog::warn("robot {}: tick {}: not every moving obstacle or target arrived; planning with the latest", id, tick);
  return done;
}

RobotTopics::NextTick RobotTopics::next_tick(const std::atomic<bool>& stop, const std::string& id, int domain) {
  using What = NextTick::What;
  while (!stop) {
    if (!summary.take().empty()) return {What::Summary, {}};
    if (held_.empty() && !clock.wait(std::chrono::milliseconds(200))) {
      if (ticking_ && clock.matched() == 0) {
        if (!summary.take().empty()) return {What::Summary, {}};
        spdlog::error("robot {}: the world left domain {} without a summary (its clock writer is gone); stopping", id, domain);
        return {What::WorldLeft, {}};
      }
      continue;
    }
    ticking_ = true;
    auto ticks = clock.take();
    if (!held_.empty()) ticks.insert(ticks.begin(), std::make_move_iterator(held_.begin()), std::make_move_iterator(held_.end()));
    held_.clear();
    if (ticks.empty()) continue;
    const std::uint64_t k = ticks.back().tick();
    if (last_tick_ && k > *last_tick_ + 1) skipped_ += k - *last_tick_ - 1;
    last_tick_ = k;
    return {What::Tick, ticks.back()};
  }
  return {What::Stopped, {}};
}

std::optional<binn::msg::RobotPose> RobotTopics::latest_pose(const std::string& id) {
  for (auto& t : clock.take()) held_.push_back(std::move(t));
  if (held_.empty()) return std::nullopt;
  for (const auto& q : held_.back().poses())
    if (q.robot_id() == id) return q;
  return std::nullopt;
}

void RobotTopics::take_footprints(const std::string& id, std::map<std::string, binn::lattice::Polygon>& footprints) {
  if (!peers) return;
  for (const auto& st : peers->take()) {
    if (st.robot_id() == id) continue;
    if (auto fp = binn::dds::to_obstacle(st.footprint()); fp && std::holds_alternative<binn::lattice::Polygon>(*fp))
      footprints[st.robot_id()] = std::get<binn::lattice::Polygon>(*fp);
    else
      spdlog::warn("robot {}: dropped a malformed footprint of {}", id, st.robot_id());
  }
}

std::vector<binn::lattice::Obstacle> static_obstacles(const binn::msg::WorldMap& map, const std::string& id) {
  std::vector<binn::lattice::Obstacle> out;
  for (const auto& s : map.static_obstacles()) {
    if (auto o = binn::dds::to_obstacle(s)) out.push_back(*o);
    else spdlog::warn("robot {}: dropped a malformed static obstacle", id);
  }
  return out;
}

}  // namespace binn::robot
