#include "binn/dds/topics.hpp"

#include <array>

#include "binn/dds/error.hpp"

namespace binn::dds {
namespace {

using R = Reliability;
using D = Durability;

// Intents: keep-last 1 lost a robot's intent of a tick now and then (replaced by the next one
// before a slow reader took it: the robots' decisions diverged). A reader 100 ticks behind is
// gone; a bounded history keeps a writer from blocking on it until its lease expires.
constexpr int kIntentDepth = 100;
constexpr int kIntentSetDepth = 8;

// The table of ARCHITECTURE.md. No writer asserts a liveliness of its own: a killed robot is
// noticed when its participant's lease expires (binn::dds::lease_for), which unmatches its state
// writer at the world's reader (LivelinessQueue) — as fast as the 4 s state lease of sessions
// 9–22 did, whose automatic assertions went from every participant to every participant each
// second (k² messages; in bursts, as the processes start together: late ticks at k = 32 in real
// time, docs/performance.md).
constexpr std::array<TopicSpec, 12> kTopics{{
    {"binn/world/map", "binn::msg::WorldMap", R::Reliable, D::TransientLocal, 1, false, 0, 0, "world", "all"},
    {"binn/world/obstacles", "binn::msg::Obstacle", R::Reliable, D::Volatile, 1, true, 0, 0, "world", "robots"},
    {"binn/world/targets", "binn::msg::Target", R::Reliable, D::TransientLocal, 1, true, 0, 0, "world", "robots"},
    {"binn/clock", "binn::msg::ClockTick", R::Reliable, D::Volatile, 1, false, 0, 0, "world", "all"},  // with every pose
    {"binn/world/robot_pose", "binn::msg::RobotPose", R::Reliable, D::Volatile, 1, true, 0, 0, "world", "tools"},
    {"binn/robot/command", "binn::msg::Command", R::Reliable, D::Volatile, 1, true, 1000, 0, "robot", "world"},
    {"binn/robot/state", "binn::msg::RobotState", R::Reliable, D::TransientLocal, 1, true, 0, 0, "robot", "world, peers, tools", 250},
    {"binn/world/collisions", "binn::msg::CollisionEvent", R::Reliable, D::TransientLocal, 0, false, 0, 0, "world", "all"},
    {"binn/world/summary", "binn::msg::RunSummary", R::Reliable, D::TransientLocal, 1, false, 0, 0, "world",
     "launcher, tools"},
    {"binn/robot/landscape", "binn::msg::LandscapeSlice", R::BestEffort, D::Volatile, 1, true, 0, 0, "robot",
     "viewers"},
    {"binn/robot/intent", "binn::msg::Intent", R::Reliable, D::Volatile, kIntentDepth, true, 0, 0, "robot", "world, tools"},
    // The world's relay of each tick's intents: a robot at rest takes the set of its tick, one in
    // transit drains them; 8 deep, so a set is not replaced before a slow robot takes it.
    {"binn/world/intents", "binn::msg::IntentSet", R::Reliable, D::Volatile, kIntentSetDepth, false, 0, 0, "world", "robots"},
}};

}  // namespace

std::span<const TopicSpec> topics() { return kTopics; }

const TopicSpec& topic(std::string_view name) {
  std::string all;
  for (const auto& t : kTopics) {
    if (name == t.name) return t;
    all += all.empty() ? "" : ", ";
    all += t.name;
  }
  throw DdsError("topic '" + std::string(name) + "': unknown; binn's topics are " + all);
}

}  // namespace binn::dds
