#pragma once
/// binn's DDS messages as JSON, field for field (binn echo prints them, binn view serves them).

#include <nlohmann/json.hpp>

#include "binn/dds/types.hpp"

namespace binn::tools {

const char* status(binn::msg::RobotStatus s);  ///< idle, moving, reached, stuck, failed
nlohmann::json j(const binn::msg::Vec2& v);
nlohmann::json j(const binn::msg::Pose2D& p);
nlohmann::json j(const binn::msg::Shape2& s);  ///< {kind: circle, center, radius} or {kind: polygon, vertices}
nlohmann::json j(const binn::msg::WorldMap& x);
nlohmann::json j(const binn::msg::Obstacle& x);
nlohmann::json j(const binn::msg::Target& x);
nlohmann::json j(const binn::msg::ClockTick& x);
nlohmann::json j(const binn::msg::RobotPose& x);
nlohmann::json j(const binn::msg::Command& x);
nlohmann::json j(const binn::msg::RobotState& x);
nlohmann::json j(const binn::msg::CollisionEvent& x);
nlohmann::json j(const binn::msg::RunSummary& x);
nlohmann::json j(const binn::msg::LandscapeSlice& x);
nlohmann::json j(const binn::msg::Intent& x);
nlohmann::json j(const binn::msg::IntentSet& x);

}  // namespace binn::tools
