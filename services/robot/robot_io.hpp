#pragma once
/// What every binn-robot kind (mobile robots and arms) shares over DDS: its topics on one
/// participant (docs/topics.md), the wait for the map, the wait for a tick's inputs, and peers'
/// footprints.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "binn/dds/participant.hpp"
#include "binn/lattice/cspace.hpp"

namespace binn::robot {

/// The readers and writers of one robot, on one participant from the profile (empty: the default).
struct RobotTopics {
  /// peer_states: which peers' states (their footprints) to read (binn::dds::robot_id_in; an
  /// empty filter: all; nullopt: none, no reader — a coordinating robot among coordinating
  /// robots only, which would otherwise be heartbeated by every peer's state writer). Poses come
  /// with each tick (ClockTick::poses).
  /// intent_heartbeat: a coordinating robot's intent writer's heartbeat period
  /// (binn::dds::intent_heartbeat_for); nullopt: the robot does not coordinate, and has neither
  /// an intent writer nor an intent-set reader (the world counts them to know its team matched).
  /// lease: the participant lease at least (binn::dds::lease_for the run's robots; 0: the profile's).
  RobotTopics(int domain, const std::string& profile, const std::optional<binn::dds::Filter>& peer_states = binn::dds::Filter{},
              std::optional<std::chrono::milliseconds> intent_heartbeat = std::nullopt, double lease = 0.0);
  binn::dds::Participant participant;
  binn::dds::Reader<binn::msg::WorldMap> map;
  binn::dds::Reader<binn::msg::Target> targets;
  binn::dds::Reader<binn::msg::Obstacle> obstacles;
  binn::dds::Reader<binn::msg::ClockTick> clock;
  std::unique_ptr<binn::dds::Reader<binn::msg::RobotState>> peers;
  binn::dds::Reader<binn::msg::RunSummary> summary;
  binn::dds::Writer<binn::msg::Command> command;
  binn::dds::Writer<binn::msg::RobotState> state;
  binn::dds::Writer<binn::msg::LandscapeSlice> landscape;
  /// The world's relay of each tick's intents (binn/world/intents): a coordinating robot does not
  /// read its peers' binn/robot/intent (k² deliveries a tick), the world sends one set.
  std::unique_ptr<binn::dds::Reader<binn::msg::IntentSet>> intent_sets;
  std::unique_ptr<binn::dds::Writer<binn::msg::Intent>> intent;

  /// The map (transient-local: there even if the world started first); nullopt if a stop
  /// was requested first. Binds the world topics to the map's participant (bind_world).
  /// With expect_run(), only the map of that run is taken (others logged once per writer, for `id`).
  std::optional<binn::msg::WorldMap> wait_for_map(const std::atomic<bool>& stop, const std::string& id);
  /// Lockstep: polls `complete` (which takes what has arrived and says whether every input of
  /// the tick is in), woken by each moving obstacle, for up to `patience`; logs one line for robot `id` if
  /// the tick stayed incomplete. @returns whether it completed.
  bool wait_for_tick(const std::function<bool()>& complete, const std::atomic<bool>& stop, const std::string& id,
                     std::uint64_t tick, std::chrono::milliseconds patience = std::chrono::milliseconds(2000));
  /// The head of every robot kind's service loop: waits for the next clock tick. Ends on the
  /// world's summary, on a stop request, or when the world left mid-run without one (its clock
  /// writer unmatched: it exited, or its lease expired after a kill; logged for robot `id`).
  /// The robot's hello is written once, before: binn/robot/state is transient-local, so a
  /// world's state reader that matches later still gets it (it was said again every 200 ms).
  struct NextTick {
    enum class What { Tick, Summary, WorldLeft, Stopped } what{What::Stopped};
    binn::msg::ClockTick tick;  ///< What::Tick: the newest tick (older unread ones are skipped)
  };
  NextTick next_tick(const std::atomic<bool>& stop, const std::string& id, int domain);
  /// Robot `id`'s pose in the newest tick that has arrived (none yet: nullopt); the ticks stay
  /// for next_tick.
  std::optional<binn::msg::RobotPose> latest_pose(const std::string& id);
  /// Ticks the world published that next_tick skipped (a newer one was in: the robot had fallen
  /// behind a real-time world and answers the newest).
  std::uint64_t skipped_ticks() const { return skipped_; }
  /// From now on the world topics (map, targets, obstacles, clock, intent sets, summary) are taken
  /// from participant `world` only.
  void bind_world(const binn::dds::ParticipantKey& world);
  /// One warning per writer whose world-topic samples were ignored (called each tick).
  void log_strangers(const std::string& id);
  std::optional<binn::dds::ParticipantKey> world_;
  /// Peers' footprints from their states (not robot `id`'s own); a malformed one is dropped
  /// with one log line.
  void take_footprints(const std::string& id, std::map<std::string, binn::lattice::Polygon>& footprints);

 private:
  bool ticking_{false};  // a tick has come (next_tick: from then on, no clock writer is the world gone)
  std::optional<std::uint64_t> last_tick_;
  std::vector<binn::msg::ClockTick> held_;  // taken by latest_pose, not yet by next_tick
  std::uint64_t skipped_{0};
};

/// binn-robot --run-id: the robot takes only the world whose map carries this run id.
void expect_run(std::uint64_t run_id);

/// The map's static obstacles; a malformed one is dropped with one log line for robot `id`.
std::vector<binn::lattice::Obstacle> static_obstacles(const binn::msg::WorldMap& map, const std::string& id);

}  // namespace binn::robot
