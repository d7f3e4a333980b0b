// Robustness of the distributed service (issue 5, item 7), with real processes (test numbers 6, 7, 30, 31, 33, 36, 40-43, 47, 114-116; test_domain.hpp):
// a robot killed with SIGKILL mid-run is reported lost by the world within 2x the state
// writer's liveliness lease, the world goes on without waiting for it, its peer keeps
// avoiding the body it left, and the robot restarted with the same id rejoins from the
// world's pose and the run still succeeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "observer.hpp"
#include "processes.hpp"
#include "stranger.hpp"

namespace {

using namespace binn_test;

// The bound on noticing a killed robot: it is noticed when its participant's lease expires
// (2 s + 0.125 s per robot, binn::dds::lease_for), which unmatches its state writer at the
// world's reader (binn/robot/state asserts no liveliness of its own since session 23; its 4 s
// automatic lease of sessions 9–22 was never what noticed it: a 10 s one gave 10.0 s).
constexpr double kLeaseSeconds = 4.0;

// `binn echo binn/clock --count N`: returns once N more ticks have been published (a real
// DDS subscriber; the world is live and not stuck waiting).
int ticks_pass(int domain, int n) {
  const std::string cmd = std::string(BINN_EXE) + " echo binn/clock --domain " + std::to_string(domain) +
                          " --count " + std::to_string(n) + " --timeout 60 > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

// Runs a process to its end (at most 120 s), its output in `log`; its exit status.
int run_command(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t p = spawn_logged(args, log);
  return p > 0 ? wait_exit(p, std::chrono::seconds(120)) : -1;
}

TEST(Robustness, KilledRobotIsLostWithinTwoLeasesPeersAvoidItAndItRejoins) {
  const int domain = test_domain(33);
  const std::string d = std::to_string(domain);
  const fs::path out = fresh_dir("binn-robustness");
  // swap.yaml with room for a restart: in lockstep the world runs as fast as its live robots
  // answer, so without r2 it races through simulated time; the run ends when both arrive.
  // Slower: the kill below lands mid-room even on a loaded machine.
  const std::string scenario = slow_swap(out, "swap-long.yaml", 1500);
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario, "--domain", d, "--out", (out / "run").string()}, out / "world.log");
  const pid_t r1 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r1", "--domain", d}, out / "r1.log");
  pid_t r2 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r2", "--domain", d}, out / "r2.log");
  ASSERT_GT(world, 0);
  ASSERT_GT(r1, 0);
  ASSERT_GT(r2, 0);

  // Kill r2 once the world has it in the middle of the room (x in [2, 4); it starts at 5).
  const std::string mid = std::string(BINN_EXE) + " echo binn/world/robot_pose --domain " + d +
                          " --count 1000000 --timeout 60 | grep -q -m1 -E '\"x\":[23]\\.[0-9]*,\"y\":[0-9.]*\\},\"robot_id\":\"r2\"'";
  ASSERT_EQ(std::system(mid.c_str()), 0) << slurp(out / "world.log");
  ASSERT_EQ(kill(r2, SIGKILL), 0);
  waitpid(r2, nullptr, 0);
  const double noticed = wait_for_log(out / "world.log", "robot r2 lost", std::chrono::seconds(15));
  ASSERT_GE(noticed, 0.0) << slurp(out / "world.log");
  EXPECT_LE(noticed, 2 * kLeaseSeconds) << "liveliness loss noticed after " << noticed << " s";
  std::printf("kill -9 of r2: the world reported it lost %.2f s later (lease %.1f s)\n", noticed, kLeaseSeconds);
  // Without r2 the world keeps ticking (it no longer waits for r2's answers).
  ASSERT_EQ(ticks_pass(domain, 30), 0) << slurp(out / "world.log");

  r2 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r2", "--domain", d}, out / "r2-restarted.log");
  ASSERT_GT(r2, 0);
  EXPECT_EQ(wait_exit(world, std::chrono::seconds(120)), 0) << slurp(out / "world.log");
  EXPECT_EQ(wait_exit(r1, std::chrono::seconds(20)), 0) << slurp(out / "r1.log");
  EXPECT_EQ(wait_exit(r2, std::chrono::seconds(20)), 0) << slurp(out / "r2-restarted.log");

  std::ifstream f(out / "run" / "summary.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(1);
  EXPECT_EQ(j.at("collisions").size(), 0u) << "r1 kept off the body r2 left, and r2 off r1 after its restart";
  ASSERT_EQ(j.at("lost").size(), 1u);
  ASSERT_EQ(j.at("rejoined").size(), 1u);
  EXPECT_EQ(j.at("lost")[0].at("robot"), "r2");
  EXPECT_EQ(j.at("rejoined")[0].at("robot"), "r2");
  const auto lost_tick = j.at("lost")[0].at("tick").get<int>();
  const auto back_tick = j.at("rejoined")[0].at("tick").get<int>();
  EXPECT_GT(back_tick, lost_tick + 25);
  // While lost, r2's body held still: the world stopped driving it.
  const auto& t2 = j.at("trajectories").at("r2");
  const auto& held = t2.at(static_cast<std::size_t>(lost_tick + 2));
  const auto& later = t2.at(static_cast<std::size_t>(back_tick - 1));
  EXPECT_NEAR(held[1].get<double>(), later[1].get<double>(), 0.02);
  EXPECT_NEAR(held[2].get<double>(), later[2].get<double>(), 0.02);
  // ... and the restarted robot took over from there, not from its scenario start (5, 2).
  EXPECT_NE(slurp(out / "world.log").find("robot r2 rejoined"), std::string::npos);
  EXPECT_GT(std::abs(later[1].get<double>() - 5.0), 0.5) << "r2 had moved before it was killed";
  EXPECT_LT(t2.back()[1].get<double>(), 2.0) << "and reached the west end after its restart";
  // The killed process left its shared-memory segments; clean them as an operator would.
  EXPECT_EQ(std::system("fastdds shm clean > /dev/null 2>&1"), 0);
}

// A robot child killed with SIGKILL: the launcher stops the run (exit 1), leaves no process,
// and no shared-memory segment that no live process holds (`fastdds shm clean` finds none).
TEST(Robustness, LauncherWithACrashedChildStopsEverythingAndLeavesNoProcessOrSegment) {
  // Lockstep, no slowing down: the world waits for this test's observer before tick 0
  // (--observers 1), and is frozen at tick 5 while r2 is killed, so the kill lands mid-run
  // however fast the run and however slow the machine.
  const fs::path run_dir = fresh_dir("binn-crashed-child");
  const std::string scenario = slow_swap(run_dir, "slow-swap.yaml", 200);  // 320 ticks: tick 5 is mid-run
  const std::string cmd = std::string(BINN_EXE) + " launch " + scenario + " --domain " + domain_arg(36) + " --observers 1 --out " +
                          (run_dir / "run").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  {
    RunObserver observer(test_domain(36));
    ASSERT_TRUE(observer.wait_tick(5, std::chrono::seconds(90))) << "the run did not start";
    ASSERT_TRUE(freeze_world(test_domain(36)));
    const std::string kill_r2 = "pkill -KILL -f 'binn-robot .*--id r2 --domain " + domain_arg(36) + "( |$)'";
    const int killed = std::system(kill_r2.c_str());
    thaw_world(test_domain(36));
    ASSERT_EQ(killed, 0) << "r2 was not running at tick " << observer.latest();
  }
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = pclose(p);
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 1) << out;
  EXPECT_NE(out.find("robot 'r2' failed (signal 9 (Killed)) before the run's end; stopping the run"), std::string::npos) << out;
  EXPECT_NE(out.find("cleaned the shared-memory segments"), std::string::npos) << out;
  EXPECT_FALSE(services_left(test_domain(36))) << out;
  // The run folder says why the run ended: the world was stopped, and the launcher says why.
  std::ifstream sf(run_dir / "run" / "summary.json");
  ASSERT_TRUE(sf.good()) << out;
  const auto summary = nlohmann::json::parse(sf);
  EXPECT_EQ(summary.at("ended").get<std::string>(), "stopped by signal 15 (Terminated)");
  EXPECT_EQ(summary.at("stopped_by").get<std::string>(), "robot 'r2' failed before the run's end: signal 9 (Killed)");
  EXPECT_FALSE(summary.at("success").get<bool>());
  std::string clean;
  FILE* c = popen("fastdds shm clean 2>&1", "r");
  while (std::fgets(buf, sizeof buf, c)) clean += buf;
  pclose(c);
  EXPECT_NE(clean.find("0 zombie ports cleaned"), std::string::npos) << clean;
  EXPECT_NE(clean.find("0 zombie segments cleaned"), std::string::npos) << clean;
}

// binn launch --respawn: the same kill -9 of a robot mid-run, and the launcher restarts it
// instead of stopping the run; the restarted robot rejoins where the world holds its body and
// the run succeeds.
TEST(Robustness, LauncherRespawnsAKilledRobotAndTheRunGoesOn) {
  const fs::path dir = fresh_dir("binn-respawn");
  const std::string scenario = slow_swap(dir, "swap-long.yaml", 1500);
  const std::string d = domain_arg(47);
  const std::string cmd = std::string(BINN_EXE) + " launch " + scenario + " --domain " + d + " --respawn 1 --out " +
                          (dir / "run").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  // r2 in the middle of the room (x in [2, 4); it starts at 5): kill it.
  const std::string mid = std::string(BINN_EXE) + " echo binn/world/robot_pose --domain " + d +
                          " --count 1000000 --timeout 60 | grep -q -m1 -E '\"x\":[23]\\.[0-9]*,\"y\":[0-9.]*\\},\"robot_id\":\"r2\"'";
  ASSERT_EQ(std::system(mid.c_str()), 0);
  ASSERT_EQ(std::system(("pkill -KILL -f 'binn-robot .*--id r2 --domain " + d + "( |$)'").c_str()), 0);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = pclose(p);
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 0) << out;
  EXPECT_NE(out.find("robot 'r2' ended with signal 9 (Killed) before the run's end; respawning it (1 of at most 1)"),
            std::string::npos)
      << out;
  // Two r2 processes ran: the killed one and its respawn (back before the world counts it lost,
  // or after: then it rejoins; either way it takes over from the body the world holds).
  std::size_t r2_started = 0;
  for (auto at = out.find("robot r2: 25x17 lattice"); at != std::string::npos; at = out.find("robot r2: 25x17 lattice", at + 1)) ++r2_started;
  EXPECT_EQ(r2_started, 2u) << out;
  EXPECT_NE(out.find("binn launch: success"), std::string::npos) << out;
  EXPECT_FALSE(services_left(test_domain(47))) << out;
  const auto j = read_json(dir / "run" / "summary.json");
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(1);
  EXPECT_EQ(j.at("collisions").size(), 0u);
  EXPECT_LT(j.at("trajectories").at("r2").back()[1].get<double>(), 2.0) << "r2 reached the west end after its restart";
  EXPECT_FALSE(j.contains("stopped_by"));
}

// Fast DDS's test UDP transport in every process (BINN_DDS_TEST_DROP_PERCENT, participant.cpp)
// drops 30 % of the DATA messages each sends. Four robots that ignore each other (peer
// horizon 0) meet in the middle of a room: the world reports collisions. A tool subscribed
// over the same lossy links still gets every collision event the world recorded and each
// robot's final state (reliable QoS repairs the losses).
TEST(Robustness, ThirtyPercentDataLossStillDeliversTheFinalStatesAndEveryCollision) {
  const int domain = test_domain(31);
  const std::string d = std::to_string(domain);
  const fs::path out = fresh_dir("binn-lossy");
  // Four blind robots cross a 6 m room to the opposite corners: they pile up in the middle.
  const std::string scenario = (out / "blind-cross.yaml").string();
  std::ofstream(scenario) << "name: blind-cross\n"
                             "world: {width: 6, height: 6, resolution: 0.25}\n"
                             "time: {dt: 0.05, max: 8}\n"
                             "targets:\n"
                             "  - {id: ne, at: [5, 5]}\n  - {id: sw, at: [1, 1]}\n"
                             "  - {id: nw, at: [1, 5]}\n  - {id: se, at: [5, 1]}\n"
                             "robots:\n"
                             "  - {id: r1, radius: 0.3, start: [1, 1], target: ne, speed: 1.0, peer_horizon: 0}\n"
                             "  - {id: r2, radius: 0.3, start: [5, 5], target: sw, speed: 1.0, peer_horizon: 0}\n"
                             "  - {id: r3, radius: 0.3, start: [5, 1], target: nw, speed: 1.0, peer_horizon: 0}\n"
                             "  - {id: r4, radius: 0.3, start: [1, 5], target: se, speed: 1.0, peer_horizon: 0}\n";

  ASSERT_EQ(setenv("BINN_DDS_TEST_DROP_PERCENT", "30", 1), 0);
  const pid_t coll = spawn_logged({BINN_EXE, "echo", "binn/world/collisions", "--domain", d}, out / "collisions.jsonl");
  const pid_t states = spawn_logged({BINN_EXE, "echo", "binn/robot/state", "--domain", d}, out / "states.jsonl");
  // Both tools are on the domain before the run starts (one participant after another).
  ASSERT_GE(wait_for_log(out / "collisions.jsonl", "listening on", std::chrono::seconds(30)), 0.0);
  ASSERT_GE(wait_for_log(out / "states.jsonl", "listening on", std::chrono::seconds(30)), 0.0);
  const pid_t launch = spawn_logged({BINN_EXE, "launch", scenario, "--domain", d, "--out", (out / "run").string()},
                                    out / "launch.log");
  unsetenv("BINN_DDS_TEST_DROP_PERCENT");
  ASSERT_GT(coll, 0);
  ASSERT_GT(states, 0);
  ASSERT_GT(launch, 0);
  EXPECT_EQ(wait_exit(launch, std::chrono::seconds(150)), 1) << "collisions: the run fails\n" << slurp(out / "launch.log");
  kill(coll, SIGTERM);
  kill(states, SIGTERM);
  EXPECT_EQ(wait_exit(coll, std::chrono::seconds(10)), 0);
  EXPECT_EQ(wait_exit(states, std::chrono::seconds(10)), 0);

  std::ifstream f(out / "run" / "summary.json");
  ASSERT_TRUE(f.good()) << slurp(out / "launch.log");
  const auto j = nlohmann::json::parse(f);
  const auto& recorded = j.at("collisions");
  ASSERT_GE(recorded.size(), 2u) << "the blind robots must have hit each other";
  std::vector<std::pair<int, std::string>> got, want;
  for (const auto& c : recorded) want.emplace_back(c.at("tick").get<int>(), c.at("robot").get<std::string>());
  std::ifstream cl(out / "collisions.jsonl");
  for (std::string line; std::getline(cl, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto e = nlohmann::json::parse(line);
    got.emplace_back(e.at("tick").get<int>(), e.at("robot_id").get<std::string>());
  }
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want) << "every collision event, none twice";
  // Each robot's final state: the state of the last tick the world published.
  const int last_tick = j.at("ticks").get<int>() - 1;
  std::map<std::string, int> final_tick;
  std::ifstream sl(out / "states.jsonl");
  for (std::string line; std::getline(sl, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto s = nlohmann::json::parse(line);
    auto& ft = final_tick[s.at("robot_id").get<std::string>()];
    ft = std::max(ft, s.at("tick").get<int>());
  }
  for (const char* id : {"r1", "r2", "r3", "r4"}) EXPECT_EQ(final_tick[id], last_tick) << id;
  std::printf("30 %% DATA loss: %zu collision events and all four final states (tick %d) delivered\n", got.size(), last_tick);
}

// `kill -9` of `binn launch` (it cannot stop its children): the world and the robots end with
// it (PR_SET_PDEATHSIG), within seconds, and leave no process on the domain.
TEST(Robustness, ChildrenDieWithAKilledLauncher) {
  const fs::path out = fresh_dir("binn-launcher-killed");
  const std::string scenario = slow_swap(out, "slow-swap.yaml", 200);
  const std::string d = domain_arg(42);
  const pid_t launch = spawn_logged({BINN_EXE, "launch", scenario, "--domain", d, "--observers", "1"}, out / "launch.log");
  ASSERT_GT(launch, 0);
  // Once the run is under way (tick 3: the world waited for this observer), with the world
  // frozen so that the lockstep run cannot end first, kill the launcher itself.
  RunObserver observer(test_domain(42));
  ASSERT_TRUE(observer.wait_tick(3, std::chrono::seconds(90))) << slurp(out / "launch.log");
  ASSERT_TRUE(freeze_world(test_domain(42)));
  ASSERT_TRUE(services_left(test_domain(42)));
  kill(launch, SIGKILL);
  int st = 0;
  waitpid(launch, &st, 0);
  thaw_world(test_domain(42));  // its SIGTERM (PR_SET_PDEATHSIG) was pending while it was frozen
  const auto t0 = Clock::now();
  while (services_left(test_domain(42)) && Clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(services_left(test_domain(42))) << "world or robots outlived their launcher\n" << slurp(out / "launch.log");
  std::system("fastdds shm clean > /dev/null 2>&1");
}

// The world killed mid-run (SIGKILL: no summary): its robots — mobile robots and an arm — notice
// that its clock writer is gone (its participant's lease) and end with exit 3 and one line
// saying so, instead of waiting for ticks for ever.
TEST(Robustness, RobotsEndWhenTheirWorldDies) {
  const fs::path out = fresh_dir("binn-world-killed");
  const std::string d = domain_arg(43);
  const std::string scenario = slow_swap(out, "slow-swap.yaml", 200);
  // Lockstep: the world waits for this test's observer before tick 0, and is killed at tick 3
  // of the 320 the slow swap takes (lockstep ran them in about a second on CI), before any robot
  // could have reached.
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario, "--domain", d, "--observers", "1"}, out / "world.log");
  const pid_t r1 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r1", "--domain", d}, out / "r1.log");
  const pid_t r2 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r2", "--domain", d}, out / "r2.log");
  int st = 0;
  {
    RunObserver observer(test_domain(43));
    ASSERT_TRUE(observer.wait_tick(3, std::chrono::seconds(90))) << slurp(out / "world.log");
    kill(world, SIGKILL);
    waitpid(world, &st, 0);
  }
  EXPECT_EQ(wait_exit(r1, std::chrono::seconds(60)), 3) << slurp(out / "r1.log");
  EXPECT_EQ(wait_exit(r2, std::chrono::seconds(60)), 3) << slurp(out / "r2.log");
  EXPECT_NE(slurp(out / "r1.log").find("robot r1: the world left domain " + d + " without a summary"), std::string::npos)
      << slurp(out / "r1.log");
  EXPECT_FALSE(services_left(test_domain(43)));
  // An arm the same (its own loop until session 17 never noticed: it waited for ever), on test
  // number 114, the same way (fig. 3.4: 108 ticks).
  const std::string da = domain_arg(114), arm = std::string(BINN_SCENARIOS) + "/fig3_4_arm_one_obstacle.yaml";
  const pid_t world2 = spawn_logged({BINN_WORLD_EXE, arm, "--domain", da, "--observers", "1"}, out / "world2.log");
  const pid_t a = spawn_logged({BINN_ROBOT_EXE, arm, "--id", "arm", "--domain", da}, out / "arm.log");
  {
    RunObserver observer(test_domain(114));
    ASSERT_TRUE(observer.wait_tick(3, std::chrono::seconds(90))) << slurp(out / "world2.log");
    kill(world2, SIGKILL);
    waitpid(world2, &st, 0);
  }
  EXPECT_EQ(wait_exit(a, std::chrono::seconds(60)), 3) << slurp(out / "arm.log");
  EXPECT_NE(slurp(out / "arm.log").find("robot arm: the world left domain " + da + " without a summary"), std::string::npos)
      << slurp(out / "arm.log");
  EXPECT_FALSE(services_left(test_domain(114)));
  std::system("fastdds shm clean > /dev/null 2>&1");
}

// A stranger on the run's domain (test number 30; issue 16): it writes bad samples (a command
// for an unknown robot, a state of an unknown robot with no footprint) and tries to steer
// the run: commands for r1, a hello as r1, a wall across the room, a successful summary,
// a clock tick. The world takes r1's commands and hellos only from r1's participant; the robots
// take the world topics only from the world's. Each ignored writer is logged once; nothing
// crashes, nothing changes: the run succeeds without a collision. A second, lockstep run
// under a flood of commands for r1 has no late tick (its commands are never displaced).
TEST(Robustness, AStrangerOnTheDomainCannotSteerTheRun) {
  namespace m = binn::msg;
  const int domain = test_domain(30);
  const std::string d = std::to_string(domain);
  const fs::path out = fresh_dir("binn-rogue");
  const std::string scenario = slow_swap(out, "slow-swap.yaml", 60);
  // Paced on the wall clock (about 9 s), so that every stranger's sample lands mid-run: the
  // stranger acts on a live run. Every discovery below is awaited on match status, not on the pace.
  const pid_t launch = spawn_logged({BINN_EXE, "launch", scenario, "--domain", d, "--real-time", "2", "--out", (out / "run").string()},
                                    out / "launch.log");
  ASSERT_GT(launch, 0);
  {
    binn::dds::Participant p(domain);
    binn::dds::Reader<m::ClockTick> clock(p, "binn/clock");
    binn::dds::Writer<m::Command> cmd(p, "binn/robot/command");
    binn::dds::Writer<m::RobotState> state(p, "binn/robot/state");
    binn::dds::Writer<m::Obstacle> obstacle(p, "binn/world/obstacles");
    binn::dds::Writer<m::RunSummary> summary(p, "binn/world/summary");
    ASSERT_TRUE(clock.wait(std::chrono::seconds(60))) << "the run did not start\n" << slurp(out / "launch.log");
    // (A clock writer from the start would have kept the run from starting: another world.)
    binn::dds::Writer<m::ClockTick> fake_clock(p, "binn/clock");
    ASSERT_TRUE(cmd.wait_for_readers(1, std::chrono::seconds(10)));
    ASSERT_TRUE(obstacle.wait_for_readers(2, std::chrono::seconds(10)));
    ASSERT_TRUE(summary.wait_for_readers(2, std::chrono::seconds(10)));
    ASSERT_TRUE(fake_clock.wait_for_readers(2, std::chrono::seconds(10)));
    m::Command ghost;
    ghost.robot_id("ghost");
    cmd.write(ghost);
    m::RobotState intruder;
    intruder.robot_id("intruder");
    state.write(intruder);
    // Steering: r1 commanded towards r2's start, and hellos as r1, for 1.5 s.
    const std::uint64_t latest = steer_r1(clock, state, cmd);
    m::Obstacle wall;  // across the whole room: heeded, neither robot could pass
    wall.id("stranger-wall");
    wall.shape(binn::dds::to_wire(binn::lattice::rectangle(2.8, -1.0, 3.2, 5.0)));
    wall.present(true);
    obstacle.write(wall);
    m::RunSummary fake;
    fake.scenario("swap");
    fake.success(true);
    summary.write(fake);
    m::ClockTick tick;
    tick.tick(latest + 1000);
    fake_clock.write(tick);
    for (auto* w : {cmd.get(), state.get(), obstacle.get(), summary.get(), fake_clock.get()})
      w->wait_for_acknowledgments(binn::dds::Duration(5.0));
  }
  EXPECT_EQ(wait_exit(launch, std::chrono::seconds(120)), 0) << slurp(out / "launch.log");
  const std::string log = slurp(out / "launch.log");
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = log.find(what); at != std::string::npos; at = log.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("dropped a command from 'ghost' (unknown robot or non-finite)"), 1u) << log;
  // (A NaN command for a robot that is running cannot be tested this way: commands are
  // keep-last-1 per robot, so the robot's own next command replaces it before the world reads
  // it. Wire samples with NaN/inf are rejected by the conversions: DdsConvert.*.)
  EXPECT_EQ(count("dropped a state of unknown robot 'intruder'"), 1u) << log;
  EXPECT_EQ(count("robot r1: dropped a malformed footprint of intruder"), 1u) << log;
  EXPECT_EQ(count("world: rejected commands for robot r1 from writer "), 1u) << "once per writer, not per sample\n" << log;
  EXPECT_EQ(count("world: ignored a hello as robot r1 from writer "), 1u) << log;
  EXPECT_EQ(count("world: another binn/clock writer "), 1u) << log;
  for (const std::string r : {"r1", "r2"})
    for (const std::string t : {"binn/world/obstacles", "binn/world/summary", "binn/clock"})
      EXPECT_EQ(count("robot " + r + ": ignoring " + t + " from writer "), 1u) << r << ", " << t << "\n" << log;
  const auto j = read_json(out / "run" / "summary.json");
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(1);
  EXPECT_EQ(j.at("collisions").size(), 0u);
  EXPECT_EQ(j.at("lost").size(), 0u) << "r1 kept its participant";

  // Then, on the same domain, a lockstep run while the stranger floods commands keyed "r1"
  // (every 0.2 ms, from tick 0 to tick 200). Commands are keep-last 1 per robot_id on the
  // topic: a stranger's sample arriving between r1's own and the world's take replaced it, and
  // the world waited its late timeout for r1 (several ticks a run with this flood). The world
  // keeps every command until taken, so r1 is never late.
  const pid_t flooded = spawn_logged({BINN_EXE, "launch", scenario, "--domain", d, "--out", (out / "flooded").string()},
                                     out / "flooded.log");
  ASSERT_GT(flooded, 0);
  {
    binn::dds::Participant p(domain);
    binn::dds::Reader<m::ClockTick> clock(p, "binn/clock");
    binn::dds::Writer<m::Command> cmd(p, "binn/robot/command");
    ASSERT_TRUE(clock.wait(std::chrono::seconds(60))) << "the run did not start\n" << slurp(out / "flooded.log");
    ASSERT_TRUE(cmd.wait_for_readers(1, std::chrono::seconds(10)));
    std::uint64_t latest = 0;
    for (const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
         latest < 200 && std::chrono::steady_clock::now() < end;) {
      for (const auto& t : clock.take()) latest = t.tick();
      cmd.write(steer_command(latest));
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    EXPECT_GE(latest, 200u) << slurp(out / "flooded.log");
  }
  EXPECT_EQ(wait_exit(flooded, std::chrono::seconds(120)), 0) << slurp(out / "flooded.log");
  const auto f = read_json(out / "flooded" / "summary.json");
  EXPECT_TRUE(f.at("success").get<bool>()) << f.dump(1);
  EXPECT_EQ(f.at("late_ticks").get<int>(), 0) << "the stranger's commands displaced r1's own\n" << slurp(out / "flooded.log");
}

// Two runs on one domain (test numbers 6 and 7; issue 16). A world waits on domain 6 for its
// robots (its binn/clock writer is there); a second `binn launch` there fails with exit 2:
// its world refuses to start, naming the domain, and its robots, which take only their own
// run's world (the run id in the map), ignore the first world's map. A second binn-world
// started by hand refuses too. Then
// the first world's robots start: its run equals the same scenario run alone on domain 7
// (lockstep: the same catches, to the tick).
TEST(Robustness, ASecondRunOnTheDomainRefusesAndTheFirstIsUnchanged) {
  const fs::path out = fresh_dir("binn-two-runs");
  const std::string scenario = slow_swap(out, "slow-swap.yaml", 60);
  const std::string alone = domain_arg(7), d = domain_arg(6);
  ASSERT_EQ(run_command({BINN_EXE, "launch", scenario, "--domain", alone, "--out", (out / "alone").string()}, out / "alone.log"), 0)
      << slurp(out / "alone.log");
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario, "--domain", d, "--out", (out / "first").string()}, out / "first.log");
  ASSERT_GT(world, 0);
  ASSERT_GE(wait_for_log(out / "first.log", "waiting for 2 robot(s)", std::chrono::seconds(30)), 0.0) << slurp(out / "first.log");
  EXPECT_EQ(run_command({BINN_EXE, "launch", scenario, "--domain", d, "--out", (out / "second").string()}, out / "second.log"), 2);
  const std::string second = slurp(out / "second.log");
  EXPECT_NE(second.find("another binn-world is running on domain " + d + " (its binn/clock writer "), std::string::npos) << second;
  EXPECT_NE(second.find("ignoring the map of run "), std::string::npos) << "its robots saw the first run's map\n" << second;
  EXPECT_EQ(second.find("waiting for ticks"), std::string::npos) << "and took no world: they never planned\n" << second;
  EXPECT_EQ(run_command({BINN_WORLD_EXE, scenario, "--domain", d}, out / "world2.log"), 2);
  EXPECT_NE(slurp(out / "world2.log").find("another binn-world is running on domain " + d), std::string::npos) << slurp(out / "world2.log");
  const pid_t r1 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r1", "--domain", d}, out / "r1.log");
  const pid_t r2 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r2", "--domain", d}, out / "r2.log");
  EXPECT_EQ(wait_exit(world, std::chrono::seconds(120)), 0) << slurp(out / "first.log");
  EXPECT_EQ(wait_exit(r1, std::chrono::seconds(20)), 0);
  EXPECT_EQ(wait_exit(r2, std::chrono::seconds(20)), 0);
  const auto a = read_json(out / "alone" / "summary.json"), b = read_json(out / "first" / "summary.json");
  EXPECT_TRUE(b.at("success").get<bool>());
  EXPECT_EQ(b.at("catches"), a.at("catches")) << "the first run was not disturbed";
  EXPECT_EQ(b.at("ticks"), a.at("ticks"));
}

// The coordination rule under loss: every robot decides from every teammate's intent of the
// tick (binn/robot/intent to the world, binn/world/intents from it: reliable, a lost sample
// asked for again), so
// a run with 20 % of the DATA messages dropped is the same run as without loss: the same
// trajectories, success, no collision, no intent given up on.
TEST(Robustness, CoordinatedRunUnderTwentyPercentLossIsTheLosslessRun) {
  const fs::path out = fresh_dir("binn-lossy-coordination");
  const std::string scenario = (fs::path(BINN_SCENARIOS) / "mapf_three_cycle.yaml").string();
  auto run = [&](const std::string& name, int domain, const char* drop) {
    if (drop) setenv("BINN_DDS_TEST_DROP_PERCENT", drop, 1);
    const pid_t launch = spawn_logged({BINN_EXE, "launch", scenario, "--domain", std::to_string(domain), "--out",
                                       (out / name).string()},
                                      out / (name + ".log"));
    unsetenv("BINN_DDS_TEST_DROP_PERCENT");
    EXPECT_EQ(wait_exit(launch, std::chrono::seconds(240)), 0) << slurp(out / (name + ".log"));
    std::ifstream f(out / name / "summary.json");
    EXPECT_TRUE(f.good()) << slurp(out / (name + ".log"));
    return f.good() ? nlohmann::json::parse(f) : nlohmann::json{};
  };
  const auto clean = run("lossless", test_domain(40), nullptr);
  const auto lossy = run("lossy", test_domain(41), "20");
  ASSERT_TRUE(clean.contains("trajectories") && lossy.contains("trajectories"));
  EXPECT_TRUE(lossy.at("success").get<bool>()) << lossy.dump(1);
  EXPECT_EQ(lossy.at("collisions").size(), 0u);
  EXPECT_EQ(lossy.at("late_ticks").get<int>(), 0);
  EXPECT_EQ(lossy.at("trajectories"), clean.at("trajectories")) << "the same joint decisions, tick by tick";
  const std::string log = slurp(out / "lossy.log");
  EXPECT_EQ(log.find("no intent from peer"), std::string::npos) << "no intent was given up on";
}

// Issue 21, target 4: a real-time world that falls behind its schedule (here stopped for 1.5 s
// with SIGSTOP, as a starved or stalled host would) slips its schedule instead of publishing
// the missed ticks back to back with no time left to answer them. Before, every one of those
// 60 ticks (1.5 s at 2x the wall clock, 50 ms ticks) was late and its commands dropped — with
// 24 robots on two cores the world never caught up and no robot ever moved. Now the robots
// answer each tick in its own window: the stop costs one slipped tick and no late one, and the
// summary says how far the schedule slipped.
TEST(Robustness, AWorldThatFallsBehindSlipsItsSchedule) {
  const int domain = test_domain(116);
  const std::string d = std::to_string(domain);
  const fs::path out = fresh_dir("binn-slip");
  const std::string scenario = slow_swap(out, "slow-swap.yaml", 60);
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario, "--domain", d, "--real-time", "2", "--out", (out / "run").string()},
                                   out / "world.log");
  const pid_t r1 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r1", "--domain", d}, out / "r1.log");
  const pid_t r2 = spawn_logged({BINN_ROBOT_EXE, scenario, "--id", "r2", "--domain", d}, out / "r2.log");
  ASSERT_GT(world, 0);
  ASSERT_GT(r1, 0);
  ASSERT_GT(r2, 0);
  ASSERT_EQ(ticks_pass(domain, 20), 0) << slurp(out / "world.log");
  ASSERT_EQ(kill(world, SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(kill(world, SIGCONT), 0);
  EXPECT_EQ(wait_exit(world, std::chrono::seconds(120)), 0) << slurp(out / "world.log");
  EXPECT_EQ(wait_exit(r1, std::chrono::seconds(20)), 0) << slurp(out / "r1.log");
  EXPECT_EQ(wait_exit(r2, std::chrono::seconds(20)), 0) << slurp(out / "r2.log");
  const auto j = read_json(out / "run" / "summary.json");
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(1);
  EXPECT_GE(j.at("slipped_ticks").get<int>(), 1);
  EXPECT_GE(j.at("slip_s").get<double>(), 1.4) << "the stop, at least";
  EXPECT_LE(j.at("late_ticks").get<int>(), 2) << "the ticks after the stop were answered in their own windows";
  EXPECT_NE(slurp(out / "world.log").find("behind the wall clock; the schedule slips"), std::string::npos);
}

// Issue 21, target 4: the world relays each tick's intents as one set (binn/world/intents). In
// real time a coordinating robot whose intent has not come by three quarters of the tick's
// window (here b, stopped for 1 s with SIGSTOP, as a starved process would be) is left out of
// the set: the others decide without it — a fixed obstacle on its last known way — and answer
// in time (without that rule every robot at rest would wait for it and be late with it), and
// it coordinates again once it speaks. A stranger's intents as robot a are not relayed, and a
// stranger's intent set is not taken. Test number 109: mapf.room-32-32-4.k8.reproducible's,
// which runs alone (RUN_SERIAL), so the two never share the domain at once.
TEST(Robustness, ACoordinatingRobotThatStallsIsDecidedAroundAndStrangersIntentsAreNotRelayed) {
  namespace m = binn::msg;
  const int domain = test_domain(109);
  const std::string d = std::to_string(domain);
  const fs::path out = fresh_dir("binn-stalled-peer");
  const fs::path scenario = out / "stall.yaml";
  // a and c are on their goals after a second and decide every tick from then on; b crosses
  // the room at 0.5 m/s (16 s). (Lattice nodes at whole metres.)
  std::ofstream(scenario) << "name: stalled-peer\nworld: {width: 10, height: 4, resolution: 1.0}\ntime: {dt: 0.05, max: 60}\n"
                             "targets:\n  - {id: ta, at: [2, 1]}\n  - {id: tb, at: [9, 2]}\n  - {id: tc, at: [2, 3]}\n"
                             "robots:\n  - {id: a, radius: 0.3, start: [1, 1], target: ta, speed: 1.0}\n"
                             "  - {id: b, radius: 0.3, start: [1, 2], target: tb, speed: 0.5}\n"
                             "  - {id: c, radius: 0.3, start: [1, 3], target: tc, speed: 1.0}\n"
                             "success: {reach: all, max_collisions: 0}\n";
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario.string(), "--domain", d, "--real-time", "1", "--out", (out / "run").string()},
                                   out / "world.log");
  std::map<std::string, pid_t> robots;
  for (const char* id : {"a", "b", "c"}) robots[id] = spawn_logged({BINN_ROBOT_EXE, scenario.string(), "--id", id, "--domain", d}, out / (std::string(id) + ".log"));
  ASSERT_GT(world, 0);
  for (const auto& [id, pid] : robots) ASSERT_GT(pid, 0) << id;
  {
    binn::dds::Participant p(domain);
    binn::dds::Reader<m::ClockTick> clock(p, "binn/clock");
    binn::dds::Writer<m::Intent> intent(p, "binn/robot/intent");
    binn::dds::Writer<m::IntentSet> set(p, "binn/world/intents");
    ASSERT_EQ(ticks_pass(domain, 60), 0) << slurp(out / "world.log");  // 3 s: a and c on their goals
    ASSERT_EQ(kill(robots["b"], SIGSTOP), 0);
    std::this_thread::sleep_for(std::chrono::seconds(1));
    ASSERT_EQ(kill(robots["b"], SIGCONT), 0);
    ASSERT_TRUE(intent.wait_for_readers(1, std::chrono::seconds(10)));
    ASSERT_TRUE(set.wait_for_readers(3, std::chrono::seconds(10)));
    // For 1 s: an intent as a for the tick, and a set of the next tick that moves nobody.
    for (int i = 0; i < 100; ++i) {
      std::uint64_t latest = 0;
      for (const auto& t : clock.take()) latest = t.tick();
      m::Intent fake;
      fake.robot_id("a");
      fake.tick(latest);
      fake.at_rest(true);
      intent.write(fake);
      m::IntentSet forged;
      forged.tick(latest + 1);
      forged.complete(true);
      forged.intents().push_back(fake);
      set.write(forged);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  EXPECT_EQ(wait_exit(world, std::chrono::seconds(120)), 0) << slurp(out / "world.log");
  for (const auto& [id, pid] : robots) EXPECT_EQ(wait_exit(pid, std::chrono::seconds(20)), 0) << slurp(out / (id + ".log"));
  const auto j = read_json(out / "run" / "summary.json");
  EXPECT_TRUE(j.at("success").get<bool>()) << j.dump(1);
  EXPECT_EQ(j.at("collisions").size(), 0u);
  const auto& late = j.at("late_by_robot");
  EXPECT_GE(late.value("b", 0), 10) << "b stopped for 20 ticks: " << late.dump();
  EXPECT_LE(late.value("a", 0), 3) << "a decided without b, in time: " << late.dump();
  EXPECT_LE(late.value("c", 0), 3) << "c decided without b, in time: " << late.dump();
  EXPECT_GE(j.at("partial_intent_sets").get<int>(), 10);
  const std::string wl = slurp(out / "world.log"), al = slurp(out / "a.log"), cl = slurp(out / "c.log");
  EXPECT_NE(wl.find("relayed the intents of 2 of 3 coordinating robots"), std::string::npos) << wl;
  EXPECT_NE(wl.find("not relaying intents as robot 'a' from writer"), std::string::npos) << wl;
  for (const std::string& log : {al, cl}) {
    EXPECT_NE(log.find("no intent from peer b"), std::string::npos) << log;
    EXPECT_NE(log.find("peer b coordinates again"), std::string::npos) << log;
    EXPECT_NE(log.find("ignoring binn/world/intents from writer"), std::string::npos) << log;
  }
}

// Issue 19: a planner that breaks a car's motion rule fails the run. Against a real binn-world,
// this test plays the car with a planner on the plain lattice: every tick it commands the cell
// beside it (a sideways step, which the 8-neighbour lattice allows and no car can make). The
// world refuses every such command, holds the body (it never moves sideways), counts them, and
// the run fails: the check `primitives_only` fails with the count (a world that drove whatever
// it was commanded, or picked a primitive of its own, would pass it). Test number 115.
TEST(Robustness, ACarCommandedOffItsMotionPrimitivesFailsTheRun) {
  namespace m = binn::msg;
  const int domain = test_domain(115);
  const fs::path out = fresh_dir("binn-car-rule");
  const fs::path scenario = out / "car.yaml";
  std::ofstream(scenario) << "name: car-rule\nworld: {width: 12, height: 9, resolution: 0.25}\ntime: {dt: 0.05, max: 1.5}\n"
                             "targets:\n  - {id: bay, at: [9.5, 6.5, 90]}\n"
                             "robots:\n  - {id: car, kind: car, footprint: [1.0, 0.5], turning_radius: 1.9, start: [2.0, 2.0, 0], "
                             "target: bay, speed: 1.0}\n"
                             "expect:\n  - {robot: car, primitives_only: true}\n";
  const pid_t world = spawn_logged({BINN_WORLD_EXE, scenario.string(), "--domain", std::to_string(domain), "--out", (out / "run").string()},
                                   out / "world.log");
  ASSERT_GT(world, 0);
  int commanded = 0;
  {
    binn::dds::Participant p(domain);
    binn::dds::Reader<m::ClockTick> clock(p, "binn/clock");
    binn::dds::Reader<m::RobotPose> poses(p, "binn/world/robot_pose");
    binn::dds::Writer<m::Command> cmd(p, "binn/robot/command");
    binn::dds::Writer<m::RobotState> state(p, "binn/robot/state");
    binn::dds::Reader<m::RunSummary> summary(p, "binn/world/summary");
    m::RobotState hello;
    hello.robot_id("car");
    hello.kind("car");
    hello.footprint(binn::dds::to_wire(binn::lattice::rectangle(-0.5, -0.25, 0.5, 0.25)));
    hello.pose().x(2.0);
    hello.pose().y(2.0);
    ASSERT_TRUE(state.wait_for_readers(1, std::chrono::seconds(30))) << slurp(out / "world.log");
    // Hello until the first tick (volatile: a hello before the world's reader matched is lost).
    const auto t0 = Clock::now();
    while (!clock.wait(std::chrono::milliseconds(100)) && Clock::now() - t0 < std::chrono::seconds(30)) state.write(hello);
    std::map<std::uint64_t, m::RobotPose> pose_of_tick;
    for (auto last = Clock::now(); Clock::now() - last < std::chrono::seconds(10) && summary.take().empty();) {
      for (const auto& q : poses.take()) pose_of_tick[q.tick()] = q;
      for (const auto& t : clock.take()) {
        // This tick's pose (published before it), then the sideways command.
        const auto until = Clock::now() + std::chrono::seconds(5);
        while (!pose_of_tick.count(t.tick()) && Clock::now() < until) {
          poses.wait(std::chrono::milliseconds(5));
          for (const auto& q : poses.take()) pose_of_tick[q.tick()] = q;
        }
        ASSERT_TRUE(pose_of_tick.count(t.tick())) << "no pose of tick " << t.tick();
        const auto& at = pose_of_tick[t.tick()].pose();
        m::Command c;
        c.robot_id("car");
        c.tick(t.tick());
        c.next().x(std::round(at.x() / 0.25) * 0.25);
        c.next().y(std::round(at.y() / 0.25) * 0.25 + 0.25);  // the cell to its left, facing as it does
        c.next().theta(0.0);
        cmd.write(c);
        ++commanded;
        last = Clock::now();
      }
      clock.wait(std::chrono::milliseconds(50));
    }
  }
  EXPECT_EQ(wait_exit(world, std::chrono::seconds(60)), 1) << slurp(out / "world.log");
  const std::string log = slurp(out / "world.log");
  EXPECT_NE(log.find("refused a command of 'car' to (2.000, 2.250, 0.0°): not one of its motion primitives from its body's node at "
                     "(2.000, 2.000, 0.0°); it holds"),
            std::string::npos)
      << log;
  const auto j = read_json(out / "run" / "summary.json");
  EXPECT_FALSE(j.at("success").get<bool>());
  ASSERT_GT(commanded, 20);
  EXPECT_EQ(j.at("refused_commands").at("car").get<int>(), commanded) << "every command refused";
  bool checked = false;
  for (const auto& c : j.at("checks"))
    if (c.at("check").get<std::string>().find("commanded only its motion primitives") != std::string::npos) {
      checked = true;
      EXPECT_EQ(c.at("status"), "failed") << c.dump();
      EXPECT_NE(c.at("measured").get<std::string>().find(std::to_string(commanded) + " command(s) not a motion primitive"), std::string::npos)
          << c.dump();
    }
  EXPECT_TRUE(checked) << j.dump(1);
  for (const auto& q : j.at("trajectories").at("car")) EXPECT_NEAR(q[2].get<double>(), 2.0, 1e-3) << "never sideways";
}

}  // namespace
