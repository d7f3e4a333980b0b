#include "binn/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>

namespace binn::dds {

namespace fs = std::filesystem;

std::string Identity::name() const {
  switch (kind) {
    case Kind::World: return "world";
    case Kind::Observer: return "observer";
    case Kind::Robot: return "robot." + robot;
  }
  return "observer";
}

std::string robot_partition(const std::string& id) { return "robot." + id; }

namespace {

// OpenSSL objects, freed on scope exit.
struct Free {
  void operator()(BIO* b) const { BIO_free_all(b); }
  void operator()(X509* x) const { X509_free(x); }
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <class T>
using Own = std::unique_ptr<T, Free>;

// What a memory BIO holds.
std::string text_of(BIO* b) {
  char* d = nullptr;
  const long n = BIO_get_mem_data(b, &d);
  return std::string(d, static_cast<std::size_t>(n));
}

// OpenSSL's last error, as text ("" when none).
std::string ssl_error() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    out += (out.empty() ? "" : "; ") + std::string(buf);
  }
  return out;
}

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) throw SecurityError(f.string() + ": cannot be read (expected a file made by `binn security init`)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A PEM object of `f`, read by `read` (PEM_read_bio_X509, PEM_read_bio_PrivateKey); `what` names
// it in the error.
template <class T, class Read>
Own<T> read_pem(const fs::path& f, Read read, const char* what) {
  const std::string text = read_text(f);
  Own<BIO> b(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Own<T> x(read(b.get(), nullptr, nullptr, nullptr));
  if (!x) throw SecurityError(f.string() + ": not a PEM " + what + " (" + ssl_error() + ")");
  return x;
}
Own<X509> read_cert(const fs::path& f) { return read_pem<X509>(f, PEM_read_bio_X509, "certificate"); }
Own<EVP_PKEY> read_key(const fs::path& f) { return read_pem<EVP_PKEY>(f, PEM_read_bio_PrivateKey, "private key"); }

Own<X509_STORE> store_of(X509* ca) {
  Own<X509_STORE> s(X509_STORE_new());
  X509_STORE_add_cert(s.get(), ca);
  return s;
}

// The signed document in `p7s` (S/MIME, as Fast DDS reads governance and permissions), verified
// against the CA in `store` the way Fast DDS verifies it.
std::string verified_document(const fs::path& p7s, X509_STORE* store, const fs::path& ca_file) {
  const std::string text = read_text(p7s);
  Own<BIO> in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  BIO* indata_raw = nullptr;
  Own<PKCS7> p7(SMIME_read_PKCS7(in.get(), &indata_raw));
  Own<BIO> indata(indata_raw);
  if (!p7) throw SecurityError(p7s.string() + ": not an S/MIME signed document (" + ssl_error() + ")");
  Own<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, indata.get(), out.get(), PKCS7_TEXT) != 1)
    throw SecurityError(p7s.string() + ": its signature does not verify against " + ca_file.string() +
                        ": the file was changed after it was signed, or another CA signed it (" + ssl_error() + ")");
  return text_of(out.get());
}

std::optional<SecurityConfig>& config() {
  static std::optional<SecurityConfig> c;
  return c;
}

// "2026-12-20T15:04:05" (UTC), the permissions' validity format.
std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace

const std::optional<SecurityConfig>& security_in_use() { return config(); }
void use_no_security() { config().reset(); }

std::string security_dir(const std::string& option) {
  if (!option.empty()) return option;
  const char* env = std::getenv("BINN_SECURITY");
  return env ? env : "";
}

SecurityConfig check_credentials(const fs::path& dir_in, const Identity& who) {
  std::error_code ec;
  const fs::path dir = fs::absolute(dir_in, ec).lexically_normal();
  if (!fs::is_directory(dir))
    throw SecurityError("security folder " + dir_in.string() + ": not found (make one with `binn security init DIR --robots ...`)");
  const fs::path ca_file = dir / "ca" / "ca.pem";
  const fs::path id_dir = dir / who.name();
  if (!fs::is_directory(id_dir))
    throw SecurityError("security folder " + dir.string() + ": no identity '" + who.name() + "' (" + id_dir.string() +
                        "); `binn security init` makes world, observer and robot.ID for each --robots id");
  Own<X509> ca = read_cert(ca_file);
  Own<X509> cert = read_cert(id_dir / "cert.pem");
  Own<EVP_PKEY> key = read_key(id_dir / "key.pem");
  Own<X509_STORE> store = store_of(ca.get());
  {
    Own<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1)
      throw SecurityError((id_dir / "cert.pem").string() + ": not a valid certificate of " + ca_file.string() + " (" +
                          X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")");
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    throw SecurityError((id_dir / "key.pem").string() + ": not the key of " + (id_dir / "cert.pem").string());
  verified_document(dir / "governance.p7s", store.get(), ca_file);
  const std::string permissions = verified_document(dir / "permissions.p7s", store.get(), ca_file);
  const std::string subject = "<subject_name>CN=" + who.name() + "</subject_name>";
  const auto at = permissions.find(subject);
  if (at == std::string::npos)
    throw SecurityError((dir / "permissions.p7s").string() + ": no grant for CN=" + who.name() +
                        " (the robot ids are those given to `binn security init --robots`)");
  // Its validity, which Fast DDS checks without saying so.
  static const std::regex validity(R"(<not_before>([^<]+)</not_before>\s*<not_after>([^<]+)</not_after>)");
  std::smatch m;
  const std::string rest = permissions.substr(at);
  if (std::regex_search(rest, m, validity)) {
    const std::string now = utc(std::time(nullptr));
    if (now < m[1].str() || now > m[2].str())
      throw SecurityError((dir / "permissions.p7s").string() + ": the grant for CN=" + who.name() + " is valid from " + m[1].str() +
                          " to " + m[2].str() + " UTC, not now (" + now + "); make new credentials with `binn security init`");
  }
  return SecurityConfig{dir, who};
}

void use_security(const fs::path& dir, const Identity& who) { config() = check_credentials(dir, who); }

bool use_security_option(const std::string& option, const Identity& who) {
  const std::string dir = security_dir(option);
  if (dir.empty()) return false;
  use_security(dir, who);
  return true;
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityConfig& cfg) {
  const auto file = [&](const fs::path& p) { return "file://" + p.string(); };
  const fs::path id = cfg.dir / cfg.who.name();
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file(cfg.dir / "ca" / "ca.pem")},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file(id / "cert.pem")},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file(id / "key.pem")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file(cfg.dir / "ca" / "ca.pem")},
      {"dds.sec.access.builtin.Access-Permissions.governance", file(cfg.dir / "governance.p7s")},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file(cfg.dir / "permissions.p7s")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

// ---------------------------------------------------------------------------------------------
// binn security init

namespace {

void write_file(const fs::path& f, const std::string& text, bool secret) {
  {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    if (!out) throw SecurityError(f.string() + ": cannot be written");
    out << text;
    if (!out) throw SecurityError(f.string() + ": cannot be written (disk full?)");
  }
  if (secret) fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
}

std::string pem_of(X509* x) {
  Own<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(b.get(), x);
  return text_of(b.get());
}

std::string pem_of(EVP_PKEY* k) {
  Own<BIO> b(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr);
  return text_of(b.get());
}

Own<EVP_PKEY> new_key() {
  Own<EVP_PKEY> k(EVP_EC_gen("P-256"));
  if (!k) throw SecurityError("security init: cannot make an EC P-256 key (" + ssl_error() + ")");
  return k;
}

void add_ext(X509* x, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, x, nullptr, nullptr, 0);
  X509_EXTENSION* e = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!e) throw SecurityError("security init: certificate extension " + std::string(value) + " (" + ssl_error() + ")");
  X509_add_ext(x, e, -1);
  X509_EXTENSION_free(e);
}

// A certificate for `cn`, signed by (ca, ca_key), or self-signed where ca is null.
Own<X509> new_cert(const std::string& cn, EVP_PKEY* key, X509* ca, EVP_PKEY* ca_key, int days) {
  Own<X509> x(X509_new());
  X509_set_version(x.get(), 2);
  std::random_device rd;
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(x.get()), (static_cast<std::uint64_t>(rd()) << 31) ^ rd());
  X509_gmtime_adj(X509_getm_notBefore(x.get()), -60);
  X509_gmtime_adj(X509_getm_notAfter(x.get()), static_cast<long>(days) * 86400L);
  X509_set_pubkey(x.get(), key);
  X509_NAME* name = X509_get_subject_name(x.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
  X509_set_issuer_name(x.get(), ca ? X509_get_subject_name(ca) : name);
  X509* issuer = ca ? ca : x.get();
  if (!ca) {
    add_ext(x.get(), issuer, NID_basic_constraints, "critical,CA:TRUE");
    add_ext(x.get(), issuer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_ext(x.get(), issuer, NID_basic_constraints, "critical,CA:FALSE");
    add_ext(x.get(), issuer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  if (X509_sign(x.get(), ca ? ca_key : key, EVP_sha256()) == 0)
    throw SecurityError("security init: cannot sign the certificate of " + cn + " (" + ssl_error() + ")");
  return x;
}

// `doc` signed by the CA as S/MIME text, as Fast DDS reads it (`openssl smime -sign -text`).
std::string smime_signed(const std::string& doc, X509* ca, EVP_PKEY* ca_key) {
  Own<BIO> in(BIO_new_mem_buf(doc.data(), static_cast<int>(doc.size())));
  Own<PKCS7> p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM));
  if (!p7) throw SecurityError("security init: cannot sign (" + ssl_error() + ")");
  Own<BIO> again(BIO_new_mem_buf(doc.data(), static_cast<int>(doc.size())));
  Own<BIO> out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM) != 1)
    throw SecurityError("security init: cannot write the signed document (" + ssl_error() + ")");
  return text_of(out.get());
}

constexpr const char* kDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";

std::string governance_xml(Protection protection) {
  const bool full = protection == Protection::Full;
  const std::string wire = full ? "ENCRYPT" : "NONE";
  std::ostringstream g;
  g << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<!-- binn governance (binn security init, protection "
    << (full ? "full" : "payload")
    << "): only authenticated participants join; discovery,\n"
       "     liveliness and every binn topic are encrypted, and reading and writing them needs a permission. -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      "
    << kDomains
    << "\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>"
    << wire
    << "</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>"
    << wire
    << "</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return g.str();
}

// One grant: `publish` topics in `partition` ("": the default partition; none: no publish rule).
std::string grant_xml(const std::string& who, const std::string& from, const std::string& to,
                      const std::vector<std::string>& publish, const std::string& partition) {
  std::ostringstream g;
  g << "    <grant name=\"" << who << "\">\n"
    << "      <subject_name>CN=" << who << "</subject_name>\n"
    << "      <validity><not_before>" << from << "</not_before><not_after>" << to << "</not_after></validity>\n"
    << "      <allow_rule>\n        " << kDomains << "\n";
  if (!publish.empty()) {
    g << "        <publish>\n          <topics>";
    for (const auto& t : publish) g << "<topic>" << t << "</topic>";
    g << "</topics>\n";
    if (!partition.empty()) g << "          <partitions><partition>" << partition << "</partition></partitions>\n";
    g << "        </publish>\n";
  }
  // Every reader reads the default partition (the world's writers) and robot.* (the robots').
  g << "        <subscribe>\n          <topics><topic>binn/*</topic></topics>\n"
    << "          <partitions><partition></partition><partition>robot.*</partition></partitions>\n"
    << "        </subscribe>\n"
    << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n";
  return g.str();
}

}  // namespace

Protection parse_protection(const std::string& name) {
  if (name == "full") return Protection::Full;
  if (name == "payload") return Protection::Payload;
  throw SecurityError("--protection '" + name + "': expected full or payload");
}

void init_security(const fs::path& dir, const std::vector<std::string>& robots, int days, bool force, Protection protection) {
  static const std::regex id_ok("[A-Za-z0-9_-]+");
  for (const auto& r : robots)
    if (!std::regex_match(r, id_ok))
      throw SecurityError("robot id '" + r + "': expected letters, digits, '_' or '-' only (it names a partition and a certificate)");
  if (days < 1) throw SecurityError("--days " + std::to_string(days) + ": expected at least 1");
  if (fs::exists(dir / "ca" / "ca.pem") && !force)
    throw SecurityError(dir.string() + " already holds a CA (ca/ca.pem): refusing to replace it and every identity it signed "
                                       "(--force replaces them)");
  std::error_code ec;
  fs::create_directories(dir / "ca", ec);
  if (ec) throw SecurityError(dir.string() + ": cannot be made (" + ec.message() + ")");
  fs::permissions(dir / "ca", fs::perms::owner_all, fs::perm_options::replace);
  Own<EVP_PKEY> ca_key = new_key();
  Own<X509> ca = new_cert("binn CA", ca_key.get(), nullptr, nullptr, days);
  write_file(dir / "ca" / "ca.key.pem", pem_of(ca_key.get()), true);
  write_file(dir / "ca" / "ca.pem", pem_of(ca.get()), false);

  const std::time_t now = std::time(nullptr);
  const std::string from = utc(now - 60), to = utc(now + static_cast<std::time_t>(days) * 86400);
  std::vector<Identity> who = {Identity::world(), Identity::observer()};
  for (const auto& r : robots) who.push_back(Identity::robot_id(r));
  std::ostringstream perms;
  perms << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
           "<!-- binn permissions (binn security init): only the world writes binn/world/* and binn/clock; robot.ID\n"
           "     writes binn/robot/* in partition robot.ID only; the observer writes nothing; all read binn/*. -->\n"
           "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
           "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd\">\n"
           "  <permissions>\n";
  for (const auto& w : who) {
    Own<EVP_PKEY> key = new_key();
    Own<X509> cert = new_cert(w.name(), key.get(), ca.get(), ca_key.get(), days);
    const fs::path d = dir / w.name();
    fs::create_directories(d, ec);
    if (ec) throw SecurityError(d.string() + ": cannot be made (" + ec.message() + ")");
    write_file(d / "key.pem", pem_of(key.get()), true);
    write_file(d / "cert.pem", pem_of(cert.get()), false);
    switch (w.kind) {
      case Identity::Kind::World: perms << grant_xml(w.name(), from, to, {"binn/world/*", "binn/clock"}, ""); break;
      case Identity::Kind::Robot: perms << grant_xml(w.name(), from, to, {"binn/robot/*"}, robot_partition(w.robot)); break;
      case Identity::Kind::Observer: perms << grant_xml(w.name(), from, to, {}, ""); break;
    }
  }
  perms << "  </permissions>\n</dds>\n";
  const std::string gov = governance_xml(protection);
  write_file(dir / "governance.xml", gov, false);
  write_file(dir / "governance.p7s", smime_signed(gov, ca.get(), ca_key.get()), false);
  write_file(dir / "permissions.xml", perms.str(), false);
  write_file(dir / "permissions.p7s", smime_signed(perms.str(), ca.get(), ca_key.get()), false);
}

}  // namespace binn::dds
