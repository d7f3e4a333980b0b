#pragma once
/// binn::dds — Fast DDS participants from XML profiles, and typed RAII writers and readers
/// whose QoS comes from the topic table (topics.hpp). Every failure throws DdsError naming
/// the entity, the topic and the domain.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "binn/dds/error.hpp"
#include "binn/dds/security.hpp"
#include "binn/dds/topics.hpp"
#include "binn/dds/types.hpp"

namespace binn::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
using Duration = eprosima::fastrtps::Duration_t;
inline const ReturnCode RETCODE_OK_ = ReturnCode::RETCODE_OK;

/// The folder of this process's executable (/proc/self/exe): installed binaries find their
/// profiles and each other relative to it, never through a build- or source-tree path.
std::filesystem::path executable_dir();

/// The default profile file, the first of: $BINN_DDS_PROFILE; share/binn/dds/binn-local.xml
/// beside the executable's folder (EXE_DIR/../share/binn/dds: an installed prefix, or the
/// build tree, which has the same layout); /etc/binn/dds/binn-local.xml. binn-local.xml keeps
/// every packet on this host (shared memory and UDP on 127.0.0.1). @throws DdsError naming
/// the places looked at, when none exists.
std::string default_profile_file();

/// 64 random bits: a run's id when none is given (binn/world/map's run_id).
std::uint64_t random_run_id();
/// A run id as written everywhere (binn launch's --run-id, binn echo's JSON): 16 hex digits.
std::string run_id_text(std::uint64_t run_id);

/// --profile's help text, the same for every executable.
inline constexpr const char* kProfileOptionHelp =
    "Fast DDS XML profile file (default: $BINN_DDS_PROFILE, else ../share/binn/dds/binn-local.xml beside this "
    "executable's folder, else /etc/binn/dds/binn-local.xml); its participant profile is binn.local, or the "
    "file's only (or is_default_profile) one";

/// A participant, by its GUID prefix (the first 12 bytes of its writers' handles).
using ParticipantKey = std::array<std::uint8_t, 12>;
/// A remote DataWriter, by its publication handle (SampleInfo::publication_handle): GUID prefix
/// and entity id.
using WriterKey = std::array<std::uint8_t, 16>;
class WriterPartitions;

/// The name this process's participants announce (DDS discovery: `binn echo --list --live`,
/// Fast DDS Monitor), e.g. "binn-robot r1"; empty (the default): none.
void set_participant_name(const std::string& name);

struct Filter;

class Participant {
 public:
  /// Loads `profile_file` (once per process) and creates a participant on `domain` with the
  /// participant profile `profile`; empty: binn.local, or where the file has no such profile,
  /// the file's one participant profile (or the one it marks is_default_profile="true"), so
  /// that every shipped profile file works with every executable. @throws DdsError (no such
  /// profile).
  /// lease_at_least: a participant lease of at least that many seconds (announced every
  /// quarter of it) where the profile's is shorter; 0: the profile's (lease_for).
  /// listener: gets the participant's discovery callbacks from its creation on (none: null).
  /// With security_in_use(), the participant authenticates as its identity (security.hpp); its
  /// writers are in the partition robot.ID where the identity is a robot's, and its readers read
  /// the default partition and robot.*.
  explicit Participant(int domain, const std::string& profile_file = default_profile_file(),
                       const std::string& profile = "", double lease_at_least = 0.0,
                       fdds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  fdds::DomainParticipant* get() const { return p_; }
  /// This participant's GUID prefix (what its writers' handles start with).
  ParticipantKey key() const;
  int domain() const { return domain_; }
  fdds::Publisher* publisher();
  fdds::Subscriber* subscriber();
  /// The topic of `spec`, created (with its type registered) on first use.
  fdds::Topic* topic(const TopicSpec& spec, fdds::TopicDataType* type);
  /// A content-filtered view of `topic` (`filter`: DDS-SQL, or its filter class), a new one
  /// per call. Its readers announce the filter, so binn's writers filter on their side.
  fdds::ContentFilteredTopic* filtered(fdds::Topic* topic, const Filter& filter);
  /// Whether writer `w` may speak for robot `robot_id`: always without security; with it, only a
  /// writer in the partition robot.ID, which the permissions let robot ID's identity alone write
  /// in. A writer not discovered yet is waited for up to `wait`.
  bool writer_speaks_for(const WriterKey& w, const std::string& robot_id,
                         std::chrono::milliseconds wait = std::chrono::milliseconds(500)) const;
  /// The security this participant was made with (security_in_use() then; none: plain DDS).
  const std::optional<SecurityConfig>& security() const { return security_; }

 private:
  std::optional<SecurityConfig> security_;
  std::unique_ptr<WriterPartitions> partitions_;  // with security: every remote writer's partitions
  int domain_;
  fdds::DomainParticipant* p_{nullptr};
  fdds::Publisher* pub_{nullptr};
  fdds::Subscriber* sub_{nullptr};
  std::map<std::string, fdds::Topic*> topics_;
  int filtered_n_{0};
};

/// The participant lease of a world or robot in a run of `robots` robots: 2 s + 0.125 s per
/// robot. The profile's 2 s lets a killed robot be noticed fast in small runs; 65 participants
/// on two cores never finished discovery with it (leases expired under the load, participants
/// were dropped and found again), and 10 s at 64 robots did (docs/performance.md).
double lease_for(std::size_t robots);

/// The heartbeat period of the intent writers (each robot's, to the world) and of the world's
/// intent-set writer (to every coordinating robot) for a team of `team` coordinating robots:
/// 15 ms per robot, in [50 ms, 1 s]. Every sample waits for its acks until a heartbeat asks for
/// them: a period near the lockstep tick's duration (which grows with k on a host) asks about
/// once per sample. A lost sample waits that long for its repair.
std::chrono::milliseconds intent_heartbeat_for(std::size_t team);

fdds::DataWriterQos writer_qos(const TopicSpec& spec);
fdds::DataReaderQos reader_qos(const TopicSpec& spec);

/// Waits until `ready()` or the timeout; polls every millisecond. Returns ready().
template <class Ready>
bool wait_until(Ready&& ready, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= end) return ready();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

/// The topic of `spec` for samples of type T. @throws DdsError when T is not its type.
template <class T>
fdds::Topic* typed_topic(Participant& p, const TopicSpec& spec) {
  check_type<T>(spec);
  return p.topic(spec, new typename PubSubTypeOf<T>::type());
}

inline DdsError creation_failed(const char* what, const TopicSpec& spec, const Participant& p) {
  return DdsError(std::string(what) + " on " + spec.name + " (domain " + std::to_string(p.domain()) +
                  "): creation failed");
}

template <class T>
class Writer {
 public:
  /// heartbeat: reliable writers' heartbeat period, in place of the topic's (0: the topic's).
  Writer(Participant& p, std::string_view topic_name, std::chrono::milliseconds heartbeat = std::chrono::milliseconds(0))
      : p_(p), spec_(topic(topic_name)) {
    auto qos = writer_qos(spec_);
    if (heartbeat.count() > 0) qos.reliable_writer_qos().times.heartbeatPeriod = Duration(static_cast<double>(heartbeat.count()) / 1000.0);
    w_ = p.publisher()->create_datawriter(typed_topic<T>(p, spec_), qos, &readers_, fdds::StatusMask::publication_matched());
    if (!w_) throw creation_failed("DataWriter", spec_, p);
  }
  ~Writer() {
    w_->set_listener(nullptr);
    p_.publisher()->delete_datawriter(w_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void write(const T& sample) {
    if (!w_->write(const_cast<T*>(&sample)))
      throw DdsError(std::string("write on ") + spec_.name + ": rejected by the DataWriter");
  }
  /// Keyed topics: the instance of `key_sample` is gone (e.g. an obstacle removed).
  void dispose(const T& key_sample) {
    if (w_->dispose(const_cast<T*>(&key_sample), fdds::HANDLE_NIL) != RETCODE_OK_)
      throw DdsError(std::string("dispose on ") + spec_.name + ": rejected by the DataWriter");
  }
  int matched() const {
    fdds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }
  bool wait_for_readers(int n, std::chrono::milliseconds timeout) const {
    return wait_until([&] { return matched() >= n; }, timeout);
  }
  /// Whether a reader of participant `p` has matched this writer (not only some reader: a tool's).
  /// (Fast DDS 2.9's get_matched_subscriptions is not implemented: the matches are followed.)
  bool matched_by(const ParticipantKey& p) const { return readers_.has(p); }
  const TopicSpec& spec() const { return spec_; }
  fdds::DataWriter* get() const { return w_; }

 private:
  // The readers matched now, from Fast DDS's publication-matched callbacks.
  class MatchedReaders : public fdds::DataWriterListener {
   public:
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
    bool has(const ParticipantKey& p) const;

   private:
    mutable std::mutex m_;
    std::multiset<ParticipantKey> readers_;
  };
  Participant& p_;
  const TopicSpec& spec_;
  MatchedReaders readers_;
  fdds::DataWriter* w_{nullptr};
};

inline WriterKey writer_key(const fdds::InstanceHandle_t& h) {
  WriterKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = h.value[i];
  return k;
}

inline ParticipantKey participant_of(const WriterKey& w) {
  ParticipantKey p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = w[i];
  return p;
}

template <class T>
void Writer<T>::MatchedReaders::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  const std::lock_guard<std::mutex> g(m_);
  const auto p = participant_of(writer_key(s.last_subscription_handle));
  if (s.current_count_change > 0) readers_.insert(p);
  if (s.current_count_change < 0)
    if (const auto it = readers_.find(p); it != readers_.end()) readers_.erase(it);
}

template <class T>
bool Writer<T>::MatchedReaders::has(const ParticipantKey& p) const {
  const std::lock_guard<std::mutex> g(m_);
  return readers_.count(p) > 0;
}
/// "01.0f.2c.…" (12 bytes), as Fast DDS prints GUID prefixes.
std::string to_string(const ParticipantKey& p);
/// "01.0f.….|0.0.1.3": prefix and entity id.
std::string to_string(const WriterKey& w);

/// One writer's liveliness changed: lost (lease expired, or the writer is gone) or regained.
struct LivelinessChange {
  WriterKey writer;
  bool alive;
};

/// Queues every liveliness change a reader sees (called on Fast DDS's thread, one call per
/// writer and change); drained with take(). A writer that unmatches (it was deleted, or its
/// participant's lease expired: a killed process) is lost too — binn's topics assert no writer
/// liveliness of their own (topics.cpp), so that is how a killed robot is noticed.
class LivelinessQueue : public fdds::DataReaderListener {
 public:
  void on_liveliness_changed(fdds::DataReader*, const eprosima::fastrtps::LivelinessChangedStatus& s) override {
    const std::lock_guard<std::mutex> g(m_);
    if (s.alive_count_change < 0) events_.push_back({writer_key(s.last_publication_handle), false});
    if (s.alive_count_change > 0) events_.push_back({writer_key(s.last_publication_handle), true});
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    const std::lock_guard<std::mutex> g(m_);
    if (s.current_count_change < 0) events_.push_back({writer_key(s.last_publication_handle), false});
  }
  std::vector<LivelinessChange> take() {
    const std::lock_guard<std::mutex> g(m_);
    std::vector<LivelinessChange> out;
    out.swap(events_);
    return out;
  }

 private:
  std::mutex m_;
  std::vector<LivelinessChange> events_;
};

/// Which samples a reader takes: a DDS-SQL expression over the type's fields with its
/// parameters (%0, %1, ...); an empty expression takes every sample.
struct Filter {
  std::string expression;
  std::vector<std::string> parameters;
  std::string filter_class;  ///< empty: DDS-SQL; else a class registered on every binn participant (kRobotIdFilter)
};

/// binn's content filter class for robot_id (Participant registers it): robot_id_in().
inline constexpr const char* kRobotIdFilter = "BINN_ROBOT_ID";

/// A filter that passes binn/world/robot_pose and binn/robot/state samples whose robot_id is
/// one of `values` (none, or over Fast DDS's 100 filter parameters: every sample). Cheaper than
/// one_of's DDS-SQL on Fast DDS 2.9 (no DynamicData, no exceptions; docs/performance.md), any
/// robot id allowed; a writer of another DDS vendor does not know the class and sends every
/// sample, which the reader then filters itself.
Filter robot_id_in(const std::vector<std::string>& values);

/// A filter that passes the samples whose string `field` is one of `values` (none: every
/// sample). DDS-SQL string parameters are quoted, so a value holding a quote cannot be
/// expressed: then, and for more values than DDS-SQL's 100 parameters, every sample passes.
Filter one_of(const std::string& field, const std::vector<std::string>& values);

/// A reader's history: the topic's (docs/topics.md), or every sample until taken (a recorder:
/// several samples of one key between two takes are all kept).
enum class History { Topic, KeepAll };

template <class T>
class Reader {
 public:
  /// watch_liveliness: queue the writers' liveliness changes (liveliness_changes()).
  Reader(Participant& p, std::string_view topic_name, bool watch_liveliness = false, const Filter& filter = {},
         History history = History::Topic)
      : p_(p), spec_(topic(topic_name)) {
    if (watch_liveliness) liveliness_ = std::make_unique<LivelinessQueue>();
    fdds::TopicDescription* description = typed_topic<T>(p, spec_);
    if (!filter.expression.empty())
      description = cft_ = p.filtered(static_cast<fdds::Topic*>(description), filter);
    fdds::DataReaderQos qos = reader_qos(spec_);
    if (history == History::KeepAll) {
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      auto& limits = qos.resource_limits();
      if (limits.max_instances > 0) {  // keyed: room for a few thousand samples of each key until taken
        limits.max_samples_per_instance = 5000;
        limits.max_samples = limits.max_instances * limits.max_samples_per_instance;
      }
    }
    r_ = p.subscriber()->create_datareader(description, qos, liveliness_.get(),
                                           liveliness_ ? fdds::StatusMask::liveliness_changed() << fdds::StatusMask::subscription_matched()
                                                       : fdds::StatusMask::none());
    if (!r_) throw creation_failed("DataReader", spec_, p);
  }
  ~Reader() {
    if (liveliness_) r_->set_listener(nullptr);
    p_.subscriber()->delete_datareader(r_);
    if (cft_) p_.get()->delete_contentfilteredtopic(cft_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// From now on, take only the samples written by participant `p` (the world's, for a robot's
  /// world topics: issue 16); the others are dropped, their writers kept for take_rejected().
  void accept_only(const ParticipantKey& p) { only_ = p; }
  /// With DDS Security: take a sample only where its writer may speak for the robot that
  /// `robot_of(sample)` names (Participant::writer_speaks_for: its partition is robot.ID); the
  /// others are dropped, their writers kept for take_rejected(). Without security: no change.
  void require_robot_writer(std::function<std::string(const T&)> robot_of) {
    if (p_.security()) robot_of_ = std::move(robot_of);
  }
  /// The writers whose samples accept_only() or require_robot_writer() dropped, each once (the first call after its first
  /// dropped sample).
  std::vector<WriterKey> take_rejected() {
    std::vector<WriterKey> out;
    out.swap(new_rejected_);
    return out;
  }
  /// Every sample received since the last call (valid data only).
  std::vector<T> take() {
    std::vector<T> out;
    drain([&](const T& sample, const fdds::SampleInfo&) { out.push_back(sample); });
    return out;
  }
  /// Every sample since the last call with its source timestamp: when its writer wrote it
  /// (seconds since the epoch, by the writer's system clock).
  std::vector<std::pair<T, double>> take_stamped() {
    std::vector<std::pair<T, double>> out;
    drain([&](const T& sample, const fdds::SampleInfo& info) {
      out.emplace_back(sample, static_cast<double>(info.source_timestamp.to_ns()) * 1e-9);
    });
    return out;
  }
  /// Every sample since the last call with the writer that sent it.
  std::vector<std::pair<T, WriterKey>> take_with_writer() {
    std::vector<std::pair<T, WriterKey>> out;
    drain([&](const T& sample, const fdds::SampleInfo& info) { out.emplace_back(sample, writer_key(info.publication_handle)); });
    return out;
  }
  /// The liveliness changes since the last call (empty unless constructed watching them).
  std::vector<LivelinessChange> liveliness_changes() { return liveliness_ ? liveliness_->take() : std::vector<LivelinessChange>{}; }
  /// Blocks until a sample is available or the timeout. Returns whether one is.
  bool wait(std::chrono::milliseconds timeout) {
    return r_->wait_for_unread_message(Duration(static_cast<double>(timeout.count()) / 1000.0));
  }
  int matched() const {
    fdds::SubscriptionMatchedStatus st;
    r_->get_subscription_matched_status(st);
    return st.current_count;
  }
  bool wait_for_writers(int n, std::chrono::milliseconds timeout) const {
    return wait_until([&] { return matched() >= n; }, timeout);
  }
  const TopicSpec& spec() const { return spec_; }
  fdds::DataReader* get() const { return r_; }

 private:
  // Takes every unread sample, calling f(sample, info) for those with valid data.
  template <class F>
  void drain(F&& f) {
    T sample;
    fdds::SampleInfo info;
    while (r_->take_next_sample(&sample, &info) == RETCODE_OK_) {
      if (!info.valid_data) continue;
      if (only_ || robot_of_) {
        const WriterKey w = writer_key(info.publication_handle);
        if ((only_ && participant_of(w) != *only_) || (robot_of_ && !p_.writer_speaks_for(w, robot_of_(sample)))) {
          if (rejected_.insert(w).second) new_rejected_.push_back(w);
          continue;
        }
      }
      f(sample, info);
    }
  }

  Participant& p_;
  const TopicSpec& spec_;
  std::unique_ptr<LivelinessQueue> liveliness_;
  fdds::ContentFilteredTopic* cft_{nullptr};
  fdds::DataReader* r_{nullptr};
  std::optional<ParticipantKey> only_;
  std::function<std::string(const T&)> robot_of_;
  std::set<WriterKey> rejected_;
  std::vector<WriterKey> new_rejected_;
};

/// The writers of topic T that a reader of this participant currently matches, tracked from
/// Fast DDS's subscription-matched callbacks (binn-world: another world's binn/clock writer).
template <class T>
class WriterPresence : public fdds::DataReaderListener {
 public:
  WriterPresence(Participant& p, std::string_view topic_name) : p_(p), spec_(topic(topic_name)) {
    r_ = p.subscriber()->create_datareader(typed_topic<T>(p, spec_), reader_qos(spec_), this,
                                           fdds::StatusMask::subscription_matched());
    if (!r_) throw creation_failed("DataReader", spec_, p);
  }
  ~WriterPresence() override {
    r_->set_listener(nullptr);
    p_.subscriber()->delete_datareader(r_);
  }
  WriterPresence(const WriterPresence&) = delete;
  WriterPresence& operator=(const WriterPresence&) = delete;
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    const std::lock_guard<std::mutex> g(m_);
    if (s.current_count_change > 0) writers_.insert(writer_key(s.last_publication_handle));
    if (s.current_count_change < 0) writers_.erase(writer_key(s.last_publication_handle));
  }
  /// The matched writers not of participant `own`.
  std::vector<WriterKey> others(const ParticipantKey& own) const {
    const std::lock_guard<std::mutex> g(m_);
    std::vector<WriterKey> out;
    for (const auto& w : writers_)
      if (participant_of(w) != own) out.push_back(w);
    return out;
  }

 private:
  Participant& p_;
  const TopicSpec& spec_;
  fdds::DataReader* r_{nullptr};
  mutable std::mutex m_;
  std::set<WriterKey> writers_;
};

/// One world per domain (issue 16): another participant's writer of `presence`'s topic (binn/clock:
/// a world) that appears within `look` seconds and is still there `linger` seconds later (a
/// world killed lately is gone by then: its lease ran out); nullopt when there is none.
template <class T>
std::optional<WriterKey> lingering_writer(const WriterPresence<T>& presence, const ParticipantKey& own, double look,
                                          double linger) {
  std::vector<WriterKey> other;
  auto ms = [](double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000)); };
  if (look <= 0 || !wait_until([&] { return !(other = presence.others(own)).empty(); }, ms(look))) return std::nullopt;
  if (wait_until([&] { return (other = presence.others(own)).empty(); }, ms(linger))) return std::nullopt;
  return other.front();
}

}  // namespace binn::dds
