#pragma once
// What a participant that is not part of a run writes to steer it (tests of issue 16:
// Robustness.AStrangerOnTheDomainCannotSteerTheRun, Security.ASecureRun…).
#include <chrono>
#include <cstdint>
#include <thread>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"

namespace binn_test {

/// A command for robot r1 at `tick` towards (1.5, 2.0): r2's start in swap.yaml.
inline binn::msg::Command steer_command(std::uint64_t tick) {
  binn::msg::Command steer;
  steer.robot_id("r1");
  steer.tick(tick);
  steer.next().x(1.5);
  steer.next().y(2.0);
  return steer;
}

/// For 1.5 s: on every writer of `commands`, steer_command for the tick after the latest on
/// `clock`, every 2 ms; on `states`, a hello as r1 every 10 ms (sent again and again, so that
/// they reach readers during the whole window). Returns the latest tick seen.
template <class... Commands>
std::uint64_t steer_r1(binn::dds::Reader<binn::msg::ClockTick>& clock, binn::dds::Writer<binn::msg::RobotState>& states,
                       Commands&... commands) {
  binn::msg::RobotState hello;
  hello.robot_id("r1");
  hello.footprint(binn::dds::to_wire(binn::lattice::rectangle(-0.1, -0.1, 0.1, 0.1)));
  std::uint64_t latest = 0;
  for (int i = 0; i < 750; ++i) {
    for (const auto& t : clock.take()) latest = t.tick();
    const binn::msg::Command steer = steer_command(latest + 1);
    (commands.write(steer), ...);
    if (i % 5 == 0) states.write(hello);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return latest;
}

}  // namespace binn_test
