#include "msg_json.hpp"

#include "binn/dds/participant.hpp"

namespace binn::tools {

using nlohmann::json;
namespace m = binn::msg;

json j(const m::Vec2& v) { return {{"x", v.x()}, {"y", v.y()}}; }
json j(const m::Pose2D& p) { return {{"x", p.x()}, {"y", p.y()}, {"theta", p.theta()}}; }
json j(const m::Shape2& s) {
  json out{{"kind", s.kind() == m::SHAPE_CIRCLE ? "circle" : "polygon"}};
  if (s.kind() == m::SHAPE_CIRCLE) {
    out["center"] = j(s.center());
    out["radius"] = s.radius();
  } else {
    json v = json::array();
    for (const auto& q : s.vertices()) v.push_back(j(q));
    out["vertices"] = v;
  }
  return out;
}
const char* status(m::RobotStatus s) {
  switch (s) {
    case m::ROBOT_IDLE: return "idle";
    case m::ROBOT_MOVING: return "moving";
    case m::ROBOT_REACHED: return "reached";
    case m::ROBOT_STUCK: return "stuck";
    case m::ROBOT_FAILED: return "failed";
  }
  return "?";
}
json j(const m::WorldMap& x) {
  json obs = json::array();
  for (const auto& s : x.static_obstacles()) obs.push_back(j(s));
  return {{"scenario", x.scenario()}, {"run_id", binn::dds::run_id_text(x.run_id())}, {"width", x.width()}, {"height", x.height()}, {"resolution", x.resolution()},
          {"static_obstacles", obs}};
}
json j(const m::Obstacle& x) {
  return {{"id", x.id()}, {"tick", x.tick()}, {"shape", j(x.shape())}, {"velocity", j(x.velocity())}, {"present", x.present()}};
}
json j(const m::Target& x) { return {{"id", x.id()}, {"tick", x.tick()}, {"pose", j(x.pose())}, {"present", x.present()}}; }
json j(const m::ClockTick& x) { return {{"tick", x.tick()}, {"time", x.time()}, {"dt", x.dt()}}; }
json j(const m::RobotPose& x) {
  return {{"robot_id", x.robot_id()}, {"tick", x.tick()}, {"pose", j(x.pose())}, {"joints", x.joints()}};
}
json j(const m::Command& x) {
  return {{"robot_id", x.robot_id()}, {"tick", x.tick()}, {"next", j(x.next())}, {"joint_torques", x.joint_torques()}};
}
json j(const m::RobotState& x) {
  return {{"robot_id", x.robot_id()}, {"tick", x.tick()},        {"kind", x.kind()},         {"pose", j(x.pose())},
          {"next", j(x.next())},      {"footprint", j(x.footprint())}, {"status", status(x.status())}};
}
json j(const m::CollisionEvent& x) {
  return {{"tick", x.tick()}, {"time", x.time()}, {"robot_id", x.robot_id()}, {"other_id", x.other_id()},
          {"point", j(x.point())}};
}
json j(const m::RunSummary& x) {
  return {{"scenario", x.scenario()}, {"ticks", x.ticks()},     {"time", x.time()},    {"reached", x.reached()},
          {"collisions", x.collisions()}, {"success", x.success()}, {"deviations", x.deviations()}, {"detail", x.detail()}};
}
json j(const m::LandscapeSlice& x) {
  return {{"robot_id", x.robot_id()}, {"tick", x.tick()},       {"width", x.width()},
          {"height", x.height()},     {"heading", x.heading()}, {"activity", x.activity()}};
}
json j(const m::Intent& x) {
  json c = json::array();
  for (const auto& v : x.candidates()) c.push_back(j(v));
  return {{"robot_id", x.robot_id()}, {"tick", x.tick()}, {"at_rest", x.at_rest()}, {"at", j(x.at())},
          {"to", j(x.to())},          {"candidates", c},  {"pocket", x.pocket()},
          {"goal", x.has_goal() ? j(x.goal()) : json(nullptr)}, {"priority", x.priority()}};
}
json j(const m::IntentSet& x) {
  json in = json::array();
  for (const auto& i : x.intents()) in.push_back(j(i));
  return {{"tick", x.tick()}, {"complete", x.complete()}, {"intents", in}};
}

}  // namespace binn::tools
