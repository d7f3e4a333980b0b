#pragma once
/// binn's topics and their QoS, defined once (ARCHITECTURE.md "Processes and topics",
/// docs/topics.md). Writers and readers take their QoS from this table.

#include <span>
#include <string>
#include <string_view>

namespace binn::dds {

enum class Reliability { Reliable, BestEffort };
enum class Durability { Volatile, TransientLocal };

struct TopicSpec {
  const char* name;      ///< DDS topic name, e.g. "binn/robot/state"
  const char* type;      ///< IDL type, e.g. "binn::msg::RobotState"
  Reliability reliability;
  Durability durability;
  int depth;             ///< keep-last depth; 0 = keep all
  bool keyed;
  int deadline_ms;       ///< 0 = none
  int liveliness_lease_ms;  ///< 0 = automatic default
  const char* from;      ///< publisher
  const char* to;        ///< subscribers
  int heartbeat_ms = 0;  ///< reliable writers' heartbeat period while a sample is unacknowledged; 0 = 50 ms
};

/// Every binn topic.
std::span<const TopicSpec> topics();
/// @throws DdsError listing the known topics when the name is unknown.
const TopicSpec& topic(std::string_view name);

}  // namespace binn::dds
