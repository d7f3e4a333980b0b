#include "binn/scenario/scenario.hpp"
#include "scenario_files.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <variant>
#include <cstdio>
#include <iterator>
#include <random>
#include <vector>

namespace binn::scenario {
namespace {

using test_files::error_of;
using test_files::write;

const std::string kHead = "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: g, at: [1, 1]}\n";

TEST(Scenario, LoadsTheShippedSwap) {
  const Scenario s = load_scenario(std::string(BINN_SCENARIOS) + "/swap.yaml");
  EXPECT_EQ(s.name, "swap");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robot("r2").target, "west");
  EXPECT_EQ(s.target("east").at.x, 5.0);
  EXPECT_DOUBLE_EQ(s.resolution, 0.25);
}

TEST(Scenario, IntegrationStepDefaultsToAHundredthAndIsChecked) {
  const std::string robot = "robots:\n  - {id: r1, start: [1, 1], target: g}\n";
  EXPECT_EQ(load_scenario(write("st1.yaml", kHead + robot)).step, 0.01);
  EXPECT_EQ(load_scenario(write("st2.yaml", kHead + "time: {dt: 0.05, step: 0.05}\n" + robot)).step, 0.05);
  const std::string f = write("st3.yaml", kHead + "time: {dt: 0.05, step: 0}\n" + robot);
  EXPECT_NE(error_of(f).find(f + ":5:"), std::string::npos) << error_of(f);
  EXPECT_NE(error_of(f).find("time.step = 0: expected a number in [1e-05, 1]"), std::string::npos) << error_of(f);
}

TEST(Scenario, ErrorsNameFileLineColumnAndWhatWasExpected) {
  std::string f = write("s1.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: nowhere}\n");
  EXPECT_EQ(error_of(f), f + ":6:37: robot 'r1': unknown target 'nowhere'");
  f = write("s2.yaml", kHead + "robots:\n  - {id: g, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":6:10: duplicate id 'g'"), std::string::npos) << error_of(f);
  f = write("s3.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, speed: -2}\n");
  EXPECT_NE(error_of(f).find("robot.speed = -2: expected a number in [0.01, 100]"), std::string::npos) << error_of(f);
  f = write("s4.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, model: {A: 10, mu: x}}\n");
  EXPECT_NE(error_of(f).find("model.mu: expected a number"), std::string::npos) << error_of(f);
  f = write("s5.yaml", "name: [unclosed\n");
  EXPECT_NE(error_of(f).find(f + ":2:1: not valid YAML"), std::string::npos) << error_of(f);
  f = write("s6.yaml", kHead);
  EXPECT_NE(error_of(f).find("missing 'robots'"), std::string::npos) << error_of(f);
  EXPECT_EQ(error_of("/nonexistent.yaml"), "/nonexistent.yaml: no such file");
}

// Moving obstacles and targets: where they are at a time, and precise errors for their keys.
TEST(Scenario, MovingObstaclesAndTargetsFollowTheirPaths) {
  const Scenario s = load_scenario(std::string(BINN_SCENARIOS) + "/moving_obstacle.yaml");
  const auto& o = s.obstacles.at(0);
  ASSERT_TRUE(o.moving());
  EXPECT_DOUBLE_EQ(o.centre().y, 0.8);
  const auto box = std::get<lattice::Polygon>(o.at(2.0));  // 0.5 m/s up: centre (5, 1.8)
  double ymin = 1e9, ymax = -1e9;
  for (const auto& v : box.v) ymin = std::min(ymin, v.y), ymax = std::max(ymax, v.y);
  EXPECT_NEAR(ymin, 1.3, 1e-12);
  EXPECT_NEAR(ymax, 2.3, 1e-12);
  const auto later = std::get<lattice::Polygon>(o.at(17.6 + 2.0));
  EXPECT_NEAR(later.v[0].y, box.v[0].y, 1e-9) << "back and forth over 4.4 m at 0.5 m/s: period 17.6 s";
  const Scenario m = load_scenario(std::string(BINN_SCENARIOS) + "/moving_target.yaml");
  EXPECT_NEAR(m.target("runner").position(5.0).y, 2.5, 1e-12);
  EXPECT_NEAR(m.target("runner").position(100.0).y, 5.0, 1e-12) << "once: stays at the end";

  const std::string robot = "robots:\n  - {id: r1, start: [1, 1], target: g}\n";
  std::string f = write("m1.yaml", kHead + "obstacles:\n  - {id: b, rect: [2, 2, 3, 3], speed: 1}\n" + robot);
  EXPECT_NE(error_of(f).find(f + ":6:"), std::string::npos) << error_of(f);
  EXPECT_NE(error_of(f).find("obstacle 'b'.speed: only with a 'path'"), std::string::npos) << error_of(f);
  f = write("m2.yaml", kHead + "obstacles:\n  - {id: b, rect: [2, 2, 3, 3], path: [[3, 3]], speed: 1, mode: zigzag}\n" + robot);
  EXPECT_NE(error_of(f).find("obstacle 'b'.mode 'zigzag': expected once, loop or back-and-forth"), std::string::npos) << error_of(f);
  f = write("m3.yaml", kHead + "obstacles:\n  - {id: b, circle: [2, 2, 0.5], path: [[3, 3]]}\n" + robot);
  EXPECT_NE(error_of(f).find("missing 'speed'"), std::string::npos) << error_of(f);
  f = write("c1.yaml", kHead + "robots:\n  - {id: r1, start: [1, 1], target: g, turning_radius: 2}\n");
  EXPECT_NE(error_of(f).find(f + ":6:56: robot 'r1': turning_radius is for cars"), std::string::npos) << error_of(f);
  f = write("c2.yaml", kHead + "robots:\n  - {id: r1, kind: tank, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find("robot.kind 'tank': expected point, holonomic, car or arm"), std::string::npos) << error_of(f);
  f = write("c3.yaml", kHead + "robots:\n  - {id: r1, kind: arm, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":6:5: robot: missing 'shoulder'"), std::string::npos) << error_of(f);
  f = write("m4.yaml", kHead + "obstacles:\n  - {id: b, circle: [2, 2, 0.5], path: [3, 3], speed: 1}\n" + robot);
  EXPECT_NE(error_of(f).find("path point [x, y]: expected a list of 2 numbers"), std::string::npos) << error_of(f);
}

// 2,000 mutated copies of the shipped scenarios (characters deleted, inserted, replaced;
// lines duplicated, swapped, dropped; truncation), fixed seed: the loader never crashes and
// never throws anything but a ScenarioError that names the file (and, for content, line and
// column).
const std::string kV1 = kHead +
                        "obstacles:\n"
                        "  - {id: door, rect: [2, 0, 2.5, 1]}\n"
                        "  - {id: v, rect: [4, 2, 4.5, 3], present: false}\n"
                        "  - {id: box, rect: [1, 3, 1.5, 3.5], path: [[2, 3.2]], speed: 1}\n"
                        "robots:\n"
                        "  - {id: r1, start: [0.5, 0.5], target: g}\n"
                        "  - {id: r2, start: [5, 3], target: g}\n";

TEST(Scenario, EventsSuccessCriteriaAndExpectationsAreRead) {
  const std::string f = write("v1.yaml", kV1 +
                                             "events:\n"
                                             "  - {at: 1.5, open: door}\n"
                                             "  - {when: {robot: r1, enters: [3, 0, 6, 4]}, add: v}\n"
                                             "success: {reach: [r1], by: 20, max_collisions: 1}\n"
                                             "expect:\n"
                                             "  - {robot: r1, passes: [1.5, 0, 3, 1]}\n"
                                             "  - {robot: r2, avoids: [0, 0, 1, 1]}\n"
                                             "  - {robot: r1, path_longer_than: 3}\n"
                                             "  - {robot: r1, path_shorter_than: 9}\n"
                                             "  - {robot: r2, reaches: false}\n");
  const Scenario s = load_scenario(f);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(*s.events[0].at, 1.5);
  EXPECT_FALSE(s.events[0].add);  // open = remove
  EXPECT_EQ(s.events[0].obstacles, std::vector<std::string>{"door"});
  EXPECT_EQ(s.events[1].robot, "r1");
  EXPECT_EQ(s.events[1].enters->x0, 3.0);
  EXPECT_TRUE(s.events[1].add);
  EXPECT_EQ(s.events[1].text, "when r1 enters [3, 0, 6, 4]: add v");
  EXPECT_TRUE(s.obstacles[0].switched && s.obstacles[0].present && s.obstacles[0].dynamic());
  EXPECT_TRUE(s.obstacles[1].switched && !s.obstacles[1].present);
  EXPECT_TRUE(s.obstacles[2].dynamic() && !s.obstacles[2].switched);
  EXPECT_EQ(s.success.reach, SuccessCriteria::Reach::Listed);
  EXPECT_EQ(s.success.robots, std::vector<std::string>{"r1"});
  EXPECT_EQ(*s.success.by, 20.0);
  EXPECT_EQ(s.success.max_collisions, 1);
  ASSERT_EQ(s.expect.size(), 5u);
  EXPECT_EQ(s.expect[0].kind, Expectation::Kind::Passes);
  EXPECT_EQ(s.expect[1].text, "r2 never enters [0, 0, 1, 1]");
  EXPECT_EQ(s.expect[3].value, 9.0);
  EXPECT_EQ(s.expect[4].kind, Expectation::Kind::DoesNotReach);
}

TEST(Scenario, BadEventsCriteriaAndExpectationsNameTheirPlace) {
  auto err = [&](const std::string& name, const std::string& tail) { return error_of(write(name, kV1 + tail)); };
  EXPECT_NE(err("e1.yaml", "events:\n  - {at: 1, when: {robot: r1, enters: [0, 0, 1, 1]}, add: v}\n")
                .find("e1.yaml:13:5: event: give 'at' (a time) or 'when'"),
            std::string::npos);
  EXPECT_NE(err("e2.yaml", "events:\n  - {at: 1, add: v, remove: door}\n").find("e2.yaml:13:5: event: expected exactly one of add, remove, open, close"),
            std::string::npos);
  EXPECT_NE(err("e3.yaml", "events:\n  - {at: 1, add: wall}\n").find("e3.yaml:13:18: event.add: unknown obstacle 'wall'"),
            std::string::npos);
  EXPECT_NE(err("e4.yaml", "events:\n  - {at: 1, remove: box}\n").find("obstacle 'box' moves; events switch static obstacles"),
            std::string::npos);
  EXPECT_NE(err("e5.yaml", "events:\n  - {when: {robot: r9, enters: [0, 0, 1, 1]}, add: v}\n")
                .find("event.when.robot: unknown robot 'r9'; robots: r1, r2"),
            std::string::npos);
  EXPECT_NE(err("e6.yaml", "events:\n  - {when: {robot: r1, enters: [2, 0, 1, 1]}, add: v}\n")
                .find("event.when.enters: expected x0 < x1 and y0 < y1"),
            std::string::npos);
  EXPECT_NE(err("e7.yaml", "success: {reach: most}\n").find("e7.yaml:12:18: success.reach 'most': expected all, none or a list of robot ids"),
            std::string::npos);
  EXPECT_NE(err("e8.yaml", "expect:\n  - {robot: r1, passes: [0, 0, 1, 1], avoids: [2, 2, 3, 3]}\n")
                .find("expect: expected exactly one of passes, avoids, ends_in, path_longer_than, path_shorter_than, reaches"),
            std::string::npos);
  EXPECT_NE(err("e9.yaml", "expect:\n  - {robot: r1, reaches: maybe}\n").find("expect.reaches = maybe: expected true or false"),
            std::string::npos);
  EXPECT_NE(error_of(write("e11.yaml", kHead + "obstacles:\n  - {id: wall, rect: [0, 0, 2, 2]}\nrobots:\n  - {id: r1, start: [1, 2.1], target: g, radius: 0.25}\n"))
                .find("e11.yaml:8:21: robot 'r1': starts inside obstacle 'wall' (its footprint at the start overlaps it)"),
            std::string::npos);
  EXPECT_EQ(error_of(write("e12.yaml", kHead + "obstacles:\n  - {id: wall, rect: [0, 1.5, 2, 2]}\nrobots:\n  - {id: r1, start: [1, 2.3], target: g, radius: 0.25}\n")),
            "accepted");  // 0.3 m from the wall, radius 0.25
  EXPECT_NE(err("e10.yaml", "expect:\n  - {robot: r1, crosses: [0, 0, 1, 1]}\n").find("expect: unknown key 'crosses'; allowed:"),
            std::string::npos);
}

// The verdict on a run: every success criterion and expectation, each with what was measured.
TEST(Judge, ChecksCriteriaAndExpectationsAgainstTheRun) {
  Scenario s = load_scenario(write("j1.yaml", kV1 +
                                                  "success: {by: 10}\n"
                                                  "expect:\n"
                                                  "  - {robot: r1, passes: [1.5, 0, 3, 1]}\n"
                                                  "  - {robot: r1, avoids: [0, 3, 1, 4]}\n"
                                                  "  - {robot: r1, path_longer_than: 2.5}\n"
                                                  "  - {robot: r2, path_shorter_than: 0.5}\n"));
  RunRecord run;
  run.trajectories = {{{0, 0.5, 0.5, 0}, {1, 1.5, 0.5, 0}, {2, 2.5, 0.5, 0}, {3, 3.5, 0.5, 0}},  // 3 m through [1.5, 3]
                      {{0, 5, 3, 0}, {1, 5, 3, 0}}};
  run.reached_at = {3.0, 8.0};
  Verdict v = judge(s, run);
  ASSERT_EQ(v.checks.size(), 7u);  // 2 robots reach, collisions, 4 expectations
  EXPECT_TRUE(v.success);
  EXPECT_EQ(v.checks[0].what, "r1 reaches its target by 10 s");
  EXPECT_EQ(v.checks[0].detail, "reached at 3.00 s");
  EXPECT_EQ(v.checks[5].detail, "path 3.00 m");
  run.reached_at[1] = 12.0;  // too late
  v = judge(s, run);
  EXPECT_FALSE(v.success);
  EXPECT_FALSE(v.checks[1].held());
  run.reached_at[1] = 8.0;
  run.collisions = 1;  // default: none allowed
  EXPECT_FALSE(judge(s, run).success);
  run.collisions = 0;
  run.trajectories[0][2] = {2, 0.5, 3.5, 0};  // through the avoided region, not the passed one
  v = judge(s, run);
  EXPECT_FALSE(v.checks[4].held());
  EXPECT_EQ(v.checks[4].detail, "it did enter");
  s.success.reach = SuccessCriteria::Reach::None;
  s.expect.clear();
  run.reached_at = {-1.0, -1.0};
  v = judge(s, run);
  EXPECT_TRUE(v.success);  // a stall scenario: nobody has to arrive
  EXPECT_EQ(v.checks.size(), 1u);
}

// `deviation:` (docs/scenario-format.md): binn's measured claim must hold and the thesis' must
// not; the check is then a deviation, not a pass. Once the thesis' claim holds the check fails,
// so a file (and docs/reproduction.md) cannot go on calling a reproduced claim a deviation.
TEST(Judge, ADeviationIsReportedAsOneAndFailsOnceTheThesisHolds) {
  const Scenario s = load_scenario(write("dev1.yaml", kV1 +
                                                          "success: {reach: none}\n"
                                                          "expect:\n"
                                                          "  - robot: r1\n"
                                                          "    reaches: false\n"
                                                          "    deviation:\n"
                                                          "      thesis: {reaches: true}\n"
                                                          "      why: the body turns a tick later than the engine's robot\n"
                                                          "  - {robot: r1, ends_in: [3, 0, 4, 1]}\n"
                                                          "  - robot: r1\n"
                                                          "    passes: [1.5, 0, 3, 1]\n"
                                                          "    deviation: {thesis: {ends_in: [0, 3, 1, 4]}, why: 'it stops elsewhere on the rebuilt route'}\n"));
  ASSERT_EQ(s.expect.size(), 3u);
  ASSERT_TRUE(s.expect[0].thesis);
  EXPECT_EQ(s.expect[0].thesis->text, "r1 reaches its target");
  EXPECT_EQ(s.expect[0].thesis->robot, "r1");
  EXPECT_FALSE(s.expect[1].thesis);
  RunRecord run;
  run.trajectories = {{{0, 0.5, 0.5, 0}, {1, 2.5, 0.5, 0}, {2, 3.5, 0.5, 0}}, {{0, 5, 3, 0}}};
  run.reached_at = {-1.0, -1.0};
  Verdict v = judge(s, run);
  ASSERT_EQ(v.checks.size(), 4u);  // collisions, 3 expectations
  EXPECT_TRUE(v.success);
  EXPECT_EQ(v.deviations, 2u);
  EXPECT_EQ(v.checks[1].status, Check::Status::Deviation);
  EXPECT_STREQ(v.checks[1].status_name(), "deviation");
  EXPECT_EQ(v.checks[1].thesis, "r1 reaches its target");
  EXPECT_EQ(v.checks[1].why, "the body turns a tick later than the engine's robot");
  EXPECT_EQ(v.checks[1].detail, "never reached; the thesis: r1 reaches its target (never reached)");
  EXPECT_EQ(v.checks[2].status, Check::Status::Passed);
  EXPECT_EQ(v.checks[2].detail, "it ended at (3.50, 0.50)");
  EXPECT_EQ(v.checks[3].status, Check::Status::Deviation);
  // binn's own claim no longer holds: a failure, not a deviation.
  run.reached_at[0] = 2.0;
  v = judge(s, run);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(v.deviations, 1u);
  EXPECT_EQ(v.checks[1].status, Check::Status::Failed);
  // binn's claim holds and so does the thesis': reproduced now, so the deviation is out of date.
  run.reached_at[0] = -1.0;
  run.trajectories[0].push_back({3, 0.5, 3.5, 0});
  v = judge(s, run);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(v.checks[3].status, Check::Status::Failed);
  EXPECT_NE(v.checks[3].detail.find("it did; but the thesis' claim 'r1 ends the run inside [0, 3, 1, 4]' holds now (it ended at "
                                    "(0.50, 3.50)): drop the deviation and update docs/reproduction.md"),
            std::string::npos)
      << v.checks[3].detail;
}

TEST(Scenario, BadDeviationsNameTheirPlace) {
  // The entry `tail` under expect: in file NAME is refused with `want` in the message.
  auto expect_error = [&](const std::string& name, const std::string& tail, const std::string& want) {
    const std::string e = error_of(write(name, kV1 + "expect:\n" + tail));
    EXPECT_NE(e.find(want), std::string::npos) << name << ": " << e;
  };
  expect_error("d1.yaml", "  - {robot: r1, reaches: false, deviation: {why: 'the body turns a tick later'}}\n",
               "d1.yaml:13:44: expect.deviation: missing 'thesis'");
  expect_error("d2.yaml", "  - {robot: r1, reaches: false, deviation: {thesis: {robot: r2, reaches: true}, why: 'the body turns'}}\n",
               "d2.yaml:13:54: expect.deviation.thesis: unknown key 'robot'; allowed: avoids,");
  expect_error("d3.yaml", "  - {robot: r1, reaches: false, deviation: {thesis: {}, why: 'the body turns a tick later'}}\n",
               "expect.deviation.thesis: expected exactly one of passes, avoids, ends_in");
  expect_error("d4.yaml", "  - {robot: r1, reaches: false, deviation: {thesis: {reaches: true}, why: later}}\n",
               "expect.deviation.why: expected a sentence saying why binn differs from the thesis");
  expect_error("d5.yaml", "  - {robot: r1, reaches: false, deviation: {thesis: {reaches: yes}, why: 'the body turns a tick later'}}\n",
               "expect.deviation.thesis.reaches = yes: expected true or false");
  expect_error("d6.yaml", "  - {robot: r1, ends_in: [3, 0, 1, 1]}\n",
               "expect.ends_in: expected x0 < x1 and y0 < y1");
}

TEST(Scenario, SeveralTargetsCatchModesAndVanishingTargets) {
  const std::string head = "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n"
                           "  - {id: a, at: [1, 1]}\n  - {id: b, at: [5, 3], vanish: caught}\n  - {id: c, at: [3, 3]}\n";
  const Scenario s = load_scenario(write("mt1.yaml", head +
                                                         "robots:\n"
                                                         "  - {id: r1, start: [2, 2], targets: [a, b], catch: closest}\n"
                                                         "  - {id: r2, start: [4, 1], targets: [c, a], catch: all}\n"
                                                         "expect:\n  - {robot: r1, catches_first: b}\n  - {robot: r2, catches: c}\n"));
  EXPECT_EQ(s.robot("r1").targets, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(s.robot("r1").target, "a");
  EXPECT_EQ(s.robot("r2").catch_mode, ScenarioRobot::Catch::All);
  EXPECT_TRUE(s.target("b").vanish_when_caught && s.target("b").dynamic());
  EXPECT_TRUE(s.target("c").vanish_when_caught);  // a catch-all robot's targets are collected
  EXPECT_TRUE(s.target("a").vanish_when_caught);
  RunRecord run;
  run.trajectories = {{{0, 2, 2, 0}}, {{0, 4, 1, 0}}};
  run.reached_at = {1.0, 2.0};
  run.caught = {{"b"}, {"c", "a"}};
  const Verdict v = judge(s, run);
  EXPECT_TRUE(v.success);
  EXPECT_EQ(v.checks[3].what, "r1 catches first b");
  EXPECT_EQ(v.checks[4].detail, "caught c, a");
  run.caught[0] = {"a"};
  EXPECT_FALSE(judge(s, run).success);
  auto err = [&](const std::string& name, const std::string& robots) { return error_of(write(name, head + robots)); };
  EXPECT_NE(err("mt2.yaml", "robots:\n  - {id: r1, start: [2, 2], target: a, targets: [a]}\n").find("give target (one id) or targets (a list), not both"),
            std::string::npos);
  EXPECT_NE(err("mt3.yaml", "robots:\n  - {id: r1, start: [2, 2], targets: [a, a]}\n").find("target 'a' listed twice"), std::string::npos);
  EXPECT_NE(err("mt4.yaml", "robots:\n  - {id: r1, start: [2, 2], target: a, catch: all}\n").find("catch is for a robot with several targets"),
            std::string::npos);
  EXPECT_NE(err("mt5.yaml", "robots:\n  - {id: r1, start: [2, 2], targets: [a, b], catch: most}\n").find("robot.catch 'most': expected closest or all"),
            std::string::npos);
  EXPECT_NE(err("mt6.yaml", "robots:\n  - {id: r1, start: [2, 2], targets: [a]}\nexpect:\n  - {robot: r1, catches: c}\n")
                .find("expect.catches: 'c' is not one of r1's targets"),
            std::string::npos);
  EXPECT_NE(error_of(write("mt7.yaml", "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: a, at: [1, 1], vanish: later}\n"
                                       "robots:\n  - {id: r1, start: [2, 2], target: a}\n"))
                .find("target.vanish 'later': expected caught"),
            std::string::npos);
}

TEST(Scenario, BasePointResolutionAndPrimitiveChecks) {
  const std::string head = "name: t\nworld: {width: 20, height: 10, resolution: 0.5}\ntargets:\n  - {id: g, at: [15, 5, 0]}\n";
  const Scenario s = load_scenario(write("bp1.yaml", head +
                                                         "robots:\n  - {id: car, kind: car, footprint: [3, 1.2], base: [-1, 0], resolution: 1,"
                                                         " turning_radius: 5, start: [3, 5, 0], target: g}\n"
                                                         "expect:\n  - {robot: car, primitives_only: true}\n"));
  const auto& car = s.robot("car");
  EXPECT_EQ(car.kind, RobotKind::Car);
  EXPECT_STREQ(kind_name(car.kind), "car");
  EXPECT_DOUBLE_EQ(car.model.A, binn::lattice::kHeadingLatticeA) << "every robot with a heading: binn plan's default too (Cli)";
  const auto fp = footprint(car);  // the rear axle 1 m from the centre: the body from −0.5 to 2.5 along x
  double x0 = 1e9, x1 = -1e9;
  for (const auto& v : fp.v) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
  EXPECT_DOUBLE_EQ(x0, -0.5);
  EXPECT_DOUBLE_EQ(x1, 2.5);
  EXPECT_DOUBLE_EQ(reach(car), std::hypot(2.5, 0.6));
  EXPECT_DOUBLE_EQ(car.cell_size(s.resolution), 1.0);
  EXPECT_DOUBLE_EQ(s.robots[0].cell_size(0.5), 1.0);
  RunRecord run;
  run.reached_at = {1.0};
  // Straight ahead along +x, then a turn of radius 5 (ds = 0.5 along the heading at the step's
  // start, dθ = 0.1: the world's Box2D step moves a body so).
  run.trajectories = {{{0, 3, 5, 0}, {1, 3.5, 5, 0}, {2, 4.0, 5, 0.1}}};
  Verdict v = judge(s, run);
  EXPECT_TRUE(v.checks.back().held()) << v.checks.back().detail;
  run.trajectories[0][1] = {1, 3.5, 5.2, 0};  // 0.2 m sideways
  v = judge(s, run);
  EXPECT_FALSE(v.checks.back().held());
  EXPECT_NE(v.checks.back().detail.find("sideways at most 0.2"), std::string::npos) << v.checks.back().detail;
  auto err = [&](const std::string& name, const std::string& robots) { return error_of(write(name, head + robots)); };
  EXPECT_NE(err("bp2.yaml", "robots:\n  - {id: r, kind: car, footprint: [3, 1.2], base: [-2, 0], start: [3, 5, 0], target: g}\n")
                .find("base must lie inside its footprint"),
            std::string::npos);
  EXPECT_NE(err("bp3.yaml", "robots:\n  - {id: r, base: [0, 0], start: [3, 5], target: g}\n").find("base is for holonomic robots and cars"),
            std::string::npos);
  EXPECT_NE(err("bp4.yaml", "robots:\n  - {id: r, start: [3, 5], target: g}\nexpect:\n  - {robot: r, primitives_only: true}\n")
                .find("expect.primitives_only: r is not a car"),
            std::string::npos);
}

// docs/scenario-format.md's complete example is a valid scenario (the documentation stays true).
TEST(Scenario, TheFormatDocumentsExampleLoads) {
  std::ifstream doc(BINN_DOCS "/scenario-format.md");
  const std::string text{std::istreambuf_iterator<char>(doc), std::istreambuf_iterator<char>()};
  const auto a = text.find("```yaml\n");
  ASSERT_NE(a, std::string::npos);
  const auto b = text.find("```", a + 8);
  const Scenario s = load_scenario(write("doc_example.yaml", text.substr(a + 8, b - a - 8)));
  EXPECT_EQ(s.obstacles.size(), 7u);
  EXPECT_EQ(s.events.size(), 2u);
  EXPECT_EQ(s.expect.size(), 4u);
  EXPECT_TRUE(s.target("runner").until.has_value());
}

TEST(Scenario, FuzzedFilesAreRejectedWithAMessageNeverACrash) {
  std::vector<std::string> seeds;
  for (const auto& e : std::filesystem::directory_iterator(BINN_SCENARIOS)) {
    if (e.path().extension() != ".yaml") continue;  // maps/
    std::ifstream f(e.path());
    seeds.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  ASSERT_GE(seeds.size(), 5u);
  std::mt19937 rng(20261213);
  const std::string alphabet = "{}[]:,-#&*!|>'\"%@` \n\t0123456789.eE+-abcxyz_";
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::string file = (std::filesystem::temp_directory_path() / "fuzz.yaml").string();
  int rejected = 0, accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    std::string t = seeds[pick(seeds.size())];
    const int edits = 1 + static_cast<int>(pick(4));
    for (int k = 0; k < edits && !t.empty(); ++k) {
      const std::size_t at = pick(t.size());
      switch (pick(7)) {
        case 0: t.erase(at, 1 + pick(8)); break;
        case 1: t.insert(at, 1, alphabet[pick(alphabet.size())]); break;
        case 2: t[at] = alphabet[pick(alphabet.size())]; break;
        case 3: t.resize(at); break;
        case 4: {  // duplicate a line
          const auto b = t.rfind('\n', at), e = t.find('\n', at);
          const std::string line = t.substr(b == std::string::npos ? 0 : b, e == std::string::npos ? std::string::npos : e - b);
          t.insert(e == std::string::npos ? t.size() : e, line);
          break;
        }
        case 5: {  // a number becomes something else
          const auto d = t.find_first_of("0123456789", at);
          if (d != std::string::npos) t.replace(d, 1, pick(2) ? "-1e999" : "nan");
          break;
        }
        default: {  // drop a line
          const auto b = t.rfind('\n', at), e = t.find('\n', at);
          if (b != std::string::npos && e != std::string::npos) t.erase(b, e - b);
        }
      }
    }
    std::ofstream(file, std::ios::trunc) << t;
    try {
      load_scenario(file);
      ++accepted;
    } catch (const ScenarioError& e) {
      ++rejected;
      const std::string m = e.what();
      ASSERT_EQ(m.rfind(file + ":", 0), 0u) << "the message names the file: " << m << "\n---\n" << t;
      ASSERT_GT(m.size(), file.size() + 8) << m;
    } catch (const std::exception& e) {
      FAIL() << "not a ScenarioError: " << e.what() << "\n---\n" << t;
    }
  }
  EXPECT_GT(rejected, 1000) << "accepted " << accepted;
  std::printf("fuzz: %d rejected with a message, %d still valid\n", rejected, accepted);
}

}  // namespace
}  // namespace binn::scenario

namespace binn::scenario {
namespace {

// map: a MovingAI grid sets the world, its blocked runs become static rectangles; errors name
// the scenario's line and the map's.
TEST(Scenario, AMapSetsTheWorldAndItsBlockedCellsAreObstacles) {
  const std::string map = write("m1.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n...@\n");
  const std::string f = write("m1.yaml", "name: m\nmap: {file: m1.map, cell: 0.5}\ntargets:\n  - {id: g, at: [0.5, 1.5]}\n"
                                         "robots:\n  - {id: r1, radius: 0.2, start: [2, 1.5], target: g}\n");
  const Scenario s = load_scenario(f);
  ASSERT_TRUE(s.map.has_value());
  EXPECT_DOUBLE_EQ(s.width, 2.5);   // (4 + 1) cells of 0.5 m
  EXPECT_DOUBLE_EQ(s.height, 2.0);  // (3 + 1) cells
  EXPECT_DOUBLE_EQ(s.resolution, 0.5);
  // Row 1's run of two cells is one rectangle, row 2's single cell another.
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].id, "map_1_1");
  const auto& r = std::get<lattice::Polygon>(s.obstacles[0].shape);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& v : r.v) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  EXPECT_DOUBLE_EQ(x0, 0.75);  // cell (1, 1): centre ((1 + 1)·0.5, (3 − 1)·0.5) = (1, 1)
  EXPECT_DOUBLE_EQ(x1, 1.75);  // to cell (2, 1)'s far edge
  EXPECT_DOUBLE_EQ(y0, 0.75);
  EXPECT_DOUBLE_EQ(y1, 1.25);
  EXPECT_EQ(s.obstacles[1].id, "map_3_2");
  EXPECT_DOUBLE_EQ(s.map->centre(3, 2).x, 2.0);
  EXPECT_DOUBLE_EQ(s.map->centre(3, 2).y, 0.5);
  // A start on a blocked cell is refused like any start inside an obstacle.
  const std::string bad = write("m2.yaml", "name: m\nmap: {file: m1.map, cell: 0.5}\ntargets:\n  - {id: g, at: [0.5, 1.5]}\n"
                                           "robots:\n  - {id: r1, radius: 0.2, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(bad).find("robot 'r1': starts inside obstacle 'map_1_1'"), std::string::npos) << error_of(bad);
}

TEST(Scenario, MapCoordinationAndTogetherErrorsNameTheirPlace) {
  write("m3.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n");
  std::string f = write("m3.yaml", "name: m\nmap: {file: m3.map}\ntargets:\n  - {id: g, at: [1, 1]}\nrobots:\n  - {id: r1, start: [1, 2], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":2:13: map.file: "), std::string::npos) << error_of(f);
  EXPECT_NE(error_of(f).find("m3.map:6: "), std::string::npos) << error_of(f);  // the map's own line
  f = write("m4.yaml", "name: m\nmap: {file: nothere.map}\ntargets:\n  - {id: g, at: [1, 1]}\nrobots:\n  - {id: r1, start: [1, 2], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":2:13: map.file: "), std::string::npos) << error_of(f);
  EXPECT_NE(error_of(f).find("nothere.map: no such file; expected a MovingAI .map file"), std::string::npos) << error_of(f);
  write("m5.map", "type octile\nheight 2\nwidth 3\nmap\n...\n...\n");
  f = write("m5.yaml", "name: m\nmap: {file: m5.map}\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: g, at: [1, 1]}\n"
                       "robots:\n  - {id: r1, start: [1, 2], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":3:8: world: not with 'map'"), std::string::npos) << error_of(f);
  f = write("m6.yaml", kHead + "coordination: leader\nrobots:\n  - {id: r1, start: [1, 1], target: g}\n");
  EXPECT_NE(error_of(f).find(f + ":5:15: coordination = leader: expected pibt (the default) or none"), std::string::npos) << error_of(f);
  f = write("m7.yaml", kHead + "  - {id: h, at: [2, 2]}\nrobots:\n  - {id: r1, start: [1, 2], targets: [g, h]}\nsuccess: {together: true}\n");
  EXPECT_NE(error_of(f).find("success.together: robot 'r1' has 2 targets; expected mobile robots with one target each"), std::string::npos)
      << error_of(f);
  f = write("m8.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {freed: sometimes}}\n");
  EXPECT_NE(error_of(f).find("model.freed = sometimes: expected reset (binn's default) or recover"), std::string::npos) << error_of(f);
  // shunting-clearance's parameters: read, and a fraction of a cell refused.
  f = write("m9.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {name: shunting-clearance, clearance_weight: 2, "
                               "clearance_cap: 4}}\n");
  const Scenario ok = load_scenario(f);
  EXPECT_EQ(ok.robots[0].model.model, lattice::Model::ShuntingClearance);
  EXPECT_EQ(ok.robots[0].model.clearance_weight, 2.0);
  EXPECT_EQ(ok.robots[0].model.clearance_cap, 4);
  f = write("m10.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {name: shunting-clearance, clearance_cap: 2.5}}\n");
  EXPECT_NE(error_of(f).find("model.clearance_cap = 2.5: expected a whole number of cells"), std::string::npos) << error_of(f);
  // shunting-margin's share, read and range-checked (a share of 1 would make a wall).
  f = write("m12w.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {name: shunting-margin, margin: 0.6, clearance_cap: 2}}\n");
  const Scenario wide = load_scenario(f);
  EXPECT_EQ(wide.robots[0].model.model, lattice::Model::ShuntingMargin);
  EXPECT_EQ(wide.robots[0].model.margin, 0.6);
  EXPECT_EQ(wide.robots[0].model.clearance_cap, 2);
  f = write("m13w.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {name: shunting-margin, margin: 1}}\n");
  EXPECT_NE(error_of(f).find("model.margin"), std::string::npos) << error_of(f);
  // The far field: on unless a robot turns it off (docs/numerics.md "Reach at any distance").
  EXPECT_TRUE(ok.robots[0].model.far_field);
  f = write("m11.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {far_field: false}}\n");
  EXPECT_FALSE(load_scenario(f).robots[0].model.far_field);
  f = write("m12.yaml", kHead + "robots:\n  - {id: r1, start: [1, 2], target: g, model: {far_field: sometimes}}\n");
  EXPECT_NE(error_of(f).find("model.far_field = sometimes: expected true or false"), std::string::npos) << error_of(f);
}

// Who coordinates: point robots that fit a cell of their lattice, under pibt only.
TEST(Scenario, PointRobotsThatFitACellCoordinate) {
  const std::string f = write("c1.yaml", "name: c\nworld: {width: 6, height: 4, resolution: 1.0}\ntargets:\n  - {id: g, at: [1, 1]}\n"
                                         "robots:\n  - {id: small, radius: 0.45, start: [1, 2], target: g}\n"
                                         "  - {id: big, radius: 0.48, start: [3, 2], target: g}\n"
                                         "  - {id: fine, radius: 0.3, resolution: 0.5, start: [5, 2], target: g}\n"
                                         "  - {id: box, kind: holonomic, footprint: [0.6, 0.4], start: [3, 3, 0], target: g}\n");
  Scenario s = load_scenario(f);
  EXPECT_EQ(s.coordination, Scenario::Coordination::Pibt);
  EXPECT_TRUE(s.coordinates(s.robot("small")));   // 0.9 + 0.05 <= 1
  EXPECT_FALSE(s.coordinates(s.robot("big")));    // 0.96 + 0.05 > 1
  EXPECT_FALSE(s.coordinates(s.robot("fine")));   // its own 0.5 m lattice
  EXPECT_FALSE(s.coordinates(s.robot("box")));
  s.coordination = Scenario::Coordination::None;
  EXPECT_FALSE(s.coordinates(s.robot("small")));
}

}  // namespace
}  // namespace binn::scenario

namespace binn::scenario {
namespace {

// Refused at load, each with one FILE:LINE:COL message (issue 18): what used to start a run
// that then failed, hung or broke the run folder.
TEST(Scenario, StartsTargetsKeysAndIdsThatCannotRunAreRefusedAtLoad) {
  const std::string robots = "robots:\n";
  auto err = [&](const std::string& name, const std::string& text) { return error_of(write(name, text)); };
  // Two robots overlapping at their starts (0.4 m apart, radii 0.25).
  std::string f = write("h1.yaml", kHead + "  - {id: h, at: [5, 3]}\n" + robots + "  - {id: r1, start: [2, 2], target: g}\n"
                                           "  - {id: r2, start: [2.4, 2], target: h}\n");
  EXPECT_EQ(error_of(f), f + ":8:21: robot 'r2': its start overlaps robot 'r1''s (their footprints at the start overlap); expected starts apart");
  // Apart by exactly the sum of the radii: touching is not overlapping.
  EXPECT_EQ(err("h1b.yaml", kHead + "  - {id: h, at: [5, 3]}\n" + robots + "  - {id: r1, start: [2, 2], target: g}\n"
                                    "  - {id: r2, start: [2.5, 2], target: h}\n"), "accepted");
  // A footprint touching the world's boundary.
  f = write("h2.yaml", kHead + robots + "  - {id: r1, start: [0.25, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":6:21: robot 'r1': its footprint at the start touches the world's boundary (the world is [0, 6] x [0, 4] m); expected a start inside it");
  // A target inside a static obstacle, and one outside the world.
  f = write("h3.yaml", kHead + "obstacles:\n  - {id: box, rect: [0.5, 0.5, 1.5, 1.5]}\n" + robots + "  - {id: r1, start: [4, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":4:17: target 'g': inside obstacle 'box'; expected a free position");
  f = write("h4.yaml", "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: g, at: [7, 1]}\n" + robots +
                           "  - {id: r1, start: [4, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":4:17: target 'g': (7, 1) is outside the world ([0, 6] x [0, 4] m)");
  // A switched obstacle may cover a target at first (a door that opens): accepted.
  EXPECT_EQ(err("h4b.yaml", kHead + "obstacles:\n  - {id: door, rect: [0.5, 0.5, 1.5, 1.5]}\n" + robots +
                                "  - {id: r1, start: [4, 2], target: g}\nevents:\n  - {at: 1, open: door}\n"), "accepted");
  // A key twice: the second is the error (yaml-cpp's lookup would take the first silently).
  f = write("h5.yaml", kHead + robots + "  - {id: r1, start: [4, 2], target: g, speed: 1, speed: 3}\n");
  EXPECT_EQ(error_of(f), f + ":6:50: duplicate key 'speed' (first on line 6)");
  f = write("h5b.yaml", "name: t\nname: u\nworld: {width: 6, height: 4, resolution: 0.25}\n");
  EXPECT_EQ(error_of(f), f + ":2:1: duplicate key 'name' (first on line 1)");
  // Ids that name files and DDS keys: not empty, no '/', no space, at most 64 characters.
  f = write("h6.yaml", kHead + robots + "  - {id: '', start: [4, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":6:10: robot.id: empty; expected 1-64 letters, digits, '_', '-' or '.'");
  f = write("h7.yaml", kHead + robots + "  - {id: a/b, start: [4, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":6:10: robot.id 'a/b': the character '/' cannot be in an id (ids name files); expected letters, digits, '_', '-' or '.'");
  f = write("h8.yaml", kHead + robots + "  - {id: 'my robot', start: [4, 2], target: g}\n");
  EXPECT_NE(error_of(f).find(":6:10: robot.id 'my robot': the character ' ' cannot be in an id"), std::string::npos) << error_of(f);
  f = write("h9.yaml", kHead + robots + "  - {id: " + std::string(260, 'r') + ", start: [4, 2], target: g}\n");
  EXPECT_EQ(error_of(f), f + ":6:10: robot.id: 260 characters; expected at most 64");
  f = write("h10.yaml", "name: t\nworld: {width: 6, height: 4, resolution: 0.25}\ntargets:\n  - {id: ../g, at: [1, 1]}\n" + robots +
                            "  - {id: r1, start: [4, 2], target: ../g}\n");
  EXPECT_NE(error_of(f).find(":4:10: target.id '../g': the character '/' cannot be in an id"), std::string::npos) << error_of(f);
}

// The fuzz test's mutations, aimed at these classes: every file it makes is refused with a
// message that names the file (or, where a mutation happens to keep the scenario valid, loads).
TEST(Scenario, FuzzedStartsKeysAndIdsAreRefusedWithAMessage) {
  std::mt19937 rng(20261216);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const std::string file = (std::filesystem::temp_directory_path() / "fuzz-classes.yaml").string();
  int refused = 0;
  const char* bad_ids[] = {"''", "a/b", "'a b'", "'.hidden'", "-x", "'t\\tab'", "é"};
  for (int i = 0; i < 300; ++i) {
    std::string robot_id = "r2", target = "[5, 3]", start2 = "[4, 2]", dup;
    switch (pick(5)) {
      // (std::format-free: GCC 12 warns falsely, -Wrestrict, on "[" + std::to_string(...).)
      case 0: start2 = std::string("[").append(std::to_string(2 + 0.05 * pick(10))).append(", 2]"); break;  // overlapping r1 (at [2, 2])
      case 1: start2 = std::string("[").append(std::to_string(0.05 * pick(5))).append(", 2]"); break;        // on or over the boundary
      case 2: target = std::string("[").append(std::to_string(6 + pick(3))).append(", 3]"); break;            // outside the world
      case 3: dup = ", speed: 2"; break;                                                       // a key twice
      default: robot_id = pick(2) ? bad_ids[pick(7)] : std::string(65 + pick(300), 'x');      // a bad id
    }
    std::ofstream(file, std::ios::trunc) << kHead << "  - {id: h, at: " << target << "}\nrobots:\n"
                                         << "  - {id: r1, start: [2, 2], target: g}\n"
                                         << "  - {id: " << robot_id << ", start: " << start2 << ", target: h, speed: 1" << dup << "}\n";
    try {
      load_scenario(file);
    } catch (const ScenarioError& e) {
      ++refused;
      ASSERT_EQ(std::string(e.what()).rfind(file + ":", 0), 0u) << e.what();
    } catch (const std::exception& e) {
      FAIL() << "not a ScenarioError: " << e.what();
    }
  }
  EXPECT_EQ(refused, 300) << "every generated file breaks one rule";
}

}  // namespace
}  // namespace binn::scenario
