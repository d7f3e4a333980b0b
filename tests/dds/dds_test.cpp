// binn::dds on this host: the topic table, the confined default profile, and a round trip of
// every binn type between two participants. Each test has its own domain id (ctest -j2):
// BINN_TEST_DOMAIN_BASE + 11..21 (test_domain.hpp).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <set>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "binn/dds/convert.hpp"
#include "binn/dds/participant.hpp"
#include "test_domain.hpp"

using binn_test::domain_arg;
using binn_test::test_domain;

namespace binn::dds {
namespace {

using namespace std::chrono_literals;
constexpr auto kMatch = 10s;  // an upper bound: every wait returns as soon as matched

TEST(DdsTopics, TableHasEveryTopicOnceWithItsType) {
  std::set<std::string> names;
  for (const auto& t : topics()) EXPECT_TRUE(names.insert(t.name).second) << t.name;
  EXPECT_EQ(names.size(), 12u);
  EXPECT_EQ(topic("binn/robot/intent").depth, 100) << "no robot's intent of a tick replaced before it is taken";
  EXPECT_EQ(topic("binn/robot/intent").reliability, Reliability::Reliable);
  EXPECT_EQ(std::string(topic("binn/robot/intent").type), "binn::msg::Intent");
  EXPECT_EQ(std::string(topic("binn/world/intents").type), "binn::msg::IntentSet");
  EXPECT_EQ(topic("binn/world/intents").reliability, Reliability::Reliable) << "a lost set would stall every robot at rest";
  EXPECT_GT(topic("binn/world/intents").depth, 1) << "a set not replaced before a slow robot takes it";
  EXPECT_EQ(topic("binn/robot/state").liveliness_lease_ms, 0) << "no k² liveliness assertions (docs/topics.md)";
  EXPECT_EQ(std::string(topic("binn/world/collisions").type), "binn::msg::CollisionEvent");
  EXPECT_EQ(topic("binn/world/collisions").depth, 0) << "keep-all: no collision event lost";
  EXPECT_EQ(topic("binn/robot/landscape").reliability, Reliability::BestEffort);
  EXPECT_EQ(topic("binn/world/map").durability, Durability::TransientLocal);
  try {
    topic("binn/robot/stat");
    FAIL();
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("'binn/robot/stat': unknown; binn's topics are binn/world/map"),
              std::string::npos)
        << e.what();
  }
}

// The default profile keeps every packet on this host: no builtin transports, UDP only on
// the 127.0.0.1 interface, discovery and user traffic by unicast to 127.0.0.1.
TEST(DdsProfile, DefaultProfileIsConfinedToThisHost) {
  Participant p(test_domain(11));
  fdds::DomainParticipantQos q;
  ASSERT_EQ(p.get()->get_qos(q), RETCODE_OK_);
  EXPECT_FALSE(q.transport().use_builtin_transports);
  int udp = 0;
  for (const auto& d : q.transport().user_transports) {
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d)) {
      ++udp;
      ASSERT_EQ(u->interfaceWhiteList.size(), 1u);
      EXPECT_EQ(u->interfaceWhiteList[0], "127.0.0.1");
    }
  }
  EXPECT_EQ(udp, 1);
  for (const auto& l : q.wire_protocol().builtin.initialPeersList)
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
  for (const auto& l : q.wire_protocol().builtin.metatrafficUnicastLocatorList)
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
}

// A run of many robots raises its participants' lease (2 s + 0.125 s per robot), announced
// every quarter of it; a shorter one than the profile's 2 s leaves the profile's.
TEST(DdsProfile, LeaseGrowsWithTheRunsRobotsNeverBelowTheProfiles) {
  EXPECT_DOUBLE_EQ(lease_for(2), 2.25);
  EXPECT_DOUBLE_EQ(lease_for(64), 10.0);
  auto lease = [](const Participant& p) {
    fdds::DomainParticipantQos q;
    EXPECT_EQ(p.get()->get_qos(q), RETCODE_OK_);
    const auto& d = q.wire_protocol().builtin.discovery_config;
    return std::make_pair(d.leaseDuration.seconds + 1e-9 * d.leaseDuration.nanosec,
                          d.leaseDuration_announcementperiod.seconds + 1e-9 * d.leaseDuration_announcementperiod.nanosec);
  };
  const Participant big(test_domain(20), default_profile_file(), "binn.local", lease_for(64));
  EXPECT_NEAR(lease(big).first, 10.0, 1e-6);
  EXPECT_NEAR(lease(big).second, 2.5, 1e-6);
  const Participant small(test_domain(20), default_profile_file(), "binn.local", 1.0);
  EXPECT_NEAR(lease(small).first, 2.0, 1e-6) << "the profile's lease";
  EXPECT_NEAR(lease(small).second, 0.5, 1e-6);
}

TEST(DdsProfile, ClearErrorsForBadProfilesDomainsAndTypes) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const DdsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { Participant p(test_domain(12), "/nonexistent/binn.xml"); }).find("/nonexistent/binn.xml: not found"),
            std::string::npos);
  EXPECT_NE(message([] { Participant p(test_domain(12), default_profile_file(), "no.such.profile"); }).find("'no.such.profile'"),
            std::string::npos);
  EXPECT_NE(message([] { Participant p(400); }).find("domain id 400"), std::string::npos);
  // A file with two participant profiles, neither binn.local nor marked default: which one is
  // meant cannot be told.
  const auto two = (std::filesystem::temp_directory_path() / "binn-two-profiles.xml").string();
  std::ofstream(two) << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
<participant profile_name="fleet.a"><rtps><name>a</name></rtps></participant>
<participant profile_name="fleet.b"><rtps><name>b</name></rtps></participant>
</profiles></dds>
)";
  EXPECT_NE(message([&] { Participant p(test_domain(12), two); })
                .find(": no participant profile 'binn.local'; it has fleet.a, fleet.b (expected one, or one marked is_default_profile=\"true\")"),
            std::string::npos)
      << message([&] { Participant p(test_domain(12), two); });
  Participant p(test_domain(12));
  EXPECT_NE(message([&] { Writer<binn::msg::ClockTick> w(p, "binn/robot/state"); })
                .find("binn/robot/state carries binn::msg::RobotState, not binn::msg::ClockTick"),
            std::string::npos);
}

template <class T>
T round_trip(Participant& a, Participant& b, const char* name, const T& sample) {
  Writer<T> w(a, name);
  Reader<T> r(b, name);
  EXPECT_TRUE(w.wait_for_readers(1, kMatch)) << name;
  EXPECT_TRUE(r.wait_for_writers(1, kMatch)) << name;
  w.write(sample);
  EXPECT_TRUE(r.wait(kMatch)) << name;
  auto got = r.take();
  EXPECT_EQ(got.size(), 1u) << name;
  return got.empty() ? T{} : got.front();
}

TEST(DdsRoundTrip, EveryTypeArrivesIntact) {
  Participant a(test_domain(13)), b(test_domain(13));
  binn::msg::Shape2 square;
  square.kind(binn::msg::SHAPE_POLYGON);
  for (auto [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
    binn::msg::Vec2 v;
    v.x(x);
    v.y(y);
    square.vertices().push_back(v);
  }
  {
    binn::msg::WorldMap m;
    m.scenario("fig4_6");
    m.width(20);
    m.height(20);
    m.resolution(1);
    m.static_obstacles().push_back(square);
    const auto got = round_trip(a, b, "binn/world/map", m);
    EXPECT_EQ(got.scenario(), "fig4_6");
    ASSERT_EQ(got.static_obstacles().size(), 1u);
    EXPECT_EQ(got.static_obstacles()[0].vertices().size(), 4u);
    EXPECT_EQ(got.static_obstacles()[0].vertices()[2].x(), 1.0);
  }
  {
    binn::msg::Obstacle o;
    o.id("box7");
    o.shape(square);
    o.velocity().x(0.5);
    const auto got = round_trip(a, b, "binn/world/obstacles", o);
    EXPECT_EQ(got.id(), "box7");
    EXPECT_EQ(got.velocity().x(), 0.5);
  }
  {
    binn::msg::Target t;
    t.id("t2");
    t.pose().theta(1.25);
    t.present(true);
    const auto got = round_trip(a, b, "binn/world/targets", t);
    EXPECT_EQ(got.id(), "t2");
    EXPECT_EQ(got.pose().theta(), 1.25);
    EXPECT_TRUE(got.present());
  }
  {
    binn::msg::ClockTick c;
    c.tick(12345678901234ULL);
    c.dt(0.01);
    EXPECT_EQ(round_trip(a, b, "binn/clock", c).tick(), 12345678901234ULL);
  }
  {
    binn::msg::RobotPose rp;
    rp.robot_id("r3");
    rp.joints({0.5, 1.5});
    const auto got = round_trip(a, b, "binn/world/robot_pose", rp);
    EXPECT_EQ(got.robot_id(), "r3");
    EXPECT_EQ(got.joints(), (std::vector<double>{0.5, 1.5}));
  }
  {
    binn::msg::Command c;
    c.robot_id("r1");
    c.tick(9);
    c.next().x(3.5);
    c.joint_torques({1.0, -2.0});
    const auto got = round_trip(a, b, "binn/robot/command", c);
    EXPECT_EQ(got.next().x(), 3.5);
    EXPECT_EQ(got.joint_torques().size(), 2u);
  }
  {
    binn::msg::RobotState s;
    s.robot_id("r2");
    s.kind("holonomic");
    s.footprint(square);
    s.status(binn::msg::ROBOT_REACHED);
    const auto got = round_trip(a, b, "binn/robot/state", s);
    EXPECT_EQ(got.kind(), "holonomic");
    EXPECT_EQ(got.status(), binn::msg::ROBOT_REACHED);
    EXPECT_EQ(got.footprint().vertices().size(), 4u);
  }
  {
    binn::msg::CollisionEvent e;
    e.robot_id("r1");
    e.other_id("static");
    e.point().y(-2.5);
    const auto got = round_trip(a, b, "binn/world/collisions", e);
    EXPECT_EQ(got.other_id(), "static");
    EXPECT_EQ(got.point().y(), -2.5);
  }
  {
    binn::msg::RunSummary s;
    s.reached({"r1", "r2"});
    s.collisions(3);
    s.success(false);
    const auto got = round_trip(a, b, "binn/world/summary", s);
    EXPECT_EQ(got.reached(), (std::vector<std::string>{"r1", "r2"}));
    EXPECT_EQ(got.collisions(), 3u);
  }
  {
    binn::msg::LandscapeSlice l;
    l.robot_id("r4");
    l.width(3);
    l.height(2);
    l.activity({0.f, 0.5f, 1.f, -1.f, 0.25f, 0.125f});
    const auto got = round_trip(a, b, "binn/robot/landscape", l);
    EXPECT_EQ(got.activity().size(), 6u);
    EXPECT_EQ(got.activity()[3], -1.f);
  }
  {
    binn::msg::Intent in;
    in.robot_id("a7");
    in.tick(42);
    in.at_rest(true);
    in.at().x(3);
    in.at().y(4);
    in.to(in.at());
    in.candidates(square.vertices());
    in.priority(17.5);
    const auto got = round_trip(a, b, "binn/robot/intent", in);
    EXPECT_EQ(got.robot_id(), "a7");
    EXPECT_EQ(got.tick(), 42u);
    ASSERT_EQ(got.candidates().size(), 4u);
    EXPECT_EQ(got.candidates()[2].x(), 1.0);
    EXPECT_EQ(got.priority(), 17.5);
  }
}

// Transient-local topics reach a late joiner: the map written before the reader existed, and a
// robot's hello.
TEST(DdsRoundTrip, LateJoinerGetsTheMap) {
  Participant world(test_domain(14));
  Writer<binn::msg::WorldMap> w(world, "binn/world/map");
  binn::msg::WorldMap m;
  m.scenario("late");
  w.write(m);
  Participant robot(test_domain(14));
  Reader<binn::msg::WorldMap> r(robot, "binn/world/map");
  ASSERT_TRUE(r.wait(kMatch));
  const auto got = r.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].scenario(), "late");
  // A robot's hello (its first state) the same way: binn-robot writes it once, and a world
  // whose state reader matches after that still gets it (it used to be said every 200 ms).
  Writer<binn::msg::RobotState> hello_w(robot, "binn/robot/state");
  binn::msg::RobotState hello;
  hello.robot_id("r1");
  hello.status(binn::msg::ROBOT_IDLE);
  hello_w.write(hello);
  Reader<binn::msg::RobotState> late(world, "binn/robot/state");
  ASSERT_TRUE(late.wait(kMatch)) << "the hello written before the world's reader existed";
  const auto hellos = late.take();
  ASSERT_EQ(hellos.size(), 1u);
  EXPECT_EQ(hellos[0].robot_id(), "r1");
}

// Keyed topics hold an instance per robot or obstacle: Fast DDS's default limit (10 per writer
// and reader) rejected the 11th obstacle's write. 40 instances, all delivered.
TEST(DdsRoundTrip, KeyedTopicsTakeManyInstances) {
  Participant world(test_domain(17));
  Writer<binn::msg::Obstacle> w(world, "binn/world/obstacles");
  Participant robot(test_domain(17));
  Reader<binn::msg::Obstacle> r(robot, "binn/world/obstacles");
  ASSERT_TRUE(w.wait_for_readers(1, std::chrono::seconds(10)));
  for (int i = 0; i < 40; ++i) {
    binn::msg::Obstacle o;
    std::string id = "o";
    id += std::to_string(i);  // (not "o" + ...: a GCC 12 -Wrestrict false positive)
    o.id(id);
    o.present(true);
    ASSERT_NO_THROW(w.write(o)) << i;
  }
  std::set<std::string> ids;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (ids.size() < 40 && std::chrono::steady_clock::now() < end) {
    r.wait(std::chrono::milliseconds(100));
    for (const auto& o : r.take()) ids.insert(o.id());
  }
  EXPECT_EQ(ids.size(), 40u);
}

// A coordinating robot reads only its own pose (and those of the robots it treats as
// obstacles): a content-filtered reader on robot_id. Every other sample stays with the writer.
// Two filters: DDS-SQL (one_of) and binn's own class (robot_id_in, what robots use: no
// DynamicData, no exceptions per evaluation in Fast DDS 2.9), which takes any robot id.
TEST(DdsRoundTrip, FilteredReaderTakesOnlyTheRobotsItNames) {
  EXPECT_TRUE(one_of("robot_id", {}).expression.empty()) << "no names: every sample";
  const Filter two = one_of("robot_id", {"a2", "b 7"});
  EXPECT_EQ(two.expression, "robot_id = %0 OR robot_id = %1");
  EXPECT_EQ(two.parameters, (std::vector<std::string>{"'a2'", "'b 7'"}));
  EXPECT_TRUE(one_of("robot_id", {"it's"}).expression.empty()) << "a quote cannot be a DDS-SQL string: every sample";
  EXPECT_TRUE(one_of("robot_id", std::vector<std::string>(101, "a")).expression.empty()) << "over 100 parameters";
  EXPECT_TRUE(robot_id_in({}).expression.empty()) << "no names: every sample";
  EXPECT_EQ(robot_id_in({"a2", "it's"}).filter_class, binn::dds::kRobotIdFilter);

  Participant world(test_domain(18));
  Writer<binn::msg::RobotPose> w(world, "binn/world/robot_pose");
  Writer<binn::msg::RobotState> ws(world, "binn/robot/state");
  Participant robot(test_domain(18));
  Reader<binn::msg::RobotPose> mine(robot, "binn/world/robot_pose", false, one_of("robot_id", {"a2", "b 7"}));
  Reader<binn::msg::RobotPose> cheap(robot, "binn/world/robot_pose", false, robot_id_in({"a2", "it's"}));
  Reader<binn::msg::RobotState> states(robot, "binn/robot/state", false, robot_id_in({"a3"}));
  Reader<binn::msg::RobotPose> all(robot, "binn/world/robot_pose");
  ASSERT_TRUE(w.wait_for_readers(3, kMatch));
  ASSERT_TRUE(ws.wait_for_readers(1, kMatch));
  const std::vector<const char*> ids{"a1", "a2", "a3", "b 7", "a20", "it's"};
  for (const char* id : ids) {
    binn::msg::RobotPose q;
    q.robot_id(id);
    q.tick(5);
    ASSERT_NO_THROW(w.write(q)) << id;
  }
  for (const char* id : ids) {
    binn::msg::RobotState st;
    st.robot_id(id);
    ASSERT_NO_THROW(ws.write(st)) << id;
  }
  std::multiset<std::string> got_mine, got_cheap, got_states, got_all;
  const auto end = std::chrono::steady_clock::now() + kMatch;
  while (got_all.size() < ids.size() && std::chrono::steady_clock::now() < end) {
    all.wait(100ms);
    for (const auto& q : all.take()) got_all.insert(q.robot_id());
  }
  ASSERT_EQ(got_all.size(), ids.size());
  // Reliable, sent before the last sample the unfiltered reader got: whatever passes is in.
  ASSERT_TRUE(binn::dds::wait_until([&] {
    for (const auto& q : mine.take()) got_mine.insert(q.robot_id());
    for (const auto& q : cheap.take()) got_cheap.insert(q.robot_id());
    for (const auto& st : states.take()) got_states.insert(st.robot_id());
    return got_mine.size() >= 2 && got_cheap.size() >= 2 && got_states.size() >= 1;
  }, kMatch));
  ASSERT_TRUE(ws.get()->wait_for_acknowledgments(binn::dds::Duration(5.0)) == binn::dds::RETCODE_OK_);
  for (const auto& q : mine.take()) got_mine.insert(q.robot_id());
  for (const auto& q : cheap.take()) got_cheap.insert(q.robot_id());
  for (const auto& st : states.take()) got_states.insert(st.robot_id());
  EXPECT_EQ(got_mine, (std::multiset<std::string>{"a2", "b 7"}));
  EXPECT_EQ(got_cheap, (std::multiset<std::string>{"a2", "it's"}));
  EXPECT_EQ(got_states, (std::multiset<std::string>{"a3"}));
}

// The writer half of BetweenProcesses, run as a fresh process (exec of this binary), so no
// DDS state is inherited through fork. Skipped unless BINN_DDS_CHILD is set.
TEST(DdsChild, ClockWriter) {
  if (!std::getenv("BINN_DDS_CHILD")) GTEST_SKIP() << "run by DdsRoundTrip.BetweenProcesses";
  Participant p(test_domain(15));
  Writer<binn::msg::ClockTick> w(p, "binn/clock");
  ASSERT_TRUE(w.wait_for_readers(1, kMatch));
  binn::msg::ClockTick t;
  t.tick(42);
  w.write(t);
  ASSERT_EQ(w.get()->wait_for_acknowledgments(Duration(10.0)), RETCODE_OK_);
}

// Between two processes (shared memory / UDP on 127.0.0.1, not intra-process delivery).
TEST(DdsRoundTrip, BetweenProcesses) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    setenv("BINN_DDS_CHILD", "1", 1);
    execl("/proc/self/exe", "binn_dds_tests", "--gtest_filter=DdsChild.ClockWriter", static_cast<char*>(nullptr));
    _exit(127);
  }
  Participant p(test_domain(15));
  Reader<binn::msg::ClockTick> r(p, "binn/clock");
  // The child is a fresh process that must start, discover and write: more than a match.
  ASSERT_TRUE(r.wait(std::chrono::seconds(30)));
  const auto got = r.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].tick(), 42u);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

// The discovery-server profile, on loopback: a `fastdds discovery` server process and two
// client participants that find each other only through it. The shipped profile is used
// with its port moved (so parallel runs do not collide).
TEST(DdsProfile, DiscoveryServerProfileOnLoopback) {
  const int port = 21811;
  std::ifstream in(std::string(BINN_DDS_DIR) + "/binn-discovery-server.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto at = xml.find("<port>11811</port>");
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, 18, "<port>" + std::to_string(port) + "</port>");
  const auto file = (std::filesystem::temp_directory_path() / "binn-ds-test.xml").string();
  std::ofstream(file) << xml;
  const pid_t server = fork();
  ASSERT_GE(server, 0);
  if (server == 0) {
    execlp("fastdds", "fastdds", "discovery", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port).c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    // As the executables ask for it: binn.local, which the file does not have; its one
    // participant profile, binn.discovery_client, is taken.
    Participant a(0, file), b(0, file);
    binn::msg::Target t;
    t.id("via-server");
    EXPECT_EQ(round_trip(a, b, "binn/world/targets", t).id(), "via-server");
  }
  kill(server, SIGINT);
  int status = 0;
  waitpid(server, &status, 0);
  std::filesystem::remove(file);
}

// The opt-in multi-host profile sends on every interface, so it is exercised only inside a
// fresh network namespace whose one interface is loopback (multicast enabled there): the
// test re-runs itself under `unshare -n`. Skipped where namespaces are not permitted.
TEST(DdsProfile, MultiHostProfileInAnIsolatedNetwork) {
  const std::string file = std::string(BINN_DDS_DIR) + "/binn-multihost.xml";
  if (std::getenv("BINN_DDS_NETNS")) {
    Participant a(test_domain(16), file), b(test_domain(16), file);  // asked for binn.local, given binn.multihost
    binn::msg::ClockTick t;
    t.tick(7);
    EXPECT_EQ(round_trip(a, b, "binn/clock", t).tick(), 7u);
    return;
  }
  char self[4096] = {};
  ASSERT_GT(readlink("/proc/self/exe", self, sizeof self - 1), 0);
  const std::string cmd = std::string("unshare -n sh -c 'ip link set lo up && ip link set lo multicast on && "
                                      "ip route add 224.0.0.0/4 dev lo && BINN_DDS_NETNS=1 exec ") +
                          self + " --gtest_filter=DdsProfile.MultiHostProfileInAnIsolatedNetwork' > /dev/null 2>&1";
  if (std::system("unshare -n true > /dev/null 2>&1") != 0) GTEST_SKIP() << "network namespaces not permitted here";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
}  // namespace binn::dds

namespace binn::dds {
namespace {

TEST(DdsConvert, ShapesAndPosesRoundTripAndBadSamplesAreRejected) {
  const lattice::Polygon sq = lattice::rectangle(0, 0, 2, 1);
  const auto back = to_obstacle(to_wire(sq));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(std::get<lattice::Polygon>(*back).v.size(), 4u);
  const auto c = to_obstacle(to_wire(lattice::Circle{{1, 2}, 0.5}));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(std::get<lattice::Circle>(*c).r, 0.5);
  binn::msg::Shape2 bad = to_wire(sq);
  bad.vertices()[1].x(std::nan(""));
  EXPECT_FALSE(to_obstacle(bad).has_value());
  bad = to_wire(lattice::Circle{{0, 0}, -1});
  EXPECT_FALSE(to_obstacle(bad).has_value());
  binn::msg::Shape2 two;
  two.vertices().resize(2);
  EXPECT_FALSE(to_obstacle(two).has_value());

  const lattice::Shape s({lattice::Axis{20, 0.5, false}, lattice::Axis{10, 0.5, false},
                          lattice::Axis{24, 0.2618, true}});
  for (const lattice::Cell cell : {lattice::Cell{0, 0, 0}, lattice::Cell{19, 9, 23}, lattice::Cell{7, 3, 12}}) {
    const auto got = to_cell(s, to_pose(s, cell));
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, cell);
  }
  binn::msg::Pose2D p;
  p.x(100);
  EXPECT_FALSE(to_cell(s, p).has_value()) << "outside the lattice";
  p.x(1);
  p.theta(-0.2618);  // −15° is bin 23
  EXPECT_EQ((*to_cell(s, p))[2], 23);
  p.y(std::numeric_limits<double>::infinity());
  EXPECT_FALSE(to_cell(s, p).has_value());
}

}  // namespace
}  // namespace binn::dds

namespace binn::dds {
namespace {

// Polls `file` (at most 30 s) until it contains `text`.
bool file_gets(const std::filesystem::path& file, const std::string& text) {
  return binn::dds::wait_until([&] {
    std::ifstream f(file);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str().find(text) != std::string::npos;
  }, std::chrono::seconds(30));
}

// `binn echo` as a user runs it: a separate process printing JSON lines of what this test
// writes. On stderr it says when its reader exists, then when it matched the writer.
TEST(DdsEcho, PrintsSamplesOfAnyTopicAsJsonLines) {
  const std::filesystem::path log = std::filesystem::temp_directory_path() / ("binn-echo-" + domain_arg(19) + ".log");
  std::filesystem::remove(log);
  const std::string cmd = std::string(BINN_EXE) + " echo binn/robot/state --count 2 --timeout 20 --domain " + domain_arg(19) + " 2>" +
                          log.string();  // stdout: JSON only
  FILE* out = popen(cmd.c_str(), "r");
  ASSERT_NE(out, nullptr);
  ASSERT_TRUE(file_gets(log, "echo: listening on binn/robot/state (domain " + domain_arg(19) + ")"));
  {
    std::ifstream f(log);
    std::stringstream before;
    before << f.rdbuf();
    EXPECT_EQ(before.str().find("matched"), std::string::npos) << "matched before any writer existed:\n" << before.str();
  }
  {
    Participant p(test_domain(19));
    Writer<binn::msg::RobotState> w(p, "binn/robot/state");
    ASSERT_TRUE(file_gets(log, "echo: binn/robot/state: 1 writer(s) matched"));
    // Both sides: the echo's reader matched this writer (its line), and this writer it (a
    // volatile writer sends nothing to a reader it has not matched yet).
    ASSERT_TRUE(w.wait_for_readers(1, kMatch));
    for (const char* id : {"r1", "r2"}) {
      binn::msg::RobotState s;
      s.robot_id(id);
      s.kind("car");
      s.status(binn::msg::ROBOT_MOVING);
      s.pose().x(1.5);
      w.write(s);
    }
    ASSERT_EQ(w.get()->wait_for_acknowledgments(Duration(10.0)), RETCODE_OK_);
  }
  std::vector<std::string> lines;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, out)) lines.emplace_back(buf);
  const int st = pclose(out);
  EXPECT_EQ(WEXITSTATUS(st), 0);
  ASSERT_EQ(lines.size(), 2u);
  // Two instances (keys r1, r2): DDS orders samples within an instance, not across them.
  const bool r1_first = lines[0].find(R"("robot_id":"r1")") != std::string::npos;
  EXPECT_NE(lines[r1_first ? 0 : 1].find(R"("robot_id":"r1")"), std::string::npos) << lines[0] << lines[1];
  EXPECT_NE(lines[r1_first ? 1 : 0].find(R"("robot_id":"r2")"), std::string::npos) << lines[0] << lines[1];
  EXPECT_NE(lines[0].find(R"("status":"moving")"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(R"("x":1.5)"), std::string::npos) << lines[0];
}

// `binn echo --once --field`: one value of one sample; numbers at 6 significant digits unless
// --full-precision; a field that is not there is exit 2 naming the sample's fields.
// binn echo --list --live: the writers of each topic by participant name, and a topic that is
// not binn's (a stranger's) named as such. The writers here are this test's own participant,
// announced as "binn-robot r9", with a writer on binn/robot/state and one on stranger/commands.
TEST(DdsEcho, ListLiveNamesEachTopicsWriters) {
  set_participant_name("binn-robot r9");
  Participant p(test_domain(48));
  set_participant_name("");
  Writer<binn::msg::RobotState> w(p, "binn/robot/state");
  auto* type = new binn::msg::RobotStatePubSubType();
  eprosima::fastdds::dds::TypeSupport ts(type);
  ASSERT_EQ(ts.register_type(p.get()), RETCODE_OK_);
  auto* topic = p.get()->create_topic("stranger/commands", ts.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  auto* stranger = p.publisher()->create_datawriter(topic, eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT);
  ASSERT_NE(stranger, nullptr);
  const std::string cmd = std::string(BINN_EXE) + " echo --list --live --timeout 4 --domain " + domain_arg(48) + " 2>&1";
  FILE* out = popen(cmd.c_str(), "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, out)) text += buf;
  const int st = pclose(out);
  EXPECT_EQ(WEXITSTATUS(st), 0) << text;
  EXPECT_NE(text.find("domain " + domain_arg(48) + ": 1 other participant(s) after 4.0 s of discovery"), std::string::npos) << text;
  EXPECT_NE(text.find("binn/robot/state           1 writer(s): binn-robot r9\n"), std::string::npos) << text;
  EXPECT_NE(text.find("binn/world/robot_pose      0 writer(s)\n"), std::string::npos) << text;
  EXPECT_NE(text.find("stranger/commands          1 writer(s): binn-robot r9 (not a binn topic; type binn::msg::RobotState)"),
            std::string::npos)
      << text;
  p.publisher()->delete_datawriter(stranger);
  p.get()->delete_topic(topic);
}

TEST(DdsEcho, OnceFieldAndCompactNumbers) {
  auto echo = [](const std::string& args, int n) {
    return std::string(BINN_EXE) + " echo binn/robot/state " + args + " --timeout 20 --domain " + domain_arg(n) + " 2>&1";
  };
  struct Case {
    std::string args;
    int domain;
    std::string want;
    int code;
  };
  const std::vector<Case> cases{
      {"--once --field pose.x", 21, "0.3\n", 0},
      {"--once --field pose.x --full-precision", 22, "0.30000000000000004\n", 0},
      {"--once --field status", 44, "moving\n", 0},
      {"--once --field pose.z", 45, "", 2},
  };
  for (const auto& c : cases) {
    FILE* out = popen(echo(c.args, c.domain).c_str(), "r");
    ASSERT_NE(out, nullptr);
    {
      Participant p(test_domain(c.domain));
      Writer<binn::msg::RobotState> w(p, "binn/robot/state");
      ASSERT_TRUE(w.wait_for_readers(1, kMatch));
      binn::msg::RobotState s;
      s.robot_id("r1");
      s.status(binn::msg::ROBOT_MOVING);
      s.pose().x(0.1 + 0.2);  // 0.30000000000000004
      for (int i = 0; i < 2; ++i) w.write(s);
      w.get()->wait_for_acknowledgments(Duration(10.0));
    }
    std::string text;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, out)) text += buf;
    const int st = pclose(out);
    EXPECT_EQ(WEXITSTATUS(st), c.code) << c.args << ": " << text;
    if (c.code == 0) {
      // stderr carries the "listening" line; the value is the last line.
      EXPECT_GE(text.size(), c.want.size());
      EXPECT_EQ(text.substr(text.size() - std::min(text.size(), c.want.size())), c.want) << c.args << ": " << text;
      EXPECT_EQ(text.find("robot_id"), std::string::npos) << "one field only: " << text;
    } else {
      EXPECT_NE(text.find("--field pose.z: no such field in a binn/robot/state sample; its fields: footprint, kind, next, pose, robot_id, "
                          "status, tick"),
                std::string::npos)
          << text;
    }
  }
}

}  // namespace
}  // namespace binn::dds
