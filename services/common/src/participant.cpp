#include "binn/dds/participant.hpp"

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <spdlog/spdlog.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include <binnTypeObject.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace binn::dds {

namespace {
template <std::size_t N>
std::string hex_dotted(const std::array<std::uint8_t, N>& b, std::size_t from, std::size_t to) {
  std::string s;
  char buf[4];
  for (std::size_t i = from; i < to; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", b[i]);
    if (i > from) s += '.';
    s += buf;
  }
  return s;
}
}  // namespace

ParticipantKey Participant::key() const {
  ParticipantKey k{};
  const auto& prefix = p_->guid().guidPrefix;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = prefix.value[i];
  return k;
}

std::string to_string(const ParticipantKey& p) { return hex_dotted(p, 0, 12); }
std::string to_string(const WriterKey& w) { return hex_dotted(w, 0, 12) + "|" + hex_dotted(w, 12, 16); }

std::uint64_t random_run_id() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

std::string run_id_text(std::uint64_t run_id) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(run_id));
  return s;
}

std::filesystem::path executable_dir() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw DdsError(std::string("cannot find this executable's folder (/proc/self/exe): ") + ec.message());
  return self.parent_path();
}

std::string default_profile_file() {
  if (const char* env = std::getenv("BINN_DDS_PROFILE"); env && *env) return env;
  const std::filesystem::path candidates[] = {executable_dir().parent_path() / "share/binn/dds/binn-local.xml",
                                              "/etc/binn/dds/binn-local.xml"};
  for (const auto& c : candidates)
    if (std::filesystem::exists(c)) return c.lexically_normal().string();
  throw DdsError("no DDS profile file: BINN_DDS_PROFILE is not set and neither " + candidates[0].lexically_normal().string() +
                 " nor " + candidates[1].string() + " exists (name one with --profile FILE or BINN_DDS_PROFILE)");
}

namespace {

void load_profiles(const std::string& file) {
  static std::mutex m;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(m);
  if (loaded.count(file)) return;
  if (!std::filesystem::exists(file)) throw DdsError("DDS profile file " + file + ": not found");
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != RETCODE_OK_)
    throw DdsError("DDS profile file " + file + ": Fast DDS could not load it (see its log above)");
  loaded.insert(file);
}

constexpr int kMaxInstances = 4096;  // robots, obstacles or targets per keyed topic

Duration ms(int v) { return Duration(static_cast<double>(v) / 1000.0); }

template <class Q>
void apply(const TopicSpec& s, Q& q) {
  q.reliability().kind = s.reliability == Reliability::Reliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind =
      s.durability == Durability::TransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  if (s.depth == 0) {
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = s.depth;
  }
  // Keyed topics hold one instance per robot, obstacle or target: Fast DDS's default limit is
  // 10 instances per writer and reader, and the 11th obstacle's write was rejected (a
  // scenario with eleven switched obstacles; a fleet of eleven robots would lose states).
  if (s.keyed) {
    q.resource_limits().max_instances = kMaxInstances;
    q.resource_limits().max_samples_per_instance = s.depth > 0 ? s.depth : 400;
    q.resource_limits().max_samples = kMaxInstances * q.resource_limits().max_samples_per_instance;
  }
  if (s.deadline_ms > 0) q.deadline().period = ms(s.deadline_ms);
  if (s.liveliness_lease_ms > 0) {
    q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = ms(s.liveliness_lease_ms);
  }
  // No data sharing: its segments (/dev/shm/fast_datasharing_*) outlive a killed process and
  // `fastdds shm clean` does not remove them. The shared-memory transport still carries the
  // data between processes on this host, and its segments are cleanable.
  q.data_sharing().off();
}

}  // namespace

fdds::DataWriterQos writer_qos(const TopicSpec& spec) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  apply(spec, q);
  // Four assertions per lease: a lossy link must lose four in a row to fake a dead robot.
  // (Every participant sends them to every participant: k² messages each period.)
  if (spec.liveliness_lease_ms > 0) q.liveliness().announcement_period = ms(spec.liveliness_lease_ms / 4);
  // A lost sample is repaired at the writer's next heartbeat (Fast DDS's default period is
  // 3 s): in lockstep that stalls a tick, so heartbeats every 50 ms (tiny on loopback).
  q.reliable_writer_qos().times.heartbeatPeriod = ms(50);
  // Topics from every robot to every robot heartbeat less often (states: 250 ms; intents:
  // binn-robot sets it from the team's size): every heartbeat goes to every reader and is
  // answered, k² messages a period while a sample waits for its acks, and they were most of
  // the traffic from k = 32 on (docs/performance.md). A lost sample waits that long for repair.
  if (spec.heartbeat_ms > 0) q.reliable_writer_qos().times.heartbeatPeriod = ms(spec.heartbeat_ms);
  // Every reader may filter on this writer's side (the world's pose writer: each coordinating
  // robot reads its own pose only); Fast DDS's default is 32 readers, then it sends them all.
  q.writer_resource_limits().reader_filters_allocation = eprosima::fastrtps::ResourceLimitedContainerConfig(0, kMaxInstances, 1);
  return q;
}

fdds::DataReaderQos reader_qos(const TopicSpec& spec) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  apply(spec, q);
  return q;
}

namespace {

// The participant QoS of `profile`, its lease raised to `lease_at_least` seconds (announced
// every quarter of it) where shorter.
fdds::DomainParticipantQos profile_qos(const std::string& profile, const std::string& profile_file, double lease_at_least) {
  fdds::DomainParticipantQos qos;
  if (fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile, qos) != RETCODE_OK_)
    throw DdsError("profile '" + profile + "' from " + profile_file + ": not found");
  auto& d = qos.wire_protocol().builtin.discovery_config;
  if (lease_at_least > 0 && static_cast<double>(d.leaseDuration.seconds) + 1e-9 * static_cast<double>(d.leaseDuration.nanosec) < lease_at_least) {
    d.leaseDuration = Duration(lease_at_least);
    d.leaseDuration_announcementperiod = Duration(lease_at_least / 4);
  }
  return qos;
}

}  // namespace

namespace {
std::string& participant_name() {
  static std::string name;
  return name;
}
}  // namespace

void set_participant_name(const std::string& name) { participant_name() = name; }

// The participant profile to use from `file`: `wanted` (an error if the file lacks it); none
// wanted: binn.local, else the file's one participant profile or the one it marks
// is_default_profile="true" (the shipped multi-host and discovery-server files name theirs
// binn.multihost and binn.discovery_client; the executables ask for none).
constexpr const char* kLocal = "binn.local";
std::string resolve_profile(const std::string& wanted, const std::string& file) {
  // From the file's text (asking Fast DDS for a profile it lacks logs an error first).
  fdds::DomainParticipantQos qos;
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  std::vector<std::string> names, defaults;
  static const std::regex tag(R"(<participant\s[^>]*>)");
  static const std::regex name(R"|(profile_name\s*=\s*"([^"]+)")|");
  static const std::regex is_default(R"|(is_default_profile\s*=\s*"true")|");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string t = it->str();
    std::smatch m;
    if (!std::regex_search(t, m, name)) continue;
    names.push_back(m[1]);
    if (std::regex_search(t, is_default)) defaults.push_back(m[1]);
  }
  std::string pick;
  if (!wanted.empty()) pick = wanted;  // asked for by name: that one or an error
  else if (std::find(names.begin(), names.end(), kLocal) != names.end()) pick = kLocal;
  else if (defaults.size() == 1) pick = defaults[0];
  else if (names.size() == 1) pick = names[0];
  if (pick.empty() || fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(pick, qos) != RETCODE_OK_) {
    std::string all;
    for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
    throw DdsError("DDS profile file " + file + ": no participant profile '" + (wanted.empty() ? std::string(kLocal) : wanted) + "'" +
                   (names.empty() ? std::string(", and no participant profile at all")
                                  : "; it has " + all + " (expected one, or one marked is_default_profile=\"true\")"));
  }
  return pick;
}

double lease_for(std::size_t robots) { return 2.0 + 0.125 * static_cast<double>(robots); }

std::chrono::milliseconds intent_heartbeat_for(std::size_t team) {
  return std::chrono::milliseconds(std::clamp<long>(15 * static_cast<long>(team), 50, 1000));
}

/// With security: every remote writer's partitions, from discovery (Fast DDS 2.9's
/// DataReader::get_matched_publication_data is unsupported), for writer_speaks_for. It forwards
/// the discovery callbacks to the caller's listener.
class WriterPartitions : public fdds::DomainParticipantListener {
 public:
  explicit WriterPartitions(fdds::DomainParticipantListener* user) : user_(user) {}
  void on_participant_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (user_) user_->on_participant_discovery(p, std::move(info));
  }
  void on_subscriber_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (user_) user_->on_subscriber_discovery(p, std::move(info));
  }
  void on_publisher_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    {
      using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
      const WriterKey k = writer_key(fdds::InstanceHandle_t(info.info.guid()));  // as a sample's publication handle
      const std::lock_guard<std::mutex> lock(m_);
      if (info.status == S::REMOVED_WRITER) {
        writers_.erase(k);
      } else {
        std::vector<std::string> names;
        for (auto it = info.info.m_qos.m_partition.begin(); it != info.info.m_qos.m_partition.end(); ++it) names.emplace_back(it->name());
        writers_[k] = std::move(names);
      }
    }
    if (user_) user_->on_publisher_discovery(p, std::move(info));
  }
  std::optional<std::vector<std::string>> of(const WriterKey& w) const {
    const std::lock_guard<std::mutex> lock(m_);
    const auto it = writers_.find(w);
    if (it == writers_.end()) return std::nullopt;
    return it->second;
  }

 private:
  fdds::DomainParticipantListener* user_;
  mutable std::mutex m_;
  std::map<WriterKey, std::vector<std::string>> writers_;
};

bool Participant::writer_speaks_for(const WriterKey& w, const std::string& robot_id, std::chrono::milliseconds wait) const {
  if (!partitions_) return true;
  std::optional<std::vector<std::string>> names;
  wait_until([&] { return (names = partitions_->of(w)).has_value(); }, wait);
  return names && names->size() == 1 && names->front() == robot_partition(robot_id);
}

namespace {
// Whether a participant of `q` can send to another host: Fast DDS's builtin transports (UDP on
// every interface), or a socket transport whose whitelist is empty or names an address other
// than 127.0.0.1. Shared memory stays on the host.
bool reaches_other_hosts(const fdds::DomainParticipantQos& q) {
  const auto& t = q.transport();
  if (t.use_builtin_transports) return true;
  for (const auto& d : t.user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(d.get())) continue;
    const auto* socket = dynamic_cast<const eprosima::fastdds::rtps::SocketTransportDescriptor*>(d.get());
    if (!socket || socket->interfaceWhiteList.empty()) return true;
    for (const auto& a : socket->interfaceWhiteList)
      if (a != "127.0.0.1") return true;
  }
  return false;
}
}  // namespace

// A participant's listener gets discovery callbacks only (they ignore the mask), no entity
// statuses: Fast DDS 2.9.1's DataWriterImpl::deadline_missed calls the writer's own listener
// where it found the participant's (listener_-> for listener->, DataWriterImpl.cpp:1385), a
// SIGSEGV in every writer with a deadline and no listener of its own (binn/robot/command) whose
// deadline passes, once its participant has a listener (security's WriterPartitions).
const fdds::StatusMask kListenerMask = fdds::StatusMask::none();

namespace {

// binn's own content filter class (kRobotIdFilter): a sample passes when its robot_id is one
// of the parameters. Fast DDS 2.9's DDS-SQL filter builds a DynamicData per evaluation, whose
// clear_all_values() throws and catches a std::invalid_argument for every member
// (DynamicData::set_default_value): with every coordinating robot's pose reader filtered on the
// world's writer, k² evaluations and several C++ exceptions each per tick (at k = 24, 9 % of
// the host's CPU in the unwinder; docs/performance.md). This one deserializes the sample with
// its type support and looks its robot_id up.
class RobotIdFilter final : public fdds::IContentFilter {
 public:
  using Id = std::string (*)(const void*);
  RobotIdFilter(const fdds::TopicDataType* type, Id id, std::set<std::string> ids)
      : type_(const_cast<fdds::TopicDataType*>(type)), id_(id), ids_(std::move(ids)), data_(type_->createData()) {}
  ~RobotIdFilter() { type_->deleteData(data_); }  // (IContentFilter has no virtual destructor: deleted as this class)
  RobotIdFilter(const RobotIdFilter&) = delete;
  RobotIdFilter& operator=(const RobotIdFilter&) = delete;
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const eprosima::fastrtps::rtps::GUID_t&) const override {
    std::lock_guard<std::mutex> lock(m_);  // a reader's receive threads (UDP, shared memory) may evaluate at once
    // (deserialize only reads the payload; Fast DDS's interface takes it non-const)
    if (!type_->deserialize(const_cast<SerializedPayload*>(&payload), data_)) return false;
    return ids_.count(id_(data_)) > 0;
  }

 private:
  fdds::TopicDataType* type_;
  Id id_;
  std::set<std::string> ids_;
  void* data_;
  mutable std::mutex m_;
};

template <class T>
std::string robot_id_of(const void* sample) { return static_cast<const T*>(sample)->robot_id(); }

class RobotIdFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const fdds::TopicDataType* data_type, const char*,
                                     const ParameterSeq& parameters, fdds::IContentFilter*& filter) override {
    RobotIdFilter::Id id = nullptr;
    const std::string type = type_name ? type_name : "";
    if (type == PubSubTypeOf<binn::msg::RobotPose>::name) id = &robot_id_of<binn::msg::RobotPose>;
    if (type == PubSubTypeOf<binn::msg::RobotState>::name) id = &robot_id_of<binn::msg::RobotState>;
    if (!id || !data_type) return ReturnCode_t::RETCODE_BAD_PARAMETER;  // a type without a robot_id filtered here
    std::set<std::string> ids;
    for (fdds::LoanableCollection::size_type i = 0; i < parameters.length(); ++i) ids.insert(parameters[i]);
    delete_content_filter(nullptr, filter);  // an update: the new one replaces it
    filter = new RobotIdFilter(data_type, id, std::move(ids));
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<RobotIdFilter*>(filter);
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

Participant::Participant(int domain, const std::string& profile_file, const std::string& wanted_profile, double lease_at_least,
                         fdds::DomainParticipantListener* listener)
    : domain_(domain) {
  if (domain < 0 || domain > 232) throw DdsError("domain id " + std::to_string(domain) + ": must be in [0, 232]");
  // The types' TypeObjects are registered locally (content filters, local introspection) but
  // not sent with discovery: Fast DDS 2.9 crashes building a remote TypeObject that holds a
  // sequence of structs (eProsima/Fast-DDS#3296, #2926; seen here as a SIGSEGV in
  // TypeObjectFactory during discovery). docs/topics.md.
  static std::once_flag types;
  std::call_once(types, [] { ::registerbinnTypes(); });
  load_profiles(profile_file);
  const std::string profile = resolve_profile(wanted_profile, profile_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  security_ = security_in_use();
  const auto& security = security_;
  if (security) {
    partitions_ = std::make_unique<WriterPartitions>(listener);
    listener = partitions_.get();
  }
  if (const char* drop = std::getenv("BINN_DDS_TEST_DROP_PERCENT"); drop && *drop) {
    // Test hook (tests/dds/robustness_test.cpp): the profile's discovery and QoS over Fast
    // DDS's test UDP transport on 127.0.0.1, dropping that share of the DATA messages it sends
    // (no shared memory, which would not lose anything). Reliability must make up for it.
    char* end = nullptr;
    const long pct = std::strtol(drop, &end, 10);
    if (*end != '\0' || pct < 0 || pct > 100)
      throw DdsError(std::string("BINN_DDS_TEST_DROP_PERCENT='") + drop + "': expected an integer percentage in [0, 100]");
    fdds::DomainParticipantQos qos = profile_qos(profile, profile_file, lease_at_least);
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    lossy->interfaceWhiteList.push_back("127.0.0.1");
    lossy->maxInitialPeersRange = 64;
    lossy->dropDataMessagesPercentage = static_cast<std::uint8_t>(pct);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(lossy);
    // The test transport ignores maxInitialPeersRange (it keeps Fast DDS's default, 4), so a
    // participant with id >= 4 would never hear from one that started later. Initial peers
    // with explicit ports instead: the metatraffic unicast port of participant ids 0..63.
    auto& peers = qos.wire_protocol().builtin.initialPeersList;
    peers.clear();
    const auto& port = qos.wire_protocol().port;
    for (std::uint32_t id = 0; id < 64; ++id) {
      eprosima::fastrtps::rtps::Locator_t loc;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, 127, 0, 0, 1);
      loc.port = port.portBase + port.domainIDGain * static_cast<std::uint32_t>(domain) + port.offsetd1 +
                 port.participantIDGain * id;
      peers.push_back(loc);
    }
    if (!participant_name().empty()) qos.name(participant_name());
    p_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, listener, kListenerMask);
  } else if (lease_at_least > 0 || !participant_name().empty() || security) {
    fdds::DomainParticipantQos qos = profile_qos(profile, profile_file, lease_at_least);
    if (!participant_name().empty()) qos.name(participant_name());
    if (security)
      for (const auto& [name, value] : security_properties(*security)) qos.properties().properties().emplace_back(name, value);
    p_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, listener, kListenerMask);
  } else {
    p_ = factory->create_participant_with_profile(static_cast<fdds::DomainId_t>(domain), profile, listener, kListenerMask);
  }
  if (!p_ && security)
    throw DdsError("participant on domain " + std::to_string(domain) + " with profile '" + profile + "' from " + profile_file +
                   " and the identity " + security->who.name() + " of " + security->dir.string() +
                   ": Fast DDS's security plugins refused it (its log above says why)");
  if (!p_)
    throw DdsError("participant on domain " + std::to_string(domain) + " with profile '" + profile + "' from " +
                   profile_file + ": creation failed (unknown profile, or transports unavailable)");
  // Before any writer: a writer filters for a reader only with its filter class registered.
  static RobotIdFilterFactory robot_ids;
  if (p_->register_content_filter_factory(kRobotIdFilter, &robot_ids) != RETCODE_OK_)
    throw DdsError(std::string("participant on domain ") + std::to_string(domain) + ": the content filter class " + kRobotIdFilter +
                   " could not be registered");
  // Across hosts without DDS Security: said once per process (deploy/README.md, "Secure runs").
  static std::once_flag warned;
  if (!security && reaches_other_hosts(p_->get_qos()))
    std::call_once(warned, [&] {
      spdlog::warn("DDS profile '{}' from {} reaches other hosts and DDS Security is off: any participant on domain {} that "
                   "those networks reach can read binn's topics and write robot states and intents (--security DIR; "
                   "deploy/README.md, \"Secure runs\")", profile, profile_file, domain);
    });
}

Participant::~Participant() {
  if (!p_) return;
  p_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
}

fdds::Publisher* Participant::publisher() {
  if (!pub_) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    // A robot's writers, with security: in its own partition, the only one its permissions let it
    // write binn/robot/* in (security.hpp).
    if (const auto& s = security_; s && s->who.kind == Identity::Kind::Robot) qos.partition().push_back(robot_partition(s->who.robot).c_str());
    pub_ = p_->create_publisher(qos);
    if (!pub_) throw DdsError("publisher on domain " + std::to_string(domain_) + ": creation failed");
  }
  return pub_;
}

fdds::Subscriber* Participant::subscriber() {
  if (!sub_) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    // With security: the default partition (the world's writers) and robot.* (the robots').
    if (security_) {
      qos.partition().push_back("");
      qos.partition().push_back("robot.*");
    }
    sub_ = p_->create_subscriber(qos);
    if (!sub_) throw DdsError("subscriber on domain " + std::to_string(domain_) + ": creation failed");
  }
  return sub_;
}

fdds::Topic* Participant::topic(const TopicSpec& spec, fdds::TopicDataType* data_type) {
  data_type->auto_fill_type_object(false);
  data_type->auto_fill_type_information(false);
  fdds::TypeSupport type(data_type);
  if (auto it = topics_.find(spec.name); it != topics_.end()) return it->second;
  if (type.register_type(p_) != RETCODE_OK_ && !p_->find_type(type.get_type_name()))
    throw DdsError(std::string("type ") + spec.type + ": registration failed");
  fdds::Topic* t = p_->create_topic(spec.name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError(std::string("topic ") + spec.name + ": creation failed");
  topics_[spec.name] = t;
  return t;
}

fdds::ContentFilteredTopic* Participant::filtered(fdds::Topic* topic, const Filter& filter) {
  const std::string name = topic->get_name() + "/filtered/" + std::to_string(filtered_n_++);
  fdds::ContentFilteredTopic* t =
      filter.filter_class.empty()
          ? p_->create_contentfilteredtopic(name, topic, filter.expression, filter.parameters)
          : p_->create_contentfilteredtopic(name, topic, filter.expression, filter.parameters, filter.filter_class.c_str());
  if (!t) throw DdsError("content filter '" + filter.expression + "' on " + topic->get_name() + ": creation failed");
  return t;
}

Filter robot_id_in(const std::vector<std::string>& values) {
  if (values.empty() || values.size() > 100) return {};
  return Filter{"robot_id", values, kRobotIdFilter};
}

Filter one_of(const std::string& field, const std::vector<std::string>& values) {
  if (values.empty() || values.size() > 100) return {};
  Filter f;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].find('\'') != std::string::npos) return {};
    f.expression += (i ? " OR " : "") + field + " = %" + std::to_string(i);
    f.parameters.push_back("'" + values[i] + "'");
  }
  return f;
}

}  // namespace binn::dds
