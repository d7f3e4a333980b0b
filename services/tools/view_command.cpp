#include "view_command.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "binn/dds/participant.hpp"
#include "msg_json.hpp"

namespace binn::tools {
namespace {

using nlohmann::json;
namespace m = binn::msg;

std::atomic<bool> g_view_stop{false};

// What the page shows: the latest sample per key of every topic the world and the robots
// write (the landscapes apart: served on their own), robots' trails and the collisions.
class LiveState {
 public:
  static constexpr std::size_t kTrail = 600, kCollisions = 200;

  void map(const m::WorldMap& x) {
    apply([&] { world_ = j(x); });
  }
  void obstacle(const m::Obstacle& x) {
    apply([&] { obstacles_[x.id()] = j(x); });
  }
  void target(const m::Target& x) {
    apply([&] { targets_[x.id()] = j(x); });
  }
  void clock(const m::ClockTick& x) {
    apply([&] { clock_ = j(x); });
  }
  void pose(const m::RobotPose& x) {
    apply([&] {
      Robot& r = robots_[x.robot_id()];
      r.pose = j(x.pose());
      r.joints = x.joints();
      r.tick = x.tick();
      const double px = x.pose().x(), py = x.pose().y();
      if (r.trail.empty() || std::hypot(px - r.trail.back()[0], py - r.trail.back()[1]) > 0.02) {
        r.trail.push_back({px, py});
        if (r.trail.size() > kTrail) r.trail.pop_front();
      }
    });
  }
  void state(const m::RobotState& x) {
    apply([&] {
      Robot& r = robots_[x.robot_id()];
      r.kind = x.kind();
      r.status = status(x.status());
      r.footprint = j(x.footprint());
      if (r.pose.is_null()) r.pose = j(x.pose());
    });
  }
  void collision(const m::CollisionEvent& x) {
    apply([&] {
      collisions_.push_back(j(x));
      if (collisions_.size() > kCollisions) collisions_.pop_front();
      ++collision_count_;
    });
  }
  void summary(const m::RunSummary& x) {
    apply([&] { summary_ = j(x); });
  }
  void landscape(const m::LandscapeSlice& x) {
    apply([&] { landscapes_[x.robot_id()] = x; });
  }

  json state_json(int domain) const {
    std::lock_guard<std::mutex> l(m_);
    json robots = json::array();
    for (const auto& [id, r] : robots_) {
      json trail = json::array();
      for (const auto& p : r.trail) trail.push_back({p[0], p[1]});
      robots.push_back({{"id", id}, {"kind", r.kind}, {"status", r.status}, {"pose", r.pose}, {"tick", r.tick},
                        {"footprint", r.footprint}, {"joints", r.joints}, {"trail", trail}});
    }
    json obstacles = json::array(), targets = json::array(), collisions = json::array(), landscapes = json::array();
    for (const auto& [id, o] : obstacles_) obstacles.push_back(o);
    for (const auto& [id, t] : targets_) targets.push_back(t);
    for (const auto& c : collisions_) collisions.push_back(c);
    for (const auto& [id, s] : landscapes_) landscapes.push_back(id);
    return {{"domain", domain},         {"updates", updates_},       {"world", world_},
            {"clock", clock_},          {"obstacles", obstacles},    {"targets", targets},
            {"robots", robots},         {"collisions", collisions},  {"collision_count", collision_count_},
            {"summary", summary_},      {"landscapes", landscapes}};
  }
  /// The robot's latest landscape slice, or null.
  json landscape_json(const std::string& id) const {
    std::lock_guard<std::mutex> l(m_);
    const auto it = landscapes_.find(id);
    if (it == landscapes_.end()) return nullptr;
    json out = j(it->second);
    out["resolution"] = world_.is_null() ? json(nullptr) : world_["resolution"];
    return out;
  }

 private:
  // A sample's change to the state, under the lock, counted.
  template <class F>
  void apply(F&& change) {
    std::lock_guard<std::mutex> l(m_);
    change();
    ++updates_;
  }
  struct Robot {
    std::string kind, status{"?"};
    json pose, footprint;
    std::vector<double> joints;
    std::uint64_t tick{0};
    std::deque<std::array<double, 2>> trail;
  };
  mutable std::mutex m_;
  json world_, clock_, summary_;
  std::map<std::string, json> obstacles_, targets_;
  std::map<std::string, Robot> robots_;
  std::deque<json> collisions_;
  std::map<std::string, m::LandscapeSlice> landscapes_;
  std::uint64_t updates_{0}, collision_count_{0};
};

struct ViewArgs {
  int domain{0};
  std::string profile;
  std::string bind{"127.0.0.1"};
  int port{8765};
  double duration{0};
};

// Reads every topic the page shows until stop: a reader per topic, drained every 20 ms.
void listen(const ViewArgs& a, LiveState& st, std::atomic<bool>& stop, std::atomic<bool>& ready) {
  dds::Participant p(a.domain, a.profile.empty() ? dds::default_profile_file() : a.profile);
  dds::Reader<m::WorldMap> map(p, "binn/world/map");
  dds::Reader<m::Obstacle> obstacles(p, "binn/world/obstacles");
  dds::Reader<m::Target> targets(p, "binn/world/targets");
  dds::Reader<m::ClockTick> clock(p, "binn/clock");
  dds::Reader<m::RobotPose> poses(p, "binn/world/robot_pose");
  dds::Reader<m::RobotState> states(p, "binn/robot/state");
  dds::Reader<m::CollisionEvent> collisions(p, "binn/world/collisions");
  dds::Reader<m::RunSummary> summary(p, "binn/world/summary");
  dds::Reader<m::LandscapeSlice> landscapes(p, "binn/robot/landscape");
  ready = true;
  while (!stop && !g_view_stop) {
    for (const auto& s : map.take()) st.map(s);
    for (const auto& s : obstacles.take()) st.obstacle(s);
    for (const auto& s : targets.take()) st.target(s);
    for (const auto& s : poses.take()) st.pose(s);
    for (const auto& s : states.take()) st.state(s);
    for (const auto& s : collisions.take()) st.collision(s);
    for (const auto& s : landscapes.take()) st.landscape(s);
    for (const auto& s : summary.take()) st.summary(s);
    for (const auto& s : clock.take()) st.clock(s);  // last: the tick shown has its poses
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

int run_view(const ViewArgs& a) {
  LiveState st;
  httplib::Server svr;
  svr.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(view_page(), "text/html; charset=utf-8"); });
  svr.Get("/state", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(st.state_json(a.domain).dump(), "application/json");
  });
  svr.Get("/landscape", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    if (!req.has_param("robot")) {
      res.status = 400;
      res.set_content(R"({"error": "give ?robot=ID"})", "application/json");
      return;
    }
    const json l = st.landscape_json(req.get_param_value("robot"));
    if (l.is_null()) res.status = 404;
    res.set_content(l.is_null() ? json{{"error", "no landscape from robot '" + req.get_param_value("robot") + "' yet"}}.dump()
                                : l.dump(),
                    "application/json");
  });
  // The port first: a taken one ends the command before it joins the domain.
  const int port = a.port == 0 ? svr.bind_to_any_port(a.bind) : (svr.bind_to_port(a.bind, a.port) ? a.port : -1);
  if (port <= 0) {
    spdlog::error("view: cannot listen on {}:{} (the port is taken, or the address is not one of this host's)", a.bind, a.port);
    return 3;
  }
  std::atomic<bool> stop{false}, ready{false};
  std::string dds_error;
  std::thread dds_thread([&] {
    try {
      listen(a, st, stop, ready);
    } catch (const std::exception& e) {
      dds_error = e.what();
      stop = true;
      ready = true;
    }
  });
  while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!dds_error.empty()) {
    dds_thread.join();
    spdlog::error("view: {}", dds_error);
    return 3;
  }
  std::printf("binn view: http://%s:%d/ (domain %d; Ctrl-C ends it)\n", a.bind.c_str(), port, a.domain);
  std::fflush(stdout);
  std::signal(SIGINT, [](int) { g_view_stop = true; });
  std::signal(SIGTERM, [](int) { g_view_stop = true; });
  std::thread watcher([&] {  // ends the server on a signal, the --duration, or a DDS failure
    const auto t0 = std::chrono::steady_clock::now();
    while (!g_view_stop && !stop) {
      if (a.duration > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= a.duration) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    svr.stop();
  });
  svr.listen_after_bind();
  stop = true;
  watcher.join();
  dds_thread.join();
  if (!dds_error.empty()) {
    spdlog::error("view: {}", dds_error);
    return 3;
  }
  return 0;
}

}  // namespace

void add_view_command(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "view",
      "Serve a read-only web page of the system on a DDS domain, live: the map, obstacles, targets, robots with "
      "their footprints and trails, collisions, tick and time, each robot's state, and one robot's landscape "
      "(docs/view.md). Open the printed URL in a browser.\n"
      "Exit codes: 0 ended (Ctrl-C, --duration), 2 bad usage, 3 a system failure (the port is taken, DDS).");
  auto args = std::make_shared<ViewArgs>();
  cmd->add_option("--domain", args->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--profile", args->profile, "Fast DDS XML profile file (default: deploy/dds/binn-local.xml)");
  cmd->add_option("--bind", args->bind, "address to listen on (127.0.0.1: this host only; 0.0.0.0: every interface)")
      ->capture_default_str();
  cmd->add_option("--port", args->port, "TCP port (0: any free one, printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--duration", args->duration, "end after this many seconds (0: run until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([args, exit_code]() {
    try {
      dds::set_participant_name("binn view");
      *exit_code = run_view(*args);
    } catch (const dds::DdsError& e) {
      spdlog::error("view: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
