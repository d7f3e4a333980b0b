#include "echo_command.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <vector>
#include <nlohmann/json.hpp>

#include "binn/dds/participant.hpp"
#include "msg_json.hpp"
#include "view_command.hpp"

namespace binn::tools {
namespace {

using nlohmann::json;
namespace m = binn::msg;
namespace fdds = eprosima::fastdds::dds;

// Numbers as a person reads them: 6 significant digits (a footprint's 0.30000000000000004 is 0.3).
json compact(const json& v) {
  if (v.is_number_float()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return std::strtod(b, nullptr);
  }
  if (v.is_array() || v.is_object()) {
    json out = v;
    for (auto& x : out) x = compact(x);
    return out;
  }
  return v;
}

// The value at a dotted path ("pose.x", "candidates.0.y"), or null when there is none.
const json* field_of(const json& v, const std::string& path) {
  const json* at = &v;
  std::size_t from = 0;
  while (from <= path.size()) {
    const auto dot = path.find('.', from);
    const std::string part = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    if (at->is_object()) {
      const auto it = at->find(part);
      if (it == at->end()) return nullptr;
      at = &*it;
    } else if (at->is_array()) {
      if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return nullptr;
      const auto i = std::stoul(part);
      if (i >= at->size()) return nullptr;
      at = &(*at)[i];
    } else {
      return nullptr;
    }
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  return at;
}

std::string keys_of(const json& v) {
  std::string out;
  for (auto it = v.begin(); v.is_object() && it != v.end(); ++it) out += (out.empty() ? "" : ", ") + it.key();
  return out;
}

struct EchoArgs {
  std::string topic;
  bool list{false};
  bool live{false};
  bool once{false};
  bool rate{false};
  bool full_precision{false};
  std::string field;
  int count{0};
  int domain{0};
  double timeout{0};
  std::string profile;
  std::string from;  ///< a run folder or recording: print its recorded samples instead of joining a domain
  std::string security;        ///< DDS Security folder
  std::string identity{"observer"};  ///< its identity to join as
};

// One sample as echo prints it: the JSON (6 significant digits unless --full-precision), or
// its --field. False (after the message) when the sample has no such field.
bool print_sample(const EchoArgs& a, const json& sample) {
  const json v = a.full_precision ? sample : compact(sample);
  if (a.field.empty()) {
    std::cout << v.dump() << "\n" << std::flush;
  } else if (const json* f = field_of(v, a.field)) {
    std::cout << (f->is_string() ? f->get<std::string>() : f->dump()) << "\n" << std::flush;
  } else {
    spdlog::error("echo: --field {}: no such field in a {} sample; its fields: {}", a.field, a.topic, keys_of(v));
    return false;
  }
  return true;
}

// binn echo --from RUN_DIR TOPIC: the topic's samples of a recording, in the order recorded.
int echo_from(const EchoArgs& a) {
  (void)dds::topic(a.topic);  // an unknown topic: the list of topics
  int printed = 0;
  for (const auto& s : read_recording(recording_file(a.from))) {
    if (s.topic != a.topic) continue;
    if (!print_sample(a, s.sample)) return 2;
    if (a.count > 0 && ++printed >= a.count) return 0;
  }
  if (a.count > 0 && printed < a.count) {
    spdlog::error("echo: {} sample(s) of {} in the recording, {} expected", printed, a.topic, a.count);
    return 1;
  }
  return 0;
}

std::atomic<bool> g_echo_stop{false};

template <class T>
int echo(const EchoArgs& a) {
  dds::Participant p(a.domain, a.profile.empty() ? dds::default_profile_file() : a.profile);
  dds::Reader<T> r(p, a.topic);
  // "listening on" says the reader exists; "N writer(s) matched" says it now hears those
  // writers (docs/topics.md: a volatile sample reaches a reader once both sides matched).
  spdlog::info("echo: listening on {} (domain {})", a.topic, a.domain);
  int matched = 0;
  auto report_matched = [&] {
    if (const int now = r.matched(); now != matched) {
      matched = now;
      spdlog::info("echo: {}: {} writer(s) matched", a.topic, matched);
    }
  };
  // Ctrl-C or SIGTERM ends the echo cleanly (the participant removes its shared memory).
  std::signal(SIGINT, [](int) { g_echo_stop = true; });
  std::signal(SIGTERM, [](int) { g_echo_stop = true; });
  int printed = 0;
  const auto start = std::chrono::steady_clock::now();
  // --rate: the topic's frequency, once a second, as `ros2 topic hz` prints it.
  using Clock = std::chrono::steady_clock;
  std::vector<double> gaps;  // seconds between samples in the current second's window
  std::optional<Clock::time_point> last_sample, first_sample;
  Clock::time_point window = Clock::now();
  auto report = [&] {
    if (gaps.empty()) {
      std::printf("%s: no new samples\n", a.topic.c_str());
    } else {
      double sum = 0, lo = gaps[0], hi = gaps[0], sq = 0;
      for (const double g : gaps) sum += g, lo = std::min(lo, g), hi = std::max(hi, g);
      const double mean = sum / static_cast<double>(gaps.size());
      for (const double g : gaps) sq += (g - mean) * (g - mean);
      std::printf("%s: average rate %.3f Hz, min %.4f s, max %.4f s, std dev %.4f s, window %zu\n", a.topic.c_str(),
                  mean > 0 ? 1.0 / mean : 0.0, lo, hi, std::sqrt(sq / static_cast<double>(gaps.size())), gaps.size());
    }
    std::fflush(stdout);
    gaps.clear();
    window = Clock::now();
  };
  while ((a.count == 0 || printed < a.count) && !g_echo_stop) {
    if (a.timeout > 0) {
      const double left = a.timeout - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (left <= 0) break;
      r.wait(std::chrono::milliseconds(static_cast<long>(std::min(left, 0.1) * 1000) + 1));
    } else {
      r.wait(std::chrono::milliseconds(100));
    }
    report_matched();
    for (const auto& s : r.take()) {
      if (a.rate) {
        const auto now = Clock::now();
        if (last_sample) gaps.push_back(std::chrono::duration<double>(now - *last_sample).count());
        if (!first_sample) first_sample = now;
        last_sample = now;
      } else if (!print_sample(a, j(s))) {
        return 2;
      }
      if (a.count > 0 && ++printed >= a.count) break;
    }
    if (a.rate && Clock::now() - window >= std::chrono::seconds(1)) report();
  }
  if (a.rate && printed > 0) {
    const double span = first_sample && last_sample ? std::chrono::duration<double>(*last_sample - *first_sample).count() : 0.0;
    std::printf("%s: %d sample(s)%s\n", a.topic.c_str(), printed,
                printed > 1 && span > 0 ? fmt::format(" over {:.3f} s, {:.3f} Hz", span, (printed - 1) / span).c_str() : "");
  }
  if (a.count > 0 && printed < a.count) {
    spdlog::error("echo: {} sample(s) of {} in {} s, {} expected", printed, a.topic, a.timeout, a.count);
    return 1;
  }
  return 0;
}

// The domain's participants and writers as discovery reports them (binn echo --list --live).
class Discovery : public fdds::DomainParticipantListener {
 public:
  struct Writer {
    std::string topic, type;
  };
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::lock_guard<std::mutex> l(m_);
    const auto prefix = info.info.m_guid.guidPrefix;
    if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
      names_[prefix] = info.info.m_participantName.to_string();
      return;
    }
    names_.erase(prefix);  // left or dropped: its writers with it
    for (auto it = writers_.begin(); it != writers_.end();) it = it->first.guidPrefix == prefix ? writers_.erase(it) : std::next(it);
  }
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    std::lock_guard<std::mutex> l(m_);
    if (info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER)
      writers_[info.info.guid()] = {info.info.topicName().to_string(), info.info.typeName().to_string()};
    else
      writers_.erase(info.info.guid());
  }
  /// Per topic: the writers' participant names ("?" where it announced none), sorted.
  std::map<std::string, std::vector<std::string>> by_topic(std::map<std::string, std::string>* types) const {
    std::lock_guard<std::mutex> l(m_);
    std::map<std::string, std::vector<std::string>> out;
    for (const auto& [guid, w] : writers_) {
      const auto n = names_.find(guid.guidPrefix);
      out[w.topic].push_back(n == names_.end() || n->second.empty() ? "?" : n->second);
      (*types)[w.topic] = w.type;
    }
    for (auto& [t, v] : out) std::sort(v.begin(), v.end());
    return out;
  }
  std::size_t participants() const {
    std::lock_guard<std::mutex> l(m_);
    return names_.size();
  }

 private:
  mutable std::mutex m_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;
  std::map<eprosima::fastrtps::rtps::GUID_t, Writer> writers_;
};

// "binn-robot r1, binn-robot r2, binn-world swap" (runs of one name counted: "binn-robot r1 ×2").
std::string names_text(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size();) {
    std::size_t k = i;
    while (k < names.size() && names[k] == names[i]) ++k;
    out += (out.empty() ? "" : ", ") + names[i] + (k - i > 1 ? " x" + std::to_string(k - i) : "");
    i = k;
  }
  return out;
}

// binn echo --list --live: join the domain, listen to discovery for `timeout` seconds, then
// print every binn topic with its live writers, and any other topic written on the domain.
int list_live(const EchoArgs& a) {
  Discovery d;
  dds::set_participant_name("binn echo --list");
  dds::Participant p(a.domain, a.profile.empty() ? dds::default_profile_file() : a.profile, "", 0.0, &d);
  const double wait = a.timeout > 0 ? a.timeout : 3.0;
  std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  std::map<std::string, std::string> types;
  const auto writers = d.by_topic(&types);
  std::printf("domain %d: %zu other participant(s) after %.1f s of discovery\n", a.domain, d.participants(), wait);
  for (const auto& t : dds::topics()) {
    const auto it = writers.find(t.name);
    const std::size_t n = it == writers.end() ? 0 : it->second.size();
    std::printf("%-24s %3zu writer(s)%s%s\n", t.name, n, n ? ": " : "", n ? names_text(it->second).c_str() : "");
  }
  for (const auto& [topic, names] : writers) {
    bool ours = false;
    for (const auto& t : dds::topics()) ours = ours || topic == t.name;
    if (!ours)
      std::printf("%-24s %3zu writer(s): %s (not a binn topic; type %s)\n", topic.c_str(), names.size(), names_text(names).c_str(),
                  types[topic].c_str());
  }
  std::fflush(stdout);
  return 0;
}

int run(const EchoArgs& a) {
  const std::string type = dds::topic(a.topic).type;
  if (type == "binn::msg::WorldMap") return echo<m::WorldMap>(a);
  if (type == "binn::msg::Obstacle") return echo<m::Obstacle>(a);
  if (type == "binn::msg::Target") return echo<m::Target>(a);
  if (type == "binn::msg::ClockTick") return echo<m::ClockTick>(a);
  if (type == "binn::msg::RobotPose") return echo<m::RobotPose>(a);
  if (type == "binn::msg::Command") return echo<m::Command>(a);
  if (type == "binn::msg::RobotState") return echo<m::RobotState>(a);
  if (type == "binn::msg::CollisionEvent") return echo<m::CollisionEvent>(a);
  if (type == "binn::msg::RunSummary") return echo<m::RunSummary>(a);
  if (type == "binn::msg::Intent") return echo<m::Intent>(a);
  if (type == "binn::msg::IntentSet") return echo<m::IntentSet>(a);
  return echo<m::LandscapeSlice>(a);
}

}  // namespace

void add_echo_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EchoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "echo",
      "Print samples of a binn topic as JSON lines (any binn topic; docs/topics.md), or list the topics.\n"
      "Exit codes: 0 done, 1 fewer than --count samples before --timeout, 2 bad input or usage, 3 a DDS or system\n"
      "failure (the message says which).");
  cmd->add_option("topic", args->topic, "topic name, e.g. binn/robot/state");
  cmd->add_flag("--list", args->list, "list the topics, their types and QoS");
  cmd->add_flag("--live", args->live,
                "with --list: join --domain, listen to discovery for --timeout seconds (default 3) and list each topic's live "
                "writers by participant name (binn-world NAME, binn-robot ID), and any other topic written on the domain");
  cmd->add_option("--field", args->field, "print only this field of each sample, a dotted path: pose.x, candidates.0.y, status");
  cmd->add_flag("--once", args->once, "print one sample and exit (--count 1)");
  cmd->add_flag("--rate", args->rate,
                "print the topic's frequency once a second instead of its samples (average, min/max gap, std dev, as ros2 topic hz), "
                "and with --count or --timeout a total at the end");
  cmd->add_flag("--full-precision", args->full_precision, "numbers as sent (default: 6 significant digits)");
  cmd->add_option("--count", args->count, "stop after N samples (0 = run until interrupted)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--domain", args->domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  cmd->add_option("--timeout", args->timeout, "give up after S seconds (0 = never)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--profile", args->profile, binn::dds::kProfileOptionHelp);
  cmd->add_option("--security", args->security, binn::dds::kSecurityOptionHelp);
  cmd->add_option("--identity", args->identity,
                  "with --security: the identity to join as (observer: reads everything, writes nothing; world; a robot id)")
      ->capture_default_str();
  cmd->add_option("--from", args->from,
                  "print the topic's samples recorded in this run folder (binn launch --record) or recording, in order, "
                  "instead of joining a domain");
  cmd->callback([args, exit_code]() {
    const auto& a = *args;
    if (!a.from.empty()) {
      if (a.topic.empty()) throw CLI::ValidationError("echo", "--from needs a topic");
      if (a.list || a.rate) throw CLI::ValidationError("echo", "--from prints recorded samples; --list and --rate are for a live domain");
      try {
        EchoArgs b = a;
        if (b.once) b.count = 1;
        *exit_code = echo_from(b);
      } catch (const RecordingError& e) {
        spdlog::error("echo: {}", e.what());
        *exit_code = 2;
      } catch (const dds::DdsError& e) {
        spdlog::error("echo: {}", e.what());
        *exit_code = 2;
      }
      return;
    }
    if (a.live && !a.list) throw CLI::ValidationError("echo", "--live goes with --list");
    if (!a.list || a.live) {  // it joins a domain (a plain --list does not; --from returned above)
      try {
        dds::use_security_option(a.security, dds::Identity::parse(a.identity));
      } catch (const dds::SecurityError& e) {
        spdlog::error("echo: {}", e.what());
        *exit_code = 2;
        return;
      }
    }
    if (a.list && a.live) {
      try {
        *exit_code = list_live(a);
      } catch (const dds::DdsError& e) {
        spdlog::error("echo: {}", e.what());
        *exit_code = 2;
      }
      return;
    }
    if (a.list) {
      for (const auto& t : dds::topics())
        std::printf("%-24s %-26s %-11s %-15s %s%s\n", t.name, t.type,
                    t.reliability == dds::Reliability::Reliable ? "reliable" : "best-effort",
                    t.durability == dds::Durability::TransientLocal ? "transient-local" : "volatile",
                    t.depth == 0 ? "keep-all" : ("keep-last " + std::to_string(t.depth)).c_str(),
                    t.keyed ? " (keyed)" : "");
      *exit_code = 0;
      return;
    }
    if (a.topic.empty()) throw CLI::ValidationError("echo", "give a topic, or --list");
    if (a.once && a.count > 1) throw CLI::ValidationError("echo", "--once is --count 1; give one of them");
    if (a.rate && !a.field.empty()) throw CLI::ValidationError("echo", "--rate prints no samples; --field has nothing to select");
    try {
      EchoArgs b = a;
      if (b.once) b.count = 1;
      dds::set_participant_name("binn echo");
      *exit_code = run(b);
    } catch (const dds::DdsError& e) {
      spdlog::error("echo: {}", e.what());
      *exit_code = 2;
    }
  });
}

}  // namespace binn::tools
