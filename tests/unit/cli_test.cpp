// `binn plan` as a user runs it: a real process, its exit code, stdout and stderr.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

namespace {

struct Result {
  int code{-1};
  std::string out;     // stdout, then stderr (messages are searched in it)
  std::string std_out;  // stdout alone: the JSON of --json (progress lines go to stderr on a slow host)
};

// `env`: VAR=VALUE words set for the command (through env(1)).
Result run(const std::string& args, const std::string& env = "") {
  static int calls = 0;
  const auto err_file = std::filesystem::temp_directory_path() / ("binn-cli-test-" + std::to_string(getpid()) + "-" + std::to_string(++calls) + ".err");
  const std::string cmd = (env.empty() ? std::string() : "env " + env + " ") + BINN_EXE + " " + args + " 2>" + err_file.string();
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.std_out += buf.data();
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(err_file);
  r.out = r.std_out + std::string(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(err_file);
  return r;
}

const std::string kData = BINN_DATA_DIR;

TEST(Cli, SingleQueryJsonHasTheDocumentedFields) {
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.std_out);
  EXPECT_TRUE(j.at("reached").get<bool>());
  EXPECT_EQ(j.at("steps").get<int>() + 1, static_cast<int>(j.at("path").size()));
  EXPECT_EQ(j.at("path").front(), (nlohmann::json{1, 3}));
  EXPECT_EQ(j.at("path").back(), (nlohmann::json{40, 40}));
  EXPECT_NEAR(j.at("length").get<double>(), j.at("optimal").get<double>(), 1e-9);
  EXPECT_GE(j.at("plan_ms").get<double>(), j.at("settle_ms").get<double>());
}

// --model selects the model: the safety model reaches the goal on a longer path that keeps
// at least the shunting model's clearance; max-lateral's path is as short as Dijkstra's where
// the thesis model's is not.
TEST(Cli, ModelSelectionAndClearance) {
  const std::string arena = "plan " + kData + "/arena.map --start 1,3 --goal 40,40 --json";
  const auto base = nlohmann::json::parse(run(arena).std_out);
  const Result safe = run(arena + " --model safety --beta 1 --sigma -0.7");
  ASSERT_EQ(safe.code, 0) << safe.out;
  const auto s = nlohmann::json::parse(safe.std_out);
  EXPECT_EQ(s.at("model"), "safety");
  EXPECT_GE(s.at("min_clearance").get<double>(), base.at("min_clearance").get<double>());
  EXPECT_GT(s.at("length").get<double>(), base.at("length").get<double>());
  const std::string room = "plan " + kData + "/room-32-32-4.map --start 1,1 --goal 30,30 --json";
  const auto thesis = nlohmann::json::parse(run(room).std_out);
  const auto exact = nlohmann::json::parse(run(room + " --model max-lateral").std_out);
  EXPECT_NEAR(exact.at("length").get<double>(), exact.at("optimal").get<double>(), 1e-9);
  EXPECT_GT(thesis.at("length").get<double>(), exact.at("length").get<double>() + 0.5);
}

// Robot kinds: configurations in the JSON path, each step a legal move of its lattice.
TEST(Cli, RobotKindsPlanInTheirConfigurationSpaces) {
  const std::string arena = "plan " + kData + "/arena.map ";
  Result r = run(arena + "--robot holonomic --start 5,5,0 --goal 40,40,12 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.std_out);
  EXPECT_EQ(j.at("robot"), "holonomic");
  EXPECT_EQ(j.at("A").get<double>(), 50.0) << "lattice::kHeadingLatticeA, as scenarios give it";
  EXPECT_EQ(j.at("path").front(), (nlohmann::json{5, 5, 0}));
  EXPECT_EQ(j.at("path").back(), (nlohmann::json{40, 40, 12}));
  r = run(arena + "--robot car --start 3,3,0 --goal 40,40,6 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.std_out);
  EXPECT_EQ(j.at("A").get<double>(), 50.0) << "a car has a heading too: the same A as a holonomic robot and a scenario's car";
  const auto& path = j.at("path");
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dk = ((path[i][2].get<int>() - path[i - 1][2].get<int>()) % 24 + 24) % 24;
    EXPECT_TRUE(dk == 0 || dk == 1 || dk == 23) << "a car turns at most one heading bin a step";
    EXPECT_LE(std::abs(path[i][0].get<int>() - path[i - 1][0].get<int>()), 2);
  }
  r = run("plan --robot arm --start 30,30 --goal 300,30 --obstacle 0.8,0,0.1 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.std_out);
  EXPECT_EQ(j.at("path").front(), (nlohmann::json{30.0, 30.0}));
  EXPECT_EQ(j.at("path").back(), (nlohmann::json{300.0, 30.0}));
  EXPECT_NEAR(j.at("length").get<double>(), j.at("optimal").get<double>(), 1e-9);
}

TEST(Cli, RobotKindErrorsAreUsageErrors) {
  const std::string arena = "plan " + kData + "/arena.map ";
  Result r = run(arena + "--robot holonomic --start 0,0,0 --goal 40,40,12");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("start (0,0,0) is a forbidden configuration"), std::string::npos) << r.out;
  r = run(arena + "--robot car --start 3,3 --goal 40,40,6");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--start '3,3': expected x,y,k"), std::string::npos) << r.out;
  r = run("plan --robot arm --start 30,30 --goal 300,30 --obstacle 0.8,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--obstacle '0.8,0': expected x,y,r"), std::string::npos) << r.out;
  r = run("plan --scen " + kData + "/arena.map.scen --robot car");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--scen plans point robots only"), std::string::npos) << r.out;
  r = run(arena + "--robot holonomic --start 5,5,0 --goal 40,40,12 -A 10");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gain 1.91"), std::string::npos) << r.out;
}

TEST(Cli, UnknownModelOrBadModelParameterIsAUsageError) {
  Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --model hopfield");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("model 'hopfield': unknown; expected one of shunting,"), std::string::npos) << r.out;
  r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --model safety --beta 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("model.beta = 2: must be in [0, 1]"), std::string::npos) << r.out;
}

TEST(Cli, HumanSummaryAndPicture) {
  const auto png = (std::filesystem::temp_directory_path() / "binn_cli_plan.png").string();
  std::filesystem::remove(png);
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --png " + png);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("reached: 42 steps, length 56.083 (shortest 56.083, ratio 1.0000)"), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(png));
  std::ifstream f(png, std::ios::binary);
  unsigned char head[24] = {};
  f.read(reinterpret_cast<char*>(head), 24);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(head) + 1, 3), "PNG");
  // IHDR: 49 x 49 cells at 1024 / 49 px each, and a 44 px strip above them (title, legend).
  auto be32 = [&](int at) { return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3]; };
  EXPECT_EQ(be32(16), 1024);
  EXPECT_EQ(be32(20), 1024 + 44) << "no title strip above the map";
}

TEST(Cli, ALongSinglePlanShowsProgressOnStderr) {
  // --progress-after 0: the lines start at once (by default after 2 s: a big map's minutes).
  // They go to stderr: the JSON on stdout stays one parseable line.
  // By default the presolve's sweeps report (its one confirming iteration changes nothing);
  // with --no-presolve, Jacobi's iterations from rest.
  const std::string q = "plan " + kData + "/arena.map --start 1,3 --goal 40,40 --json --progress-after 0";
  Result r = run(q);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("binn plan: presolving the landscape: sweep 1, largest change "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("settling the landscape"), std::string::npos) << r.out;
  r = run(q + " --no-presolve");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("binn plan: settling the landscape: iteration 1 of at most "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" neuron(s) still changing, "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("presolving"), std::string::npos) << r.out;
  const std::string stdout_only = std::string(BINN_EXE) + " " + q + " 2>/dev/null";
  FILE* p = popen(stdout_only.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  pclose(p);
  EXPECT_TRUE(nlohmann::json::accept(out)) << out;
  EXPECT_EQ(out.find("presolving"), std::string::npos);
  r = run(q + " --quiet");
  EXPECT_EQ(r.out.find("presolving the landscape"), std::string::npos) << r.out;
}

TEST(Cli, ScenarioJsonSummary) {
  const Result r = run("plan --scen " + kData + "/room-32-32-4-random-1.scen --rows 25 --json --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.std_out);
  ASSERT_EQ(j.at("results").size(), 25u);
  const auto& row = j.at("results")[0];
  for (const char* k : {"row", "reached", "length", "optimal", "ratio"}) EXPECT_TRUE(row.contains(k)) << k;
  const auto& s = j.at("summary");
  EXPECT_EQ(s.at("rows").get<int>(), 25);
  EXPECT_EQ(s.at("success_rate").get<double>(), 1.0);
  EXPECT_GE(s.at("median_ratio").get<double>(), 1.0);
  EXPECT_LE(s.at("median_ratio").get<double>(), s.at("p95_ratio").get<double>());
  EXPECT_LE(s.at("p95_ratio").get<double>(), s.at("p99_ratio").get<double>());
  EXPECT_LE(s.at("p99_ratio").get<double>(), s.at("max_ratio").get<double>());
  EXPECT_TRUE(s.contains("total_ms"));
  // No path keeps more clearance than the widest one, and every row reports it.
  for (const auto& x : j.at("results")) EXPECT_LE(x.at("min_clearance").get<double>(), x.at("widest_clearance").get<double>() + 1e-12);
  EXPECT_LE(s.at("median_clearance").get<double>(), s.at("median_widest_clearance").get<double>());
}

// --threads above the cores this process may run on is capped with a warning (issue 21): more
// threads than cores only wait at every step's barrier. The cores counted here independently.
TEST(Cli, ThreadsAboveTheCoresAreCappedWithAWarning) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const int cores = CPU_COUNT(&set);
  if (cores >= 1000) GTEST_SKIP() << cores << " cores";
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --json --threads 1000");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(nlohmann::json::parse(r.std_out).at("reached").get<bool>());
  const std::string want = "--threads 1000 is more than the " + std::to_string(cores) + " core";
  EXPECT_NE(r.out.find(want), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("using " + std::to_string(cores)), std::string::npos) << r.out;
  const Result fits = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --json --threads 1");
  EXPECT_EQ(fits.out.find("is more than the"), std::string::npos) << fits.out;
}

// binn view: a bad port is a usage error; a taken one ends the command (exit 3) naming it,
// before it joins any DDS domain (docs/view.md).
TEST(Cli, ViewRefusesABadOrTakenPort) {
  EXPECT_EQ(run("view --port 70000").code, 2);
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  const int port = ntohs(addr.sin_port);
  const Result r = run("view --port " + std::to_string(port) + " --duration 1");
  close(fd);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("cannot listen on 127.0.0.1:" + std::to_string(port)), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("binn view: http://"), std::string::npos) << "no URL for a view that does not listen";
}

// A recording binn view or binn echo --from cannot read is refused with the line at fault.
TEST(Cli, BadRecordingsNameTheLine) {
  const auto dir = std::filesystem::temp_directory_path() / ("binn-cli-recording-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = (dir / "recording.jsonl").string();
  std::ofstream(file) << "{\"binn_recording\": 1, \"domain\": 0}\n{\"t\": 0.5, \"topic\": \"binn/clock\", \"sample\": {\"tick\": 0}}\n"
                         "{\"t\": 0.25, \"topic\": \"binn/clock\", \"sample\": {\"tick\": 1}}\n";
  Result r = run("view " + dir.string() + " --port 0 --duration 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file + ":3: t = 0.250000 is before the line above's"), std::string::npos) << r.out;
  std::ofstream(file) << "{\"t\": 0.5}\n";
  r = run("echo --from " + file + " binn/clock");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file + ":1: expected the header"), std::string::npos) << r.out;
  r = run("view " + (dir / "nothing-here").string() + " --port 0 --duration 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no such run folder or recording"), std::string::npos) << r.out;
  std::filesystem::remove(file);
  r = run("view " + dir.string() + " --port 0 --duration 1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no recording.jsonl in this run folder (record a run with binn launch --record)"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, UnknownFlagIsAUsageError) {
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 --speed 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--speed"), std::string::npos) << r.out;
}

// The kernels' instruction-set level (docs/portability.md): --version names it, BINN_ISA
// lowers it, and a name it does not know is a usage error before anything runs.
TEST(Cli, VersionNamesTheKernelLevelAndBinnIsaChoosesIt) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("binn 0.1.0"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("kernels: x86-64"), std::string::npos) << v.out;
  const Result base = run("--version", "BINN_ISA=x86-64");
  EXPECT_NE(base.out.find("kernels: x86-64 (this CPU runs up to"), std::string::npos) << base.out;
  const Result bad = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40", "BINN_ISA=avx1024");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("BINN_ISA=avx1024: expected x86-64, x86-64-v3 or x86-64-v4"), std::string::npos) << bad.out;
  EXPECT_EQ(bad.std_out, "");
}

TEST(Cli, BlockedStartIsAClearError) {
  const Result r = run("plan " + kData + "/arena.map --start 0,0 --goal 40,40");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("start (0,0) is blocked"), std::string::npos) << r.out;
}

TEST(Cli, OutOfRangeGoalIsAClearError) {
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 49,3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("goal (49,3) is outside the 49x49 lattice"), std::string::npos) << r.out;
}

TEST(Cli, MalformedCoordinatesAreAClearError) {
  const Result r = run("plan " + kData + "/arena.map --start '1;3' --goal 40,40");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--start '1;3': expected x,y"), std::string::npos) << r.out;
}

TEST(Cli, MalformedMapNamesTheLine) {
  const auto f = (std::filesystem::temp_directory_path() / "binn_cli_bad.map").string();
  std::ofstream(f) << "type octile\nheight 2\nwidth 2\nmap\n..\n.?\n";
  const Result r = run("plan " + f + " --start 0,0 --goal 1,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(f + ":6: column 2: unknown terrain '?'"), std::string::npos) << r.out;
}

TEST(Cli, SupercriticalParametersAreRefused) {
  const Result r = run("plan " + kData + "/arena.map --start 1,3 --goal 40,40 -A 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gain"), std::string::npos) << r.out;
}

TEST(Cli, ScenarioRowWithBlockedStartNamesTheLine) {
  const auto f = (std::filesystem::temp_directory_path() / "binn_cli_bad.scen").string();
  std::ofstream(f) << "version 1\n0\tarena.map\t49\t49\t1\t3\t40\t40\t56.08\n0\tarena.map\t49\t49\t0\t0\t40\t40\t1\n";
  const Result r = run("plan " + kData + "/arena.map --scen " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(f + ":3: start (0,0) is blocked"), std::string::npos) << r.out;
}

TEST(Cli, HelpListsTheModelParameters) {
  const Result r = run("plan --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--start", "--goal", "--scen", "--json", "--mu", "--r0", "--precision", "--png"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

// The far field (docs/numerics.md "Reach at any distance"): with A = 60 float's landscape is
// zero ~15 cells out; binn plan still reaches and reports the start's activity as a logarithm.
// --no-far-field gives the thesis' landscape back, and says why it stalls.
TEST(Cli, FarFieldReachesWhereFloatUnderflowsAndNoFarFieldSaysWhy) {
  const std::string q = "plan " + kData + "/arena.map --start 1,3 --goal 40,40 --precision float -A 60";
  const Result far = run(q + " --json");
  ASSERT_EQ(far.code, 0) << far.out;
  const auto j = nlohmann::json::parse(far.std_out);
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_EQ(j["start_activity"].get<double>(), 0.0);
  EXPECT_LT(j["start_log_activity"].get<double>(), -87.0);  // below float's smallest normal, e^-87
  const Result text = run(q);
  EXPECT_NE(text.out.find("(far field)"), std::string::npos) << text.out;
  const Result off = run(q + " --no-far-field");
  EXPECT_EQ(off.code, 1);
  EXPECT_NE(off.out.find("the activity underflows in between (in float: --precision double reaches further); the far field"),
            std::string::npos) << off.out;
  EXPECT_NE(off.out.find("far_field=off"), std::string::npos) << off.out;
  EXPECT_NE(run("plan --help").out.find("--no-far-field"), std::string::npos);
}

TEST(Cli, UnreachableGoalExitsOne) {
  const auto f = (std::filesystem::temp_directory_path() / "binn_cli_split.map").string();
  std::ofstream(f) << "type octile\nheight 3\nwidth 3\nmap\n.@.\n.@.\n.@.\n";
  const Result r = run("plan " + f + " --start 0,0 --goal 2,2");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("NOT reached"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no path exists"), std::string::npos) << r.out;
}

// `binn track` (thesis ch. 6): figures and a summary in the run folder; a diverging run exits 1
// and says where; a bad law is a usage error.
TEST(Cli, TrackWritesTheFiguresAndReportsDivergence) {
  const auto out = std::filesystem::temp_directory_path() / "binn-track";
  std::filesystem::remove_all(out);
  Result r = run("track --law b --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"tracking", "joint_error", "torque_joint1", "torque_joint2"})
    for (const char* ext : {".svg", ".png"}) EXPECT_GT(std::filesystem::file_size(out / (std::string(f) + ext)), 1000u) << f << ext;
  std::ifstream js(out / "summary.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j.at("lap_rms_rad").size(), 2u);
  EXPECT_LT(j.at("lap_rms_rad")[1].get<double>(), j.at("lap_rms_rad")[0].get<double>());
  EXPECT_FALSE(j.at("diverged").get<bool>());
  r = run("track --nn-only --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("DIVERGED at step"), std::string::npos) << r.out;
  r = run("track --law c");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--law: c not in {a,b}"), std::string::npos) << r.out;
}

}  // namespace

namespace {

// `binn mapf` refuses bad instances before starting anything: exit 2, the file, the line.
TEST(Cli, MapfBadInputIsAUsageErrorNamingTheRow) {
  const std::string map = kData + "/random-32-32-10.map", scen = kData + "/random-32-32-10-random-1.scen";
  const auto dir = std::filesystem::temp_directory_path() / "binn-cli-mapf";
  std::filesystem::create_directories(dir);
  Result r = run("mapf " + map + " " + scen + " --agents 8,64 --rows 420 --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--agents 64 from row 420 needs 64 rows; the file has 42 from there"), std::string::npos) << r.out;
  // A row whose start is a blocked cell, and two rows with one goal.
  std::ifstream in(scen);
  std::string version, row1, row2;
  std::getline(in, version);
  std::getline(in, row1);
  std::getline(in, row2);
  auto field = [](const std::string& row, int i) {
    std::istringstream s(row);
    std::string f;
    for (int k = 0; k <= i; ++k) std::getline(s, f, '\t');
    return f;
  };
  auto with = [&](std::string row, int i, const std::string& v) {
    std::vector<std::string> f;
    std::istringstream s(row);
    for (std::string x; std::getline(s, x, '\t');) f.push_back(x);
    f[static_cast<std::size_t>(i)] = v;
    std::string out;
    for (std::size_t k = 0; k < f.size(); ++k) out += (k ? "\t" : "") + f[k];
    return out;
  };
  const std::string blocked_scen = (dir / "blocked.scen").string();
  // The first blocked cell of the map, as row 2's start.
  std::ifstream m(map);
  std::string line;
  int y = -4, bx = -1, by = -1;
  while (std::getline(m, line) && bx < 0) {
    if (y >= 0)
      for (std::size_t x = 0; x < line.size(); ++x)
        if (line[x] == '@') {
          bx = static_cast<int>(x), by = y;
          break;
        }
    ++y;
  }
  ASSERT_GE(bx, 0);
  std::ofstream(blocked_scen) << version << "\n" << row1 << "\n" << with(with(row2, 4, std::to_string(bx)), 5, std::to_string(by)) << "\n";
  r = run("mapf " + map + " " + blocked_scen + " --agents 2 --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(blocked_scen + ":3: start (" + std::to_string(bx) + ", " + std::to_string(by) + ") is a blocked cell"), std::string::npos) << r.out;
  const std::string twice = (dir / "twice.scen").string();
  std::ofstream(twice) << version << "\n" << row1 << "\n" << with(with(row2, 6, field(row1, 6)), 7, field(row1, 7)) << "\n";
  r = run("mapf " + map + " " + twice + " --agents 2 --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(twice + ":3: two agents end on cell"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(also line 2)"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "twice-k2")) << "nothing started";
}

}  // namespace
