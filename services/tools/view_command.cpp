#include "view_command.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <cstring>
#include <cerrno>
#include <memory>
#include <type_traits>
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
// write (the landscapes apart: served on their own), robots' trails and the collisions. Built
// from samples as JSON (msg_json), live from DDS or replayed from a recording.
class LiveState {
 public:
  static constexpr std::size_t kTrail = 600, kCollisions = 200;

  /// One sample of `topic` (binn echo's JSON of it); topics the page does not show are ignored.
  void apply(const std::string& topic, const json& s) {
    std::lock_guard<std::mutex> l(m_);
    ++updates_;
    if (topic == "binn/world/map") {
      world_ = s;
    } else if (topic == "binn/world/obstacles") {
      obstacles_[s.at("id").get<std::string>()] = s;
    } else if (topic == "binn/world/targets") {
      targets_[s.at("id").get<std::string>()] = s;
    } else if (topic == "binn/clock") {
      clock_ = s;
    } else if (topic == "binn/world/robot_pose") {
      Robot& r = robots_[s.at("robot_id").get<std::string>()];
      r.pose = s.at("pose");
      r.joints = s.at("joints").get<std::vector<double>>();
      r.tick = s.at("tick").get<std::uint64_t>();
      const double px = r.pose.at("x").get<double>(), py = r.pose.at("y").get<double>();
      if (r.trail.empty() || std::hypot(px - r.trail.back()[0], py - r.trail.back()[1]) > 0.02) {
        r.trail.push_back({px, py});
        if (r.trail.size() > kTrail) r.trail.pop_front();
      }
    } else if (topic == "binn/robot/state") {
      Robot& r = robots_[s.at("robot_id").get<std::string>()];
      r.kind = s.at("kind").get<std::string>();
      r.status = s.at("status").get<std::string>();
      r.footprint = s.at("footprint");
      if (r.pose.is_null()) r.pose = s.at("pose");
    } else if (topic == "binn/world/collisions") {
      collisions_.push_back(s);
      if (collisions_.size() > kCollisions) collisions_.pop_front();
      ++collision_count_;
    } else if (topic == "binn/world/summary") {
      summary_ = s;
    } else if (topic == "binn/robot/landscape") {
      landscapes_[s.at("robot_id").get<std::string>()] = s;
    } else {
      --updates_;
    }
  }

  json state_json(const json& info) const {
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
    json out = info;
    out.update({{"updates", updates_},      {"world", world_},           {"clock", clock_},
                {"obstacles", obstacles},   {"targets", targets},        {"robots", robots},
                {"collisions", collisions}, {"collision_count", collision_count_}, {"summary", summary_},
                {"landscapes", landscapes}});
    return out;
  }
  /// The robot's latest landscape slice, or null.
  json landscape_json(const std::string& id) const {
    std::lock_guard<std::mutex> l(m_);
    const auto it = landscapes_.find(id);
    if (it == landscapes_.end()) return nullptr;
    json out = it->second;
    out["resolution"] = world_.is_null() ? json(nullptr) : world_["resolution"];
    return out;
  }

 private:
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
  std::map<std::string, json> landscapes_;
  std::uint64_t updates_{0}, collision_count_{0};
};

// The recording (docs/view.md "Recording"): a JSON-lines file, a header line, then one line per
// sample as it arrived: {"t": seconds since the recording began, "topic", "sample"}.
class Recorder {
 public:
  Recorder(const std::string& file, int domain) : file_(file), out_(file) {
    if (!out_) throw RecordingError(file + ": cannot write: " + std::strerror(errno));
    out_ << json{{"binn_recording", 1}, {"domain", domain}}.dump() << "\n";
  }
  void write(double t, const std::string& topic, const json& sample) {
    std::lock_guard<std::mutex> l(m_);
    out_ << json{{"t", t}, {"topic", topic}, {"sample", sample}}.dump() << "\n";
  }
  /// Flushes; @throws RecordingError when a write failed (a full disk).
  void close() {
    std::lock_guard<std::mutex> l(m_);
    out_.flush();
    if (!out_) throw RecordingError(file_ + ": write failed: " + std::strerror(errno));
    out_.close();
  }

 private:
  std::string file_;
  std::ofstream out_;
  std::mutex m_;
};

struct ViewArgs {
  int domain{0};
  std::string profile;
  std::string bind{"127.0.0.1"};
  int port{8765};
  double duration{0};
  std::string record;  ///< live: also write every sample to this recording
  std::string replay;  ///< a run folder or a recording: replay it (no DDS)
  std::string security;  ///< DDS Security folder: join as its observer
};

using Clock = std::chrono::steady_clock;

// Reads every topic until stop: a reader per topic, drained every 20 ms (2 ms when
// recording, with readers that keep every sample until taken). Each round's samples are put
// in the order their writers wrote them (source timestamps: the world writes a tick's poses
// after the tick before's clock, and they can arrive in one round), then applied to the state
// as JSON and, when recording, written with that time, in seconds since the recorder began
// (never earlier than the line before: a sample written before the recorder began, as the
// transient-local map, counts as at its start).
void listen(const ViewArgs& a, LiveState& st, Recorder* rec, std::atomic<bool>& stop, std::atomic<bool>& ready) {
  dds::Participant p(a.domain, a.profile.empty() ? dds::default_profile_file() : a.profile);
  const dds::History h = rec ? dds::History::KeepAll : dds::History::Topic;
  struct Taken {
    double stamp;
    const char* topic;
    json sample;
  };
  std::vector<Taken> round;
  std::vector<std::function<void()>> drains;
  auto add = [&](auto tag, const char* topic) {
    using T = typename decltype(tag)::type;
    auto r = std::make_shared<dds::Reader<T>>(p, topic, false, dds::Filter{}, h);
    drains.push_back([r, topic, &round] {
      for (const auto& [s, stamp] : r->take_stamped()) round.push_back({stamp, topic, j(s)});
    });
  };
  add(std::type_identity<m::WorldMap>{}, "binn/world/map");
  add(std::type_identity<m::Obstacle>{}, "binn/world/obstacles");
  add(std::type_identity<m::Target>{}, "binn/world/targets");
  add(std::type_identity<m::RobotPose>{}, "binn/world/robot_pose");
  add(std::type_identity<m::RobotState>{}, "binn/robot/state");
  add(std::type_identity<m::CollisionEvent>{}, "binn/world/collisions");
  add(std::type_identity<m::LandscapeSlice>{}, "binn/robot/landscape");
  if (rec) {  // shown nowhere on the page, but part of the run
    add(std::type_identity<m::Command>{}, "binn/robot/command");
    add(std::type_identity<m::Intent>{}, "binn/robot/intent");
    add(std::type_identity<m::IntentSet>{}, "binn/world/intents");
  }
  add(std::type_identity<m::RunSummary>{}, "binn/world/summary");
  add(std::type_identity<m::ClockTick>{}, "binn/clock");
  const double began = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  double last = 0;
  auto drain_all = [&] {
    round.clear();
    for (auto& d : drains) d();
    std::stable_sort(round.begin(), round.end(), [](const Taken& x, const Taken& y) { return x.stamp < y.stamp; });
    for (const auto& t : round) {
      last = std::max(last, t.stamp - began);
      if (rec) rec->write(last, t.topic, t.sample);
      st.apply(t.topic, t.sample);
    }
  };
  ready = true;
  const auto period = std::chrono::milliseconds(rec ? 2 : 20);
  while (!stop && !g_view_stop) {
    drain_all();
    std::this_thread::sleep_for(period);
  }
  drain_all();  // what arrived before the end
}

// A recording replayed: the state at any time of it, built by applying its samples in order
// (forward from the last request, from the start when going back).
class Replay {
 public:
  explicit Replay(std::vector<RecordedSample> samples) : samples_(std::move(samples)), st_(std::make_unique<LiveState>()) {}
  double duration() const { return samples_.empty() ? 0.0 : samples_.back().t; }
  /// [simulated time, recording time] of every clock tick: the page plays a replay in simulated time.
  json clock() const {
    json out = json::array();
    for (const auto& s : samples_)
      if (s.topic == "binn/clock") out.push_back({s.sample.at("time"), s.t});
    return out;
  }
  /// Where a replay starts: the first clock tick (the world's map, the robots' first states are in by then).
  double start() const {
    for (const auto& s : samples_)
      if (s.topic == "binn/clock") return s.t;
    return 0.0;
  }
  template <class F>
  auto at(double t, F&& read) {
    std::lock_guard<std::mutex> l(m_);
    if (t < t_) {
      st_ = std::make_unique<LiveState>();
      next_ = 0;
    }
    for (; next_ < samples_.size() && samples_[next_].t <= t; ++next_) st_->apply(samples_[next_].topic, samples_[next_].sample);
    t_ = t;
    return read(*st_);
  }

 private:
  std::vector<RecordedSample> samples_;
  std::unique_ptr<LiveState> st_;
  std::size_t next_{0};
  double t_{0};
  std::mutex m_;
};

void landscape_reply(const httplib::Request& req, httplib::Response& res, const std::function<json(const std::string&)>& get) {
  res.set_header("Cache-Control", "no-store");
  if (!req.has_param("robot")) {
    res.status = 400;
    res.set_content(R"({"error": "give ?robot=ID"})", "application/json");
    return;
  }
  const std::string id = req.get_param_value("robot");
  const json l = get(id);
  if (l.is_null()) res.status = 404;
  res.set_content(l.is_null() ? json{{"error", "no landscape from robot '" + id + "' yet"}}.dump() : l.dump(), "application/json");
}

double time_param(const httplib::Request& req, double otherwise) {
  if (!req.has_param("t")) return otherwise;
  try {
    return std::stod(req.get_param_value("t"));
  } catch (const std::exception&) {
    return otherwise;
  }
}

int run_view(const ViewArgs& a) {
  std::unique_ptr<Replay> replay;
  json info{{"mode", "live"}, {"domain", a.domain}};
  if (!a.replay.empty()) {
    const std::string file = recording_file(a.replay);
    replay = std::make_unique<Replay>(read_recording(file));
    info = {{"mode", "replay"}, {"recording", file}, {"duration", replay->duration()}, {"start", replay->start()}};
  }
  LiveState st;
  httplib::Server svr;
  svr.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(view_page(), "text/html; charset=utf-8"); });
  // /info once per page: with a replay's tick times (every /state carries the rest of it).
  json page_info = info;
  if (replay) page_info["clock"] = replay->clock();
  const std::string info_text = page_info.dump();
  svr.Get("/info", [&](const httplib::Request&, httplib::Response& res) { res.set_content(info_text, "application/json"); });
  svr.Get("/state", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    if (replay) {
      const double t = time_param(req, replay->duration());
      json out = replay->at(t, [&](const LiveState& s) { return s.state_json(info); });
      out["t"] = t;
      res.set_content(out.dump(), "application/json");
    } else {
      res.set_content(st.state_json(info).dump(), "application/json");
    }
  });
  svr.Get("/landscape", [&](const httplib::Request& req, httplib::Response& res) {
    if (replay) {
      const double t = time_param(req, replay->duration());
      landscape_reply(req, res, [&](const std::string& id) { return replay->at(t, [&](const LiveState& s) { return s.landscape_json(id); }); });
    } else {
      landscape_reply(req, res, [&](const std::string& id) { return st.landscape_json(id); });
    }
  });
  // The port first: a taken one ends the command before it joins the domain.
  const int port = a.port == 0 ? svr.bind_to_any_port(a.bind) : (svr.bind_to_port(a.bind, a.port) ? a.port : -1);
  if (port <= 0) {
    spdlog::error("view: cannot listen on {}:{} (the port is taken, or the address is not one of this host's)", a.bind, a.port);
    return 3;
  }
  std::unique_ptr<Recorder> rec;
  if (!a.record.empty()) rec = std::make_unique<Recorder>(a.record, a.domain);
  std::atomic<bool> stop{false}, ready{replay != nullptr};
  std::string dds_error;
  std::thread dds_thread;
  if (!replay)
    dds_thread = std::thread([&] {
      try {
        listen(a, st, rec.get(), stop, ready);
      } catch (const std::exception& e) {
        dds_error = e.what();
        stop = true;
        ready = true;
      }
    });
  while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  auto finish = [&]() -> int {
    if (dds_thread.joinable()) dds_thread.join();
    int code = 0;
    if (rec) {
      try {
        rec->close();
      } catch (const RecordingError& e) {
        spdlog::error("view: {}", e.what());
        code = 3;
      }
    }
    if (!dds_error.empty()) {
      spdlog::error("view: {}", dds_error);
      code = 3;
    }
    return code;
  };
  if (!dds_error.empty()) return finish();
  if (replay)
    std::printf("binn view: http://%s:%d/ (replaying %s, %.1f s; Ctrl-C ends it)\n", a.bind.c_str(), port,
                info["recording"].get<std::string>().c_str(), replay->duration());
  else
    std::printf("binn view: http://%s:%d/ (domain %d%s; Ctrl-C ends it)\n", a.bind.c_str(), port, a.domain,
                rec ? (", recording to " + a.record).c_str() : "");
  std::fflush(stdout);
  std::signal(SIGINT, [](int) { g_view_stop = true; });
  std::signal(SIGTERM, [](int) { g_view_stop = true; });
  std::thread watcher([&] {  // ends the server on a signal, the --duration, or a DDS failure
    const auto t0 = Clock::now();
    while (!g_view_stop && !stop) {
      if (a.duration > 0 && std::chrono::duration<double>(Clock::now() - t0).count() >= a.duration) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    svr.stop();
  });
  svr.listen_after_bind();
  stop = true;
  watcher.join();
  return finish();
}

}  // namespace

std::string recording_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::is_directory(path)) {
    const fs::path f = fs::path(path) / "recording.jsonl";
    if (!fs::exists(f))
      throw RecordingError(path + ": no recording.jsonl in this run folder (record a run with binn launch --record)");
    return f.string();
  }
  if (!fs::exists(path)) throw RecordingError(path + ": no such run folder or recording");
  return path;
}

std::vector<RecordedSample> read_recording(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw RecordingError(file + ": cannot read: " + std::strerror(errno));
  std::vector<RecordedSample> out;
  std::string line;
  int n = 0;
  double last = 0;
  while (std::getline(in, line)) {
    ++n;
    json v;
    try {
      v = json::parse(line);
    } catch (const json::exception& e) {
      throw RecordingError(file + ":" + std::to_string(n) + ": not a JSON line (" + e.what() + ")");
    }
    if (n == 1) {
      if (!v.is_object() || !v.contains("binn_recording"))
        throw RecordingError(file + ":1: expected the header {\"binn_recording\": 1, …}: not a binn recording");
      if (v["binn_recording"] != 1)
        throw RecordingError(file + ":1: binn_recording " + v["binn_recording"].dump() + ": this binn reads version 1");
      continue;
    }
    if (!v.is_object() || !v.contains("t") || !v["t"].is_number() || !v.contains("topic") || !v["topic"].is_string() ||
        !v.contains("sample") || !v["sample"].is_object())
      throw RecordingError(file + ":" + std::to_string(n) + ": expected {\"t\": seconds, \"topic\": name, \"sample\": {…}}");
    const double t = v["t"].get<double>();
    if (t < last) throw RecordingError(file + ":" + std::to_string(n) + ": t = " + std::to_string(t) + " is before the line above's");
    last = t;
    out.push_back({t, v["topic"].get<std::string>(), std::move(v["sample"])});
  }
  if (n == 0) throw RecordingError(file + ": empty (expected the header line {\"binn_recording\": 1, …})");
  return out;
}

void add_view_command(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "view",
      "Serve a read-only web page of the system on a DDS domain, live: the map, obstacles, targets, robots with "
      "their footprints and trails, collisions, tick and time, each robot's state, and one robot's landscape "
      "(docs/view.md); or, given a run folder (binn launch --record) or a recording, replay it in the same page with a "
      "time slider. Open the printed URL in a browser.\n"
      "Exit codes: 0 ended (Ctrl-C, --duration), 2 bad usage or a bad recording (the line at fault), 3 a system failure "
      "(the port is taken, DDS, the recording could not be written).");
  auto args = std::make_shared<ViewArgs>();
  cmd->add_option("run", args->replay, "a run folder with a recording.jsonl, or a recording: replay it instead of joining a domain");
  cmd->add_option("--domain", args->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--profile", args->profile, binn::dds::kProfileOptionHelp);
  cmd->add_option("--bind", args->bind, "address to listen on (127.0.0.1: this host only; 0.0.0.0: every interface)")
      ->capture_default_str();
  cmd->add_option("--port", args->port, "TCP port (0: any free one, printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--duration", args->duration, "end after this many seconds (0: run until Ctrl-C)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--record", args->record, "live: also write every sample of every topic to this file (docs/view.md \"Recording\")");
  cmd->add_option("--security", args->security, std::string(binn::dds::kSecurityOptionHelp) + "; binn view joins as its observer");
  cmd->callback([args, exit_code]() {
    if (!args->replay.empty() && !args->record.empty())
      throw CLI::ValidationError("view", "--record records a live domain; a replay has its recording already");
    try {
      if (args->replay.empty()) dds::set_participant_name("binn view");
      if (args->replay.empty()) dds::use_security_option(args->security, dds::Identity::observer());
      *exit_code = run_view(*args);
    } catch (const dds::DdsError& e) {
      spdlog::error("view: {}", e.what());
      *exit_code = 2;
    } catch (const RecordingError& e) {
      spdlog::error("view: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
