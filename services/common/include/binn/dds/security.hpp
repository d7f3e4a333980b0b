#pragma once
/// binn::dds security — DDS Security (Fast DDS 2.9's builtin plugins: PKI-DH authentication,
/// Access-Permissions access control, AES-GCM-GMAC encryption) for every participant of this
/// process, from a folder that `binn security init` made (deploy/README.md, "Secure runs").
///
/// The folder:
///   ca/ca.pem, ca/ca.key.pem     the run's or fleet's CA (identity CA and permissions CA);
///                                the key signs, and never leaves the operator's machine
///   governance.p7s               signed governance: no unauthenticated participant; discovery,
///                                liveliness and data encrypted
///   permissions.p7s              signed permissions, one grant per identity
///   IDENTITY/cert.pem, key.pem   one per identity: world, observer, robot.ID per robot
///
/// Who may write what (the permissions): only `world` writes binn/world/* and binn/clock;
/// `robot.ID` writes binn/robot/* in the partition robot.ID only; `observer` writes nothing.
/// Every identity reads every binn topic. With security on, a robot's writers are in its
/// partition and every reader reads the default partition and robot.*, so readers of robot
/// topics can tell which robot a writer may speak for (writer_speaks_for).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "binn/dds/error.hpp"

namespace binn::dds {

/// Who this process's participants are, under DDS Security.
struct Identity {
  enum class Kind { World, Robot, Observer };
  Kind kind{Kind::Observer};
  std::string robot;  // Kind::Robot: the robot's id
  static Identity world() { return {Kind::World, {}}; }
  static Identity observer() { return {Kind::Observer, {}}; }
  static Identity robot_id(const std::string& id) { return {Kind::Robot, id}; }
  /// "world", "observer", "robot.ID" or a plain robot id.
  static Identity parse(const std::string& name) {
    if (name == "world") return world();
    if (name == "observer") return observer();
    return robot_id(name.rfind("robot.", 0) == 0 ? name.substr(6) : name);
  }
  /// "world", "observer" or "robot.ID": its folder and its certificate's CN.
  std::string name() const;
};

/// The partition robot `id`'s writers are in when security is on: "robot.ID".
std::string robot_partition(const std::string& id);

/// A security folder that cannot be used (a missing, tampered or foreign file); the message
/// names the file and what was expected. Executables exit 2 on it, before any DDS entity.
class SecurityError : public DdsError {
 public:
  explicit SecurityError(const std::string& what) : DdsError(what) {}
};

struct SecurityConfig {
  std::filesystem::path dir;  // absolute
  Identity who;
};

/// Checks the credentials of `who` in `dir` for what Fast DDS would refuse without saying why:
/// every file there, the certificate signed by ca/ca.pem and matching its key, governance and
/// permissions signed by the CA (a changed byte breaks the signature) and holding a grant for
/// `who`, within its validity. Returns them (`dir` made absolute). @throws SecurityError naming
/// the file and what was expected.
SecurityConfig check_credentials(const std::filesystem::path& dir, const Identity& who);
/// From now on every Participant of this process authenticates as `who` with the credentials in
/// `dir`, checked first (check_credentials). @throws SecurityError.
void use_security(const std::filesystem::path& dir, const Identity& who);
/// An executable's --security: use_security(`option`, else $BINN_SECURITY, `who`) and true; false
/// (plain DDS) where neither names a folder. @throws SecurityError.
bool use_security_option(const std::string& option, const Identity& who);
/// Participants made from now on are plain DDS again (those made before keep theirs).
void use_no_security();
/// The security in use (none: nullopt, plain DDS).
const std::optional<SecurityConfig>& security_in_use();

/// What the governance protects on the wire.
enum class Protection {
  /// Every RTPS message, every submessage (with receiver-specific MACs) and every payload
  /// encrypted: no participant, not even an authenticated reader, can forge another's samples.
  Full,
  /// Only the payloads encrypted (and discovery, liveliness): strangers still read and write
  /// nothing, but an authenticated participant that reads a writer holds that writer's key and
  /// could forge its samples on the wire. About half the cost (docs/performance.md).
  Payload,
};
/// "full" or "payload". @throws SecurityError naming the value.
Protection parse_protection(const std::string& name);

/// `binn security init DIR`: a new CA, governance, permissions and an identity for the world, the
/// observer and each of `robots`, valid from now for `days` days. Refuses (SecurityError) when
/// DIR already holds a CA, unless `force`; a robot id that is not [A-Za-z0-9_-]+ is an error too.
void init_security(const std::filesystem::path& dir, const std::vector<std::string>& robots, int days, bool force,
                   Protection protection = Protection::Full);

/// --security's help text, the same for every executable.
inline constexpr const char* kSecurityOptionHelp =
    "DDS Security: authenticate with the credentials in this folder (binn security init) and read and write only what "
    "its permissions allow; every participant of the run must use the same folder's CA (default: $BINN_SECURITY; none: "
    "plain DDS; deploy/README.md, \"Secure runs\")";

/// --security's folder: `option` where given, else $BINN_SECURITY (the systemd units' /etc/binn/binn.env); empty: plain DDS.
std::string security_dir(const std::string& option);

/// The Fast DDS participant properties (dds.sec.*) for `cfg`: name, value pairs.
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityConfig& cfg);

}  // namespace binn::dds
