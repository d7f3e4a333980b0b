#include "robot_io.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <variant>

#include "binn/dds/convert.hpp"

namespace binn::robot {

using namespace std::chrono_literals;

RobotTopics::RobotTopics(int domain, const std::string& profile, const binn::dds::Filter& peer_filter,
                         std::chrono::milliseconds intent_heartbeat, double lease)
    : participant(domain, profile.empty() ? binn::dds::default_profile_file() : profile, "", lease),
      map(participant, "binn/world/map"),
      targets(participant, "binn/world/targets"),
      obstacles(participant, "binn/world/obstacles"),
      clock(participant, "binn/clock"),
      poses(participant, "binn/world/robot_pose", false, peer_filter),
      peers(participant, "binn/robot/state", false, peer_filter),
      summary(participant, "binn/world/summary"),
      command(participant, "binn/robot/command"),
      state(participant, "binn/robot/state"),
      landscape(participant, "binn/robot/landscape"),
      intents(participant, "binn/robot/intent"),
      intent(participant, "binn/robot/intent", intent_heartbeat) {
  // With DDS Security, a peer's state or intent only from that peer's own partition: an
  // authenticated robot cannot pose as another (binn/dds/security.hpp).
  peers.require_robot_writer([](const binn::msg::RobotState& s) { return s.robot_id(); });
  intents.require_robot_writer([](const binn::msg::Intent& x) { return x.robot_id(); });
}

std::chrono::milliseconds intent_heartbeat_for(std::size_t team) {
  return std::chrono::milliseconds(std::clamp<long>(15 * static_cast<long>(team), 50, 1000));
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
  poses.accept_only(world);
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
  note(poses);
  note(summary);
  auto impostor = [&](auto& reader) {
    for (const auto& w : reader.take_rejected())
      spdlog::warn("robot {}: ignoring {} from writer {}: it wrote as a robot whose partition it is not in (DDS Security)", id,
                   reader.spec().name, binn::dds::to_string(w));
  };
  impostor(peers);
  impostor(intents);
}

bool RobotTopics::wait_for_tick(const std::function<bool()>& complete, const std::atomic<bool>& stop,
                                const std::string& id, std::uint64_t tick, std::chrono::milliseconds patience) {
  log_strangers(id);
  // Blocking on the pose reader (woken by the next pose), not polling: this is the tick's latency.
  const auto deadline = std::chrono::steady_clock::now() + patience;
  bool done = complete();
  while (!done && std::chrono::steady_clock::now() < deadline && !stop) {
    poses.wait(2ms);
    done = complete();
  }
  if (!done) spdlog::warn("robot {}: tick {}: not every pose or moving obstacle arrived; planning with the latest", id, tick);
  return done;
}

RobotTopics::NextTick RobotTopics::next_tick(const std::atomic<bool>& stop, const std::string& id, int domain) {
  using What = NextTick::What;
  while (!stop) {
    if (!summary.take().empty()) return {What::Summary, {}};
    if (!clock.wait(std::chrono::milliseconds(200))) {
      if (ticking_ && clock.matched() == 0) {
        if (!summary.take().empty()) return {What::Summary, {}};
        spdlog::error("robot {}: the world left domain {} without a summary (its clock writer is gone); stopping", id, domain);
        return {What::WorldLeft, {}};
      }
      continue;
    }
    ticking_ = true;
    const auto ticks = clock.take();
    if (ticks.empty()) continue;
    const std::uint64_t k = ticks.back().tick();
    if (last_tick_ && k > *last_tick_ + 1) skipped_ += k - *last_tick_ - 1;
    last_tick_ = k;
    return {What::Tick, ticks.back()};
  }
  return {What::Stopped, {}};
}

void RobotTopics::take_footprints(const std::string& id, std::map<std::string, binn::lattice::Polygon>& footprints) {
  for (const auto& st : peers.take()) {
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
