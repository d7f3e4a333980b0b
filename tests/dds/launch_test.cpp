// `binn launch` end to end over DDS; every test on its own domain id (test_domain.hpp: 23-29, 46,
// 32, 34-39, 49, 1).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "binn/service/landscape.hpp"
#include "observer.hpp"
#include "processes.hpp"

namespace {

using namespace binn_test;
namespace fs = std::filesystem;

TEST(Launch, TwoRobotsSwapEndsOfARoomWithoutCollision) {
  const auto out = fresh_dir("binn-launch-swap");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(34) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("every robot reached its target without collision"), std::string::npos) << r.out;
  std::ifstream f(out / "summary.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("collisions").size(), 0u);
  EXPECT_EQ(j.at("reached").size(), 2u);
  EXPECT_EQ(j.at("ended").get<std::string>(), "every robot reached its target");
  EXPECT_FALSE(j.contains("stopped_by"));
  // They really had to pass each other: their tracks cross x = 3 and they stayed apart.
  const auto& a = j.at("trajectories").at("r1");
  const auto& b = j.at("trajectories").at("r2");
  double closest = 1e9;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    closest = std::min(closest, std::hypot(a[i][1].get<double>() - b[i][1].get<double>(),
                                           a[i][2].get<double>() - b[i][2].get<double>()));
  EXPECT_GT(closest, 0.5) << "two 0.25 m discs";
  EXPECT_GT(a.back()[1].get<double>(), 4.0);
  EXPECT_LT(b.back()[1].get<double>(), 2.0);
  EXPECT_FALSE(services_left(test_domain(34))) << "the launcher left a service running";
}

// binn launch --record (issue 17): the run folder's recording.jsonl holds every sample the
// world and the robots wrote, each topic in order: a clock tick for every tick of the run, one
// after another (the world waits for the recorder before tick 0: binn-world --observers 1);
// for each robot a pose for every tick, equal to summary.json's trajectory at that tick (the
// world's own record of the bodies); the robots' states, commands and the summary; and
// binn echo --from prints one topic of it.
TEST(Launch, RecordingHoldsEverySampleInOrder) {
  const auto out = fresh_dir("binn-launch-record");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(49) + " --out " +
                       out.string() + " --record");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("recording every topic to"), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  const auto ticks = summary.at("ticks").get<std::uint64_t>();
  std::ifstream in(out / "recording.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(nlohmann::json::parse(line).at("binn_recording"), 1);
  std::vector<std::uint64_t> clock;
  std::map<std::string, std::vector<std::uint64_t>> pose_ticks, command_ticks;
  std::map<std::string, int> states;
  int summaries = 0;
  double last_t = 0;
  while (std::getline(in, line)) {
    const auto rec = nlohmann::json::parse(line);
    const double t = rec.at("t").get<double>();
    EXPECT_GE(t, last_t) << "arrival times in order";
    last_t = t;
    const std::string topic = rec.at("topic").get<std::string>();
    const auto& s = rec.at("sample");
    if (topic == "binn/clock") {
      clock.push_back(s.at("tick").get<std::uint64_t>());
    } else if (topic == "binn/world/robot_pose") {
      const std::string id = s.at("robot_id").get<std::string>();
      const auto k = s.at("tick").get<std::uint64_t>();
      pose_ticks[id].push_back(k);
      const auto& traj = summary.at("trajectories").at(id);
      ASSERT_LT(k, traj.size());
      EXPECT_NEAR(s.at("pose").at("x").get<double>(), traj[k][1].get<double>(), 1e-9) << id << " tick " << k;
      EXPECT_NEAR(s.at("pose").at("y").get<double>(), traj[k][2].get<double>(), 1e-9) << id << " tick " << k;
    } else if (topic == "binn/robot/command") {
      command_ticks[s.at("robot_id").get<std::string>()].push_back(s.at("tick").get<std::uint64_t>());
    } else if (topic == "binn/robot/state") {
      ++states[s.at("robot_id").get<std::string>()];
    } else if (topic == "binn/world/summary") {
      ++summaries;
      EXPECT_TRUE(s.at("success").get<bool>());
    }
  }
  ASSERT_EQ(clock.size(), ticks) << "a clock tick for every tick";
  for (std::size_t i = 0; i < clock.size(); ++i) ASSERT_EQ(clock[i], i) << "ticks in order, none missing";
  for (const char* id : {"r1", "r2"}) {
    ASSERT_EQ(pose_ticks[id].size(), ticks + 1) << id << ": a pose for every tick, and the last one after it";
    for (std::size_t i = 0; i <= ticks; ++i) ASSERT_EQ(pose_ticks[id][i], i) << id;
    EXPECT_GE(states[id], 2) << id << ": its states (the first, on change, the last)";
    ASSERT_FALSE(command_ticks[id].empty()) << id;
    for (std::size_t i = 1; i < command_ticks[id].size(); ++i) EXPECT_LT(command_ticks[id][i - 1], command_ticks[id][i]) << id;
  }
  EXPECT_EQ(summaries, 1);
  const auto [code, text] = run_shell(std::string(BINN_EXE) + " echo --from " + out.string() + " binn/clock --field tick 2>&1");
  EXPECT_EQ(code, 0) << text;
  std::string expected;
  for (std::uint64_t k = 0; k < ticks; ++k) expected += std::to_string(k) + "\n";
  EXPECT_EQ(text, expected);
  EXPECT_FALSE(services_left(test_domain(49))) << "the launcher left a service running";
}

// Wrappers that put the robots' ends before the world's, as in the real case where the world
// still waits for its last acknowledgements (not a race): the robot script runs the real
// binn-robot, notes its own pid in `dir`, then runs `then` (its exit status is $rc); the world
// script runs the real binn-world and ends with its exit status only once the launcher has
// reaped `robots` robot scripts. Installed as BINN_ROBOT_EXE and BINN_WORLD_EXE; returns the
// robot script's path (a test may rewrite it).
fs::path robots_end_before_the_world(const fs::path& dir, int robots, const std::string& then) {
  const fs::path robot = dir / "robot-then.sh", world = dir / "world-until-robots-reaped.sh";
  std::ofstream(robot) << "#!/bin/sh\nulimit -c 0\n'" << BINN_ROBOT_EXE << "' \"$@\"\nrc=$?\n"
                       << "echo $$ > \"" << dir.string() << "/robot-$$.pid\"\n" << then << "\n";
  std::ofstream(world) << "#!/bin/sh\n'" << BINN_WORLD_EXE << "' \"$@\"\nrc=$?\n"
                       << "for i in $(seq 600); do\n"
                       << "  left=0; n=0\n"
                       << "  for f in '" << dir.string() << "'/robot-*.pid; do [ -f \"$f\" ] || continue; n=$((n+1));"
                       << " [ -e /proc/$(cat \"$f\") ] && left=1; done\n"
                       << "  [ $n -eq " << robots << " ] && [ $left -eq 0 ] && exit $rc\n  sleep 0.1\ndone\nexit 99\n";
  fs::permissions(robot, fs::perms::owner_all);
  fs::permissions(world, fs::perms::owner_all);
  ::setenv("BINN_ROBOT_EXE", robot.c_str(), 1);
  ::setenv("BINN_WORLD_EXE", world.c_str(), 1);
  return robot;
}

// A robot that fails after the run's end (Fast DDS 2.9.1 can abort in its own teardown when
// many participants leave at once, while the world still waits for its last acknowledgements)
// leaves the run's verdict as the world gave it; the launcher names it. The robot here is the
// real binn-robot, then SIGABRT once it has ended by itself.
TEST(Launch, RobotFailingAfterTheEndLeavesTheVerdict) {
  const auto out = fresh_dir("binn-launch-abort-after-end");
  const fs::path robot = robots_end_before_the_world(out, 2, "[ $rc -eq 0 ] || exit $rc\nkill -ABRT $$");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(25) + " --out " + (out / "run").string());
  ::unsetenv("BINN_WORLD_EXE");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("robot 'r1' ended with signal 6 (Aborted) after the run's end"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("robot 'r2' ended with signal 6 (Aborted) after the run's end"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 robot process(es) failed after the run's end"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("binn launch: success"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "run" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "run" / "summary.json.part"));
  // A robot failing at its start is a crash before the end: the run fails and says who.
  std::ofstream(robot) << "#!/bin/sh\nulimit -c 0\nkill -ABRT $$\n";
  const Result c = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(25) + " --out " + (out / "crash").string());
  ::unsetenv("BINN_ROBOT_EXE");
  EXPECT_EQ(c.code, 1) << c.out;
  EXPECT_NE(c.out.find("failed (signal 6 (Aborted)) before the run's end; stopping the run"), std::string::npos) << c.out;
  EXPECT_FALSE(services_left(test_domain(25))) << "the launcher left a service running";
}

// Lockstep: two runs of one scenario are the same run (trajectories equal to the last bit),
// also when the robots step their lattices with two threads (--robot-threads 2).
TEST(Launch, LockstepRunsAreReproducible) {
  nlohmann::json runs[3];
  for (int i = 0; i < 3; ++i) {
    const auto out = fresh_dir("binn-launch-det" + std::to_string(i));
    const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(37) + " --out " + out.string() +
                         (i == 2 ? " --robot-threads 2" : ""));
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find(i == 2 ? "robot r1: 25x17 lattice, model shunting, 2 threads" : "robot r1: 25x17 lattice, model shunting, 1 thread,"),
              std::string::npos)
        << r.out;
    runs[i] = read_json(out / "summary.json");
  }
  EXPECT_EQ(runs[0].at("late_ticks"), 0);
  EXPECT_EQ(runs[0].at("ticks"), runs[1].at("ticks"));
  EXPECT_EQ(runs[0].at("trajectories"), runs[1].at("trajectories"));
  EXPECT_EQ(runs[0].at("trajectories"), runs[2].at("trajectories")) << "two threads per robot: the same run";
}

// The arm as a robot of the world (figs. 3.9/3.10): binn-robot plans in its joint lattice and
// sends joint torques, binn-world's Box2D arm moves by them. It turns back from the disc that
// appears, reaches target 1 without collision, tracks its reference (the tracking log), and
// two runs are the same run.
TEST(Launch, ArmTracksItsPlanByJointTorquesReproducibly) {
  nlohmann::json runs[2];
  fs::path out;
  for (int i = 0; i < 2; ++i) {
    out = fresh_dir("binn-launch-arm" + std::to_string(i));
    const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/fig3_9_arm_sudden_obstacle.yaml --domain " + domain_arg(24) + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.out;
    runs[i] = read_json(out / "summary.json");
  }
  const auto& j = runs[0];
  EXPECT_EQ(j.at("collisions").size(), 0u);
  ASSERT_EQ(j.at("catches").size(), 1u);
  EXPECT_EQ(j.at("catches")[0].at("target"), "target1");
  ASSERT_EQ(j.at("events").size(), 1u);
  EXPECT_EQ(runs[0].at("joints"), runs[1].at("joints"));
  // The shoulder went the long way round: below 0 first (toward target 2), then up past 180°.
  double lo = 1e9, hi = -1e9;
  for (const auto& q : j.at("joints").at("arm")) lo = std::min(lo, q[1].get<double>()), hi = std::max(hi, q[1].get<double>());
  EXPECT_LT(lo, 0.35) << "it first headed for the wrap-around";
  EXPECT_GT(hi, M_PI) << "then round the other way";
  // The log: q_d vs q each tick, torques from the controller; after the first second the
  // error stays small (RMS < 0.06 rad) and the torques are not zero.
  std::ifstream log(out / "arm-arm.csv");
  std::string line;
  std::getline(log, line);
  ASSERT_EQ(line.rfind("t,q1_d,q2_d,q1,q2,", 0), 0u) << line;
  double sq = 0, tau = 0;
  int n = 0;
  while (std::getline(log, line)) {
    double v[15];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3],
                          &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12], &v[13], &v[14]), 15) << line;
    if (v[0] < 1.0) continue;
    sq += (v[1] - v[3]) * (v[1] - v[3]) + (v[2] - v[4]) * (v[2] - v[4]);
    tau += std::abs(v[9]) + std::abs(v[10]);
    ++n;
  }
  ASSERT_GT(n, 500);
  EXPECT_LT(std::sqrt(sq / n), 0.06);
  EXPECT_GT(tau / n, 0.5) << "N m per tick on average";
  EXPECT_FALSE(services_left(test_domain(24)));
}

// Thesis fig. 4.6: four holonomic robots (x, y, θ lattices), five processes over DDS, each
// robot treating the other three as moving obstacles: all four arrive, facing their target
// headings, with zero collisions, and they did have to avoid each other in the middle.
TEST(Launch, Fig4_6_FourHolonomicRobotsCrossWithoutCollision) {
  const auto out = fresh_dir("binn-launch-fig4_6");
  const Result r =
      run("launch " + std::string(BINN_SCENARIOS) + "/fig4_6_four_robots.yaml --domain " + domain_arg(39) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(out / "summary.json");
  EXPECT_TRUE(j.at("success").get<bool>());
  EXPECT_EQ(j.at("collisions").size(), 0u);
  EXPECT_EQ(j.at("reached").size(), 4u);
  const auto& t = j.at("trajectories");
  double closest = 1e9;
  for (const char* a : {"r1", "r2", "r3", "r4"})
    for (const char* b : {"r1", "r2", "r3", "r4"}) {
      if (std::string(a) >= b) continue;
      for (std::size_t k = 0; k < std::min(t.at(a).size(), t.at(b).size()); ++k)
        closest = std::min(closest, std::hypot(t.at(a)[k][1].get<double>() - t.at(b)[k][1].get<double>(),
                                               t.at(a)[k][2].get<double>() - t.at(b)[k][2].get<double>()));
    }
  EXPECT_LT(closest, 6.0) << "the robots met (their straight lines cross in the middle)";
  EXPECT_GT(closest, 0.8) << "2 x 0.8 m bodies never overlapped";
  // The run folder's pictures: the trajectories, and each robot's landscape every 100 ticks.
  EXPECT_TRUE(std::filesystem::exists(out / "scenario.yaml"));
  EXPECT_GT(std::filesystem::file_size(out / "trajectories.png"), 10000u);
  EXPECT_GT(std::filesystem::file_size(out / "trajectories.svg"), 10000u);
  const auto ticks = j.at("ticks").get<long long>();
  for (const char* id : {"r1", "r2", "r3", "r4"})
    for (long long k = 0; k < ticks; k += 100) {
      char name[64];
      std::snprintf(name, sizeof name, "landscape-%s-%06lld", id, k);
      EXPECT_TRUE(std::filesystem::exists(out / (std::string(name) + ".csv"))) << name;
      EXPECT_TRUE(std::filesystem::exists(out / (std::string(name) + ".png"))) << name;
    }
  EXPECT_NE(r.out.find("binn launch: pictures: " + (out / "trajectories.png").string()), std::string::npos) << r.out;
  EXPECT_FALSE(services_left(test_domain(39)));
}

// Real-time mode: the world paces the ticks on the wall clock (here 4x), so a run can never
// take less wall time than its simulated time / 4; the robots keep up and still arrive.
TEST(Launch, RealTimeModePacesTicksOnTheWallClock) {
  const auto out = fresh_dir("binn-launch-realtime");
  const Result r =
      run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(38) + " --real-time 4 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("real-time mode, 4x the wall clock"), std::string::npos) << r.out;
  const auto j = read_json(out / "summary.json");
  EXPECT_EQ(j.at("mode"), "real-time");
  EXPECT_TRUE(j.at("success").get<bool>());
  const double sim = j.at("time").get<double>(), wall = j.at("wall_s").get<double>();
  EXPECT_GE(wall, 0.99 * sim / 4) << "ticks came no faster than the clock allows";
  EXPECT_GT(sim, 3.0) << "the robots needed a few seconds to swap";
  EXPECT_FALSE(services_left(test_domain(38)));
}

// Landscape slices (best effort, every 10 ticks by default): a viewer subscribed during a run
// gets each robot's activity plane, sized like its lattice, highest at its target's cell.
// Lockstep, not slowed down: the run starts only once the viewer (binn echo) says both robots'
// landscape writers matched (its "2 writer(s) matched" line; the world waits for this test's
// observer, binn launch --observers 1, which joins only then), so no slice is written before
// the viewer hears it.
TEST(Launch, RobotsPublishTheirLandscapeSlices) {
  const fs::path dir = fresh_dir("binn-landscape-viewer");
  const fs::path echo_log = dir / "echo.log";
  const std::string echo = std::string(BINN_EXE) + " echo binn/robot/landscape --domain " + domain_arg(32) + " --count 4 --timeout 90 2>" +
                           echo_log.string();
  FILE* viewer = popen(echo.c_str(), "r");
  ASSERT_NE(viewer, nullptr);
  const pid_t launch = spawn_logged({BINN_EXE, "launch", std::string(BINN_SCENARIOS) + "/swap.yaml", "--domain", domain_arg(32),
                                     "--observers", "1"},
                                    dir / "launch.log");
  ASSERT_GT(launch, 0);
  ASSERT_GE(wait_for_log(echo_log, "echo: binn/robot/landscape: 2 writer(s) matched", std::chrono::seconds(60)), 0)
      << slurp(echo_log) << slurp(dir / "launch.log");
  // binn launch --observers 1: the world, its robots ready, says it waits for the observer
  // and does not tick until it joins; the observer then gets tick 0.
  ASSERT_GE(wait_for_log(dir / "launch.log", "world: every robot ready; waiting for 1 observer(s) before tick 0", std::chrono::seconds(60)), 0)
      << slurp(dir / "launch.log");
  {
    RunObserver observer(test_domain(32));
    EXPECT_EQ(wait_exit(launch, std::chrono::seconds(120)), 0) << slurp(dir / "launch.log");
    EXPECT_EQ(observer.first(), std::optional<std::uint64_t>(0)) << "the observer missed the run's first ticks";
  }
  std::vector<nlohmann::json> slices;
  char buf[1 << 16];
  std::string line;
  while (std::fgets(buf, sizeof buf, viewer)) {
    line += buf;
    if (!line.empty() && line.back() == '\n') {
      slices.push_back(nlohmann::json::parse(line));
      line.clear();
    }
  }
  pclose(viewer);
  ASSERT_EQ(slices.size(), 4u);
  for (const auto& s : slices) {
    // swap.yaml: 6 m x 4 m at 0.25 m: 25 x 17 cells; east target (5, 2) = cell (20, 8), west (1, 2) = (4, 8).
    ASSERT_EQ(s.at("width"), 25);
    ASSERT_EQ(s.at("height"), 17);
    const auto& a = s.at("activity");
    ASSERT_EQ(a.size(), 25u * 17u);
    EXPECT_EQ(s.at("tick").get<int>() % 10, 0);
    const std::size_t target = s.at("robot_id") == "r1" ? 8 * 25 + 20 : 8 * 25 + 4;
    std::size_t best = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].get<double>() > a[best].get<double>()) best = i;
    EXPECT_EQ(best, target) << s.at("robot_id") << " tick " << s.at("tick");
  }
}

// A holonomic robot's published landscape (x, y, θ: 22 × 22 × 24 in fig. 4.2) is the maximum
// over θ, as its snapshots are (issue 17: binn view shows it): every slice recorded at a tick
// with a snapshot equals that snapshot (the snapshot's 6 significant digits); the robot's own
// θ-plane differs from it at the start (test number 1).
TEST(Launch, APublishedLandscapeIsTheMaximumOverHeading) {
  const auto out = fresh_dir("binn-launch-maxtheta");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/fig4_2_dead_end.yaml --domain " + domain_arg(1) +
                       " --record --snapshot-every 10 --out " + out.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  const Result rec = run("echo --from " + out.string() + " binn/robot/landscape 2>&1");
  ASSERT_EQ(rec.code, 0) << rec.out;
  std::istringstream lines(rec.out);
  std::string line;
  int compared = 0;
  while (std::getline(lines, line)) {
    const auto s = nlohmann::json::parse(line);
    const long long tick = s.at("tick").get<long long>();
    const fs::path snap = out / binn::service::landscape_file_name(s.at("robot_id").get<std::string>(), tick);
    if (!fs::exists(snap)) continue;
    const auto l = binn::service::read_landscape(snap.string());
    const auto& a = s.at("activity");
    ASSERT_EQ(a.size(), l.activity.size()) << snap;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double x = a[i].get<double>(), y = l.activity[i];
      // (1e-44: the slice is float, whose subnormals are 1.4e-45 apart.)
      ASSERT_LE(std::abs(x - y), 1e-5 * std::max(std::abs(x), std::abs(y)) + 1e-44) << snap << " cell " << i;
    }
    ++compared;
  }
  EXPECT_GE(compared, 10) << rec.out.substr(0, 2000);
}

// A box sweeping back and forth across the robot's way (binn/world/obstacles, a kinematic
// body in Box2D): the robot swerves off its straight line around it and arrives, no collision.
TEST(Launch, RobotSwervesAroundAMovingObstacle) {
  const auto out = fresh_dir("binn-launch-mover");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/moving_obstacle.yaml --domain " + domain_arg(28) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(out / "summary.json");
  EXPECT_EQ(j.at("collisions").size(), 0u);
  double swerve = 0, closest = 1e9;
  for (const auto& p : j.at("trajectories").at("r1")) {
    const double t = p[0].get<double>(), x = p[1].get<double>(), y = p[2].get<double>();
    swerve = std::max(swerve, std::abs(y - 3.0));
    // The box's centre: x = 5, y back and forth over [0.8, 5.2] at 0.5 m/s (the scenario).
    double s = std::fmod(0.5 * t, 8.8);
    if (s > 4.4) s = 8.8 - s;
    closest = std::min(closest, std::hypot(x - 5.0, y - (0.8 + s)));
  }
  EXPECT_GT(swerve, 0.5) << "off the straight line y = 3";
  EXPECT_LT(closest, 1.5) << "they met";
  EXPECT_GT(closest, 0.25 + 0.5) << "and the robot's disc stayed off the 1 m box";
}

// A target on a route (binn/world/targets every tick): the robot catches it where it has gone.
TEST(Launch, RobotCatchesATargetOnARoute) {
  const auto out = fresh_dir("binn-launch-runner");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/moving_target.yaml --domain " + domain_arg(27) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(out / "summary.json");
  const auto& last = j.at("trajectories").at("r1").back();
  const double t = last[0].get<double>(), target_y = 1.0 + 0.3 * t;  // (8, 1) -> (8, 5) at 0.3 m/s
  EXPECT_GT(target_y, 2.5) << "the target had moved well away from its start when caught";
  EXPECT_NEAR(last[1].get<double>(), 8.0, 0.4);
  EXPECT_NEAR(last[2].get<double>(), target_y, 0.4) << "caught where the target was then, at t = " << t;
}

// A car (x, y, θ lattice on its six primitives) drives around an island to its bay and
// arrives facing north. Its motion is a car's: never sideways, never tighter than its
// minimum turning radius (1.9 m).
TEST(Launch, CarReachesItsBayOnPrimitiveMotionOnly) {
  const auto out = fresh_dir("binn-launch-car");
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/car_park.yaml --domain " + domain_arg(26) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(out / "summary.json");
  EXPECT_EQ(j.at("collisions").size(), 0u);
  const auto& t = j.at("trajectories").at("car");
  double sideways = 0, tightest = 1e9, travelled = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double dx = t[k][1].get<double>() - t[k - 1][1].get<double>(), dy = t[k][2].get<double>() - t[k - 1][2].get<double>();
    const double th = t[k - 1][3].get<double>(), ds = std::hypot(dx, dy);
    const double dth = std::abs(std::remainder(t[k][3].get<double>() - th, 2 * M_PI));
    sideways = std::max(sideways, std::abs(-dx * std::sin(th) + dy * std::cos(th)));
    if (dth > 1e-6) tightest = std::min(tightest, ds / dth);
    travelled += ds;
  }
  EXPECT_LT(sideways, 1e-3) << "m per tick perpendicular to the heading";
  EXPECT_GT(tightest, 1.9 * 0.99) << "turning radius";
  EXPECT_GT(travelled, 9.0);
  EXPECT_NEAR(std::remainder(t.back()[3].get<double>() - M_PI / 2, 2 * M_PI), 0.0, M_PI / 24) << "facing north";
}

// binn/robot/state goes out on a status change, every --state-every ticks (10) and at the end,
// not every tick (it fanned out to every peer and cost half the tick round trip): a viewer
// sees each robot's first state, its states at multiples of 10, its changes, and its last.
TEST(Launch, RobotStatesOnChangeEveryTenTicksAndAtTheEnd) {
  const auto out = fresh_dir("binn-launch-states");
  const pid_t viewer = spawn_logged({BINN_EXE, "echo", "binn/robot/state", "--domain", domain_arg(29)}, out / "states.jsonl");
  ASSERT_GT(viewer, 0);
  ASSERT_GE(wait_for_log(out / "states.jsonl", "listening on", std::chrono::seconds(30)), 0.0);
  const Result r = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(29) + " --out " + (out / "run").string());
  ASSERT_EQ(r.code, 0) << r.out;
  kill(viewer, SIGTERM);
  EXPECT_EQ(wait_exit(viewer, std::chrono::seconds(10)), 0);
  const auto j = read_json(out / "run" / "summary.json");
  const int ticks = j.at("ticks").get<int>();
  std::map<std::string, std::vector<std::pair<int, std::string>>> seen;  // robot -> (tick, status)
  std::ifstream f(out / "states.jsonl");
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto st = nlohmann::json::parse(line);
    seen[st.at("robot_id").get<std::string>()].emplace_back(st.at("tick").get<int>(), st.at("status").dump());
  }
  for (const char* id : {"r1", "r2"}) {
    const auto& v = seen[id];
    ASSERT_GE(v.size(), 3u) << id;
    EXPECT_LT(v.size(), static_cast<std::size_t>(ticks) / 4) << id << ": not every tick";
    for (std::size_t k = 1; k < v.size(); ++k) {
      if (v[k].first == 0) continue;  // hellos before the first tick
      const bool due = v[k].first % 10 == 0, changed = v[k].second != v[k - 1].second, last = k + 1 == v.size();
      EXPECT_TRUE(due || changed || last) << id << " tick " << v[k].first;
    }
    EXPECT_EQ(v.back().first, ticks - 1) << id << ": the last tick's state";
  }
  EXPECT_FALSE(services_left(test_domain(29)));
}

// A run folder that cannot be used is refused before anything starts (exit 2, the folder and
// the reason named); a non-empty one loses nothing unless --force; without --out the run gets
// a fresh folder runs/NAME-YYYYmmdd-HHMMSS, printed. (A read-only folder is refused the same
// way, by a write probe; not tested here: CI runs as root, who may write anywhere.)
TEST(Launch, RunFoldersAreCheckedBeforeAnythingStarts) {
  const auto dir = fresh_dir("binn-launch-run-folders");
  const std::string swap = std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(23);
  std::ofstream(dir / "a-file") << "x";
  Result r = run("launch " + swap + " --out " + (dir / "a-file").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--out " + (dir / "a-file").string() + ": a file, not a folder"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("world + "), std::string::npos) << "nothing may start";
  r = run("launch " + swap + " --out " + (dir / "a-file" / "run").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(": cannot create the folder: "), std::string::npos) << r.out;
  // binn-world by itself too: exit 2 before it joins the domain.
  {
    const std::string w = std::string(BINN_WORLD_EXE) + " " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(23) +
                          " --out " + (dir / "a-file" / "run").string() + " 2>&1";
    FILE* p = popen(w.c_str(), "r");
    std::string wout;
    char wbuf[4096];
    while (std::fgets(wbuf, sizeof wbuf, p)) wout += wbuf;
    const int st = pclose(p);
    EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2) << wout;
    EXPECT_NE(wout.find("world: --out " + (dir / "a-file" / "run").string() + ": cannot create the folder: "), std::string::npos) << wout;
    // --end-fd (binn launch's pipe) must be open: a supervisor's mistake is exit 2, not a run
    // whose end nobody hears.
    const std::string e = std::string(BINN_WORLD_EXE) + " " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(23) +
                          " --end-fd 999 2>&1";
    const auto [ecode, eout] = run_shell(e);
    EXPECT_EQ(ecode, 2) << eout;
    EXPECT_NE(eout.find("--end-fd: 999: not an open file descriptor"), std::string::npos) << eout;
  }
  fs::create_directories(dir / "used");
  std::ofstream(dir / "used" / "old.txt") << "an earlier run";
  r = run("launch " + swap + " --out " + (dir / "used").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--out " + (dir / "used").string() + ": not empty (1 entry, e.g. old.txt; an earlier run's?): choose another folder, "
                       "or --force to empty it"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(fs::exists(dir / "used" / "old.txt")) << "nothing lost";
  EXPECT_FALSE(services_left(test_domain(23)));
  r = run("launch " + swap + " --out " + (dir / "used").string() + " --force");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir / "used" / "old.txt"));
  EXPECT_TRUE(fs::exists(dir / "used" / "summary.json"));
  // No --out: a fresh folder under ./runs, named after the scenario and the time, printed.
  const auto [code, out] = run_shell("cd " + dir.string() + " && " + std::string(BINN_EXE) + " launch " + swap);
  EXPECT_EQ(code, 0) << out;
  const auto at = out.find("binn launch: run folder runs/swap-");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string folder = out.substr(at + 24, out.find('\n', at) - at - 24);
  EXPECT_EQ(folder.size(), std::string("runs/swap-20261216-221500").size()) << folder;
  EXPECT_TRUE(fs::exists(dir / folder / "summary.json")) << folder;
  EXPECT_FALSE(services_left(test_domain(23)));
}

// A run folder on a full disk: a real file system of one page (tmpfs, 4 KiB) in a mount
// namespace of the test's own. The scenario's copy fills it; the robot's landscape snapshots
// and the world's summary.json then fail with ENOSPC. Each failure is an error that names the
// file and the reason, and the launch does not end in success (it used to: exit 0 with a
// 0-byte summary.json). The robots end (exit 3) before the world's process, as they may: no
// summary.json says the run has ended, the world's --end-fd pipe does (the launcher once took
// such a robot's end for a crash before the run's end). Skipped where mount namespaces are
// not permitted.
TEST(Launch, AFullDiskIsAnErrorNotASuccess) {
  if (std::system("unshare -m true > /dev/null 2>&1") != 0) GTEST_SKIP() << "mount namespaces not permitted here";
  const auto dir = fresh_dir("binn-launch-full-disk");
  fs::create_directories(dir / "disk");
  const std::string run_dir = (dir / "disk" / "run").string();
  robots_end_before_the_world(dir, 2, "exit $rc");
  const auto [code, out] = run_shell("unshare -m sh -c 'mount -t tmpfs -o size=4k binn-full " + (dir / "disk").string() + " && " +
                                     std::string(BINN_EXE) + " launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " +
                                     domain_arg(46) + " --snapshot-every 20 --out " + run_dir + "'");
  ::unsetenv("BINN_WORLD_EXE");
  ::unsetenv("BINN_ROBOT_EXE");
  EXPECT_EQ(code, 3) << out;
  EXPECT_NE(out.find("world: cannot write " + run_dir + "/summary.json: No space left on device"), std::string::npos) << out;
  EXPECT_NE(out.find("robot r1: cannot write " + run_dir + "/landscape-r1-000000.csv: No space left on device; no more landscape snapshots"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("launch: binn-world ended with exit 3"), std::string::npos) << "the world's own exit code: " << out;
  EXPECT_NE(out.find("robot 'r1' ended with exit 3 after the run's end"), std::string::npos) << out;
  EXPECT_NE(out.find("robot 'r2' ended with exit 3 after the run's end"), std::string::npos) << out;
  EXPECT_NE(out.find("binn launch: FAILED"), std::string::npos) << out;
  EXPECT_EQ(out.find("binn launch: success"), std::string::npos) << out;
  EXPECT_FALSE(services_left(test_domain(46)));
}

TEST(Launch, BadScenarioIsAUsageErrorAndStartsNothing) {
  const auto file = std::filesystem::temp_directory_path() / "binn-bad-scenario.yaml";
  std::ofstream(file) << "name: bad\nworld: {width: 6, height: 4, resolution: 0.25}\n"
                         "targets:\n  - {id: g, at: [1, 1]}\n"
                         "robots:\n  - {id: r1, start: [1, 1], target: g, speed: 1, colour: red}\n";
  const Result r = run("launch " + file.string() + " --domain " + domain_arg(35));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file.string() + ":6:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unknown key 'colour'"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("world + "), std::string::npos) << "nothing may start";
  EXPECT_FALSE(services_left(test_domain(35)));
  // A thread count out of range: the option named, exit 2, nothing started.
  const Result t = run("launch " + std::string(BINN_SCENARIOS) + "/swap.yaml --domain " + domain_arg(35) + " --robot-threads 0");
  EXPECT_EQ(t.code, 2) << t.out;
  EXPECT_NE(t.out.find("--robot-threads: Value 0 not in range 1 to 64"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("world + "), std::string::npos) << "nothing may start";
  EXPECT_FALSE(services_left(test_domain(35)));
}

}  // namespace
