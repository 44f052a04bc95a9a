#include "dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/core_names.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "dds/qos.hpp"

namespace adrc::dds {

namespace {

namespace fs = std::filesystem;

// --- OpenSSL owners ---------------------------------------------------------------------------
struct BioFree {
  void operator()(BIO* b) const noexcept { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const noexcept { X509_free(x); }
};
struct CrlFree {
  void operator()(X509_CRL* c) const noexcept { X509_CRL_free(c); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const noexcept { EVP_PKEY_free(k); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const noexcept { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const noexcept { X509_STORE_CTX_free(c); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const noexcept { PKCS7_free(p); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Crl = std::unique_ptr<X509_CRL, CrlFree>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Store = std::unique_ptr<X509_STORE, StoreFree>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, StoreCtxFree>;
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;

// The last OpenSSL error as text ("" if none); clears the queue.
std::string openssl_error() {
  const unsigned long e = ERR_peek_last_error();
  std::string text;
  if (e != 0) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    text = buf;
  }
  ERR_clear_error();
  return text;
}

[[noreturn]] void fail(const std::string& what) {
  ERR_clear_error();
  throw SecurityError("DDS Security: " + what);
}

// Readable, non-empty regular file, else a SecurityError naming it and `what` it is.
void require_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail(what + " " + path + " is missing");
  if (!fs::is_regular_file(st)) fail(what + " " + path + " is not a file");
  if (::access(path.c_str(), R_OK) != 0) fail(what + " " + path + " is not readable by this user");
  if (fs::file_size(path, ec) == 0) fail(what + " " + path + " is empty");
}

Bio open_file(const std::string& path, const std::string& what) {
  require_file(path, what);
  Bio b(BIO_new_file(path.c_str(), "r"));
  if (!b) fail("cannot open " + what + " " + path + ": " + openssl_error());
  return b;
}

Cert load_certificate(const std::string& path, const std::string& what) {
  Bio b = open_file(path, what);
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(what + " " + path + " is not a PEM certificate (" + openssl_error() + ")");
  return c;
}

std::string name_text(const X509_NAME* name) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string time_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

void check_validity(const X509* c, const std::string& what) {
  if (X509_cmp_current_time(X509_get0_notBefore(c)) > 0) {
    fail(what + " is not valid before " + time_text(X509_get0_notBefore(c)) +
         " (check this host's clock)");
  }
  if (X509_cmp_current_time(X509_get0_notAfter(c)) < 0) {
    fail(what + " expired on " + time_text(X509_get0_notAfter(c)) +
         " (issue a new one: scripts/dds-security)");
  }
}

// Cyclone's PKI-DH accepts RSA 2048 and EC P-256 keys only.
void check_key_kind(EVP_PKEY* key, const std::string& what) {
  const int id = EVP_PKEY_get_base_id(key);
  if (id == EVP_PKEY_RSA) {
    if (EVP_PKEY_get_bits(key) != 2048) {
      fail(what + " has an RSA key of " + std::to_string(EVP_PKEY_get_bits(key)) +
           " bits: Cyclone DDS accepts RSA 2048 or EC P-256 (prime256v1) only");
    }
    return;
  }
  if (id == EVP_PKEY_EC) {
    char group[64] = {0};
    std::size_t len = 0;
    if (EVP_PKEY_get_utf8_string_param(key, OSSL_PKEY_PARAM_GROUP_NAME, group, sizeof group,
                                       &len) == 1 &&
        std::string_view(group) == "prime256v1") {
      return;
    }
    fail(what + " has an EC key on curve '" + std::string(group) +
         "': Cyclone DDS accepts RSA 2048 or EC P-256 (prime256v1) only");
  }
  fail(what + " has a key that is neither RSA 2048 nor EC P-256: Cyclone DDS accepts only these");
}

// The role's certificate: valid now, issued by the identity CA, not on the CRL.
void verify_identity(X509* cert, X509* ca, const SecurityFiles& f) {
  Store store(X509_STORE_new());
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!store || !ctx || X509_STORE_add_cert(store.get(), ca) != 1) {
    fail("OpenSSL cannot set up a certificate store: " + openssl_error());
  }
  if (!f.crl.empty()) {
    Bio b = open_file(f.crl, "revocation list");
    Crl crl(PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
    if (!crl) fail("revocation list " + f.crl + " is not a PEM CRL (" + openssl_error() + ")");
    if (X509_CRL_verify(crl.get(), X509_get0_pubkey(ca)) != 1) {
      fail("revocation list " + f.crl + " is not signed by the identity CA " + f.identity_ca);
    }
    X509_STORE_add_crl(store.get(), crl.get());
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) == 1) {
    ERR_clear_error();
    return;
  }
  const int err = X509_STORE_CTX_get_error(ctx.get());
  const std::string subject = name_text(X509_get_subject_name(cert));
  switch (err) {
    case X509_V_ERR_CERT_REVOKED:
      fail("certificate " + f.certificate + " (" + subject + ") is revoked (" + f.crl + ")");
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
    case X509_V_ERR_UNABLE_TO_VERIFY_LEAF_SIGNATURE:
      fail("certificate " + f.certificate + " is not issued by the identity CA " + f.identity_ca +
           " (its issuer: " + name_text(X509_get_issuer_name(cert)) + ")");
    case X509_V_ERR_CRL_HAS_EXPIRED:
      fail("revocation list " + f.crl + " has expired: make a new one with the identity CA");
    default:
      fail("certificate " + f.certificate + " does not verify against " + f.identity_ca + ": " +
           X509_verify_cert_error_string(err));
  }
}

void check_private_key(X509* cert, const SecurityFiles& f) {
  Bio b = open_file(f.private_key, "private key");
  Key key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, const_cast<char*>("")));
  if (!key) {
    fail("private key " + f.private_key +
         " cannot be read (not PEM, or protected by a password: not supported) (" +
         openssl_error() + ")");
  }
  if (X509_check_private_key(cert, key.get()) != 1) {
    fail("private key " + f.private_key + " does not belong to certificate " + f.certificate);
  }
}

// S/MIME signed document verified against the permissions CA; returns the signed content.
std::string verified_document(const std::string& path, X509* permissions_ca,
                              const std::string& ca_path, const std::string& what) {
  Bio in = open_file(path, what);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) {
    fail(what + " " + path + " is not an S/MIME signed document (" + openssl_error() +
         "): sign it with the permissions CA (openssl smime -sign -text ...)");
  }
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), permissions_ca) != 1) {
    fail("OpenSSL cannot set up a certificate store: " + openssl_error());
  }
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    const int reason = ERR_GET_REASON(ERR_peek_last_error());
    std::string signer = "?";
    if (STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0)) {
      if (sk_X509_num(signers) > 0)
        signer = name_text(X509_get_subject_name(sk_X509_value(signers, 0)));
      sk_X509_free(signers);
    }
    if (reason == PKCS7_R_DIGEST_FAILURE || reason == PKCS7_R_SIGNATURE_FAILURE) {
      fail(what + " " + path +
           " was changed after it was signed (its signature does not match "
           "its content): sign it again with the permissions CA");
    }
    if (reason == PKCS7_R_CERTIFICATE_VERIFY_ERROR || reason == PKCS7_R_NO_SIGNERS) {
      fail(what + " " + path + " is not signed by the permissions CA " + ca_path +
           " (signed by: " + signer + ")");
    }
    fail(what + " " + path + " does not verify against the permissions CA " + ca_path + ": " +
         openssl_error());
  }
  ERR_clear_error();
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// --- a little XML: these documents have no element nested in one of the same name ---------------
std::string strip_comments(std::string xml) {
  for (std::size_t a; (a = xml.find("<!--")) != std::string::npos;) {
    const std::size_t b = xml.find("-->", a + 4);
    xml.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  return xml;
}

// Inner text of every <tag ...>...</tag> (and "" for <tag/>) in xml, in order.
std::vector<std::string_view> elements(std::string_view xml, std::string_view tag) {
  std::vector<std::string_view> out;
  const std::string open = "<" + std::string(tag);
  const std::string close = "</" + std::string(tag) + ">";
  std::size_t pos = 0;
  while ((pos = xml.find(open, pos)) != std::string_view::npos) {
    const std::size_t after = pos + open.size();
    if (after >= xml.size()) break;
    const char next = xml[after];
    if (next != '>' && next != '/' && !std::isspace(static_cast<unsigned char>(next))) {
      pos = after;
      continue;  // a longer tag name with this prefix
    }
    const std::size_t gt = xml.find('>', after);
    if (gt == std::string_view::npos) break;
    if (xml[gt - 1] == '/') {
      out.emplace_back();
      pos = gt + 1;
      continue;
    }
    const std::size_t end = xml.find(close, gt + 1);
    if (end == std::string_view::npos) break;
    out.push_back(xml.substr(gt + 1, end - gt - 1));
    pos = end + close.size();
  }
  return out;
}

std::string trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  std::string t(s);
  // The entities the script writes.
  for (const auto& [from, to] : {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t p; (p = t.find(from)) != std::string::npos;)
      t.replace(p, std::strlen(from), to);
  }
  return t;
}

std::optional<long> to_long(std::string_view s) {
  const std::string t = trim(s);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (*end != '\0') return std::nullopt;
  return v;
}

// <domains>: <id>N</id> and <id_range><min>A</min><max>B</max></id_range> (either end optional).
bool domains_cover(std::string_view domains, int domain_id) {
  for (std::string_view id : elements(domains, "id")) {
    if (to_long(id) == domain_id) return true;
  }
  for (std::string_view range : elements(domains, "id_range")) {
    const auto mins = elements(range, "min");
    const auto maxs = elements(range, "max");
    const long lo = mins.empty() ? 0 : to_long(mins[0]).value_or(LONG_MAX);
    const long hi = maxs.empty() ? LONG_MAX : to_long(maxs[0]).value_or(LONG_MIN);
    if (domain_id >= lo && domain_id <= hi) return true;
  }
  return false;
}

// Subject names compared as sets of attribute=value ("CN=a,O=b" == "O=b, CN=a" == "/O=b/CN=a").
std::vector<std::string> subject_parts(std::string_view s) {
  std::vector<std::string> parts;
  const char sep = !s.empty() && s.front() == '/' ? '/' : ',';
  std::string cur;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      cur += s[++i];
    } else if (s[i] == sep) {
      if (!trim(cur).empty()) parts.push_back(trim(cur));
      cur.clear();
    } else {
      cur += s[i];
    }
  }
  if (!trim(cur).empty()) parts.push_back(trim(cur));
  for (std::string& p : parts) {
    const std::size_t eq = p.find('=');
    if (eq == std::string::npos) continue;
    std::string key = trim(p.substr(0, eq));
    std::transform(key.begin(), key.end(), key.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    p = key + "=" + trim(p.substr(eq + 1));
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

// "CCYY-MM-DDThh:mm:ss[Z|(+|-)hh:mm]" (OMG DDS Security 9.4.1.3.2.2) -> seconds since the epoch.
bool parse_xml_time(std::string_view text, std::time_t& out) {
  const std::string t = trim(text);
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(t.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &consumed) != 6) {
    return false;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  std::time_t v = timegm(&tm);
  std::string_view rest = std::string_view(t).substr(static_cast<std::size_t>(consumed));
  if (!rest.empty() && rest.front() == '.') {  // fractions of a second
    rest.remove_prefix(1);
    while (!rest.empty() && std::isdigit(static_cast<unsigned char>(rest.front())))
      rest.remove_prefix(1);
  }
  if (rest.empty() || rest == "Z") {
    out = v;
    return true;
  }
  int hh = 0, mm = 0;
  if ((rest.front() == '+' || rest.front() == '-') &&
      std::sscanf(std::string(rest.substr(1)).c_str(), "%2d:%2d", &hh, &mm) == 2) {
    const std::time_t offset = (hh * 60 + mm) * 60;
    out = rest.front() == '+' ? v - offset : v + offset;
    return true;
  }
  return false;
}

std::string utc_text(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

void check_governance(const std::string& xml_signed, int domain_id, const SecurityFiles& f) {
  const std::string xml = strip_comments(xml_signed);
  const auto rules = elements(xml, "domain_rule");
  if (rules.empty()) fail("governance " + f.governance + " has no <domain_rule>");
  for (std::string_view rule : rules) {
    const auto domains = elements(rule, "domains");
    if (!domains.empty() && domains_cover(domains[0], domain_id)) return;
  }
  fail("governance " + f.governance + " has no rule for domain " + std::to_string(domain_id) +
       " (make the credentials with scripts/dds-security init --domains MIN-MAX)");
}

// The decision of the grant's rules for one operation (9.4.1.3.2.3): the first allow_rule or
// deny_rule whose domains cover the domain and whose <publish>/<subscribe> section has a matching
// topic expression decides; else <default>. Partitions and data tags are not used by the bench.
bool grant_allows(std::string_view grant, int domain_id, std::string_view section,
                  const std::string& topic) {
  struct Rule {
    std::size_t pos;
    bool allow;
    std::string_view body;
  };
  std::vector<Rule> rules;
  for (const bool allow : {true, false}) {
    for (std::string_view body : elements(grant, allow ? "allow_rule" : "deny_rule")) {
      rules.push_back({static_cast<std::size_t>(body.data() - grant.data()), allow, body});
    }
  }
  std::sort(rules.begin(), rules.end(), [](const Rule& a, const Rule& b) { return a.pos < b.pos; });
  for (const Rule& r : rules) {
    const auto domains = elements(r.body, "domains");
    if (domains.empty() || !domains_cover(domains[0], domain_id)) continue;
    for (std::string_view part : elements(r.body, section)) {
      for (std::string_view topics : elements(part, "topics")) {
        for (std::string_view expr : elements(topics, "topic")) {
          if (topic_matches(trim(expr), topic)) return r.allow;
        }
      }
    }
  }
  const auto def = elements(grant, "default");
  return !def.empty() && trim(def[0]) == "ALLOW";
}

// Which role of scripts/dds-security may do it, for the message.
std::string role_hint(std::string_view section, const std::string& type) {
  if (section == "subscribe") return "every role of scripts/dds-security may read it";
  if (type == "AttitudeReference") return "that is the operator's role";
  if (type == "Telemetry") return "that is the controller's role";
  if (type == "PlantTruth") return "that is the plant's role";
  if (type == "BenchStatus") return "that is the controller's and the plant's role";
  return "no role of scripts/dds-security may";
}

void check_permissions(const std::string& xml_signed, X509* cert, int domain_id,
                       std::string_view prefix, const TopicUse& use, const Security& s,
                       const SecurityFiles& f) {
  const std::string xml = strip_comments(xml_signed);
  const std::string subject = name_text(X509_get_subject_name(cert));
  const auto want = subject_parts(subject);
  std::optional<std::string_view> grant;
  std::vector<std::string> others;
  for (std::string_view g : elements(xml, "grant")) {
    const auto names = elements(g, "subject_name");
    if (names.empty()) continue;
    if (subject_parts(trim(names[0])) == want) {
      grant = g;
      break;
    }
    others.push_back(trim(names[0]));
  }
  if (!grant) {
    std::string list;
    for (const std::string& o : others) list += (list.empty() ? "" : "; ") + o;
    fail("permissions " + f.permissions + " have no grant for this certificate's subject '" +
         subject + "' (grants for: " + (list.empty() ? "none" : list) + ")");
  }
  const auto validity = elements(*grant, "validity");
  if (validity.empty()) fail("permissions " + f.permissions + ": the grant has no <validity>");
  const auto nb = elements(validity[0], "not_before");
  const auto na = elements(validity[0], "not_after");
  std::time_t not_before = 0, not_after = 0;
  if (nb.empty() || na.empty() || !parse_xml_time(nb[0], not_before) ||
      !parse_xml_time(na[0], not_after)) {
    fail("permissions " + f.permissions +
         ": <validity> wants <not_before> and <not_after> as CCYY-MM-DDThh:mm:ss");
  }
  const std::time_t now = std::time(nullptr);
  if (now < not_before) {
    fail("permissions " + f.permissions + " are not valid before " + utc_text(not_before) +
         " (check this host's clock)");
  }
  if (now > not_after) {
    fail("permissions " + f.permissions + " expired on " + utc_text(not_after) +
         " (issue new ones: scripts/dds-security)");
  }
  // Joining the domain needs a rule that covers it.
  bool covered = false;
  for (const std::string_view tag : {"allow_rule", "deny_rule"}) {
    for (std::string_view rule : elements(*grant, tag)) {
      const auto domains = elements(rule, "domains");
      covered = covered || (!domains.empty() && domains_cover(domains[0], domain_id));
    }
  }
  if (!covered) {
    fail("permissions " + f.permissions + " of role " + s.role + " do not cover domain " +
         std::to_string(domain_id));
  }
  for (const auto& [section, types] : {std::pair{std::string_view("publish"), &use.publish},
                                       std::pair{std::string_view("subscribe"), &use.subscribe}}) {
    for (const std::string& type : *types) {
      const std::string topic = std::string(prefix) + "/" + type;
      if (!grant_allows(*grant, domain_id, section, topic)) {
        fail("role " + s.role + " may not " + std::string(section) + " " + topic + " in domain " +
             std::to_string(domain_id) + " (" + f.permissions + "); " + role_hint(section, type));
      }
    }
  }
}

bool valid_role(std::string_view r) {
  if (r.empty() || r == "." || r == ".." || r.size() > 64) return false;
  return std::all_of(r.begin(), r.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

std::string list_roles(const fs::path& roles) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(roles, ec)) {
    if (e.is_directory() && e.path().filename().string().front() != '.') {
      names.push_back(e.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

}  // namespace

bool topic_matches(std::string_view p, std::string_view t) noexcept {
  std::size_t pi = 0, ti = 0, star_p = std::string_view::npos, star_t = 0;
  while (ti < t.size()) {
    if (pi < p.size() && p[pi] == '*') {
      star_p = pi++;
      star_t = ti;
      continue;
    }
    if (pi < p.size() && p[pi] == '[') {
      std::size_t q = pi + 1;
      const bool negate = q < p.size() && p[q] == '!';
      if (negate) ++q;
      bool hit = false;
      const std::size_t first = q;
      while (q < p.size() && (p[q] != ']' || q == first)) {
        if (q + 2 < p.size() && p[q + 1] == '-' && p[q + 2] != ']') {
          hit = hit || (t[ti] >= p[q] && t[ti] <= p[q + 2]);
          q += 3;
        } else {
          hit = hit || t[ti] == p[q];
          ++q;
        }
      }
      if (q < p.size() && hit != negate) {
        pi = q + 1;
        ++ti;
        continue;
      }
    } else if (pi < p.size() && (p[pi] == '?' || p[pi] == t[ti])) {
      ++pi;
      ++ti;
      continue;
    }
    if (star_p == std::string_view::npos) return false;
    pi = star_p + 1;
    ti = ++star_t;
  }
  while (pi < p.size() && p[pi] == '*') ++pi;
  return pi == p.size();
}

SecurityFiles security_files(const Security& s) {
  if (s.dir.empty()) fail("--dds-security needs the folder made by scripts/dds-security init");
  if (!valid_role(s.role)) {
    fail("role name '" + s.role + "' invalid: letters, digits, '_', '-', '.' (a folder of " +
         s.dir + "/roles)");
  }
  std::error_code ec;
  const fs::path dir = fs::absolute(s.dir, ec);
  if (ec || !fs::is_directory(dir)) {
    fail(s.dir + " is not a folder (make one: scripts/dds-security init " + s.dir + ")");
  }
  const fs::path roles = dir / "roles";
  if (!fs::is_directory(roles / s.role)) {
    fail("no role '" + s.role + "' in " + dir.string() + " (roles there: " + list_roles(roles) +
         "; add one: scripts/dds-security add-role " + s.dir + " " + s.role + ")");
  }
  SecurityFiles f;
  f.identity_ca = (dir / "identity_ca.pem").string();
  f.permissions_ca = (dir / "permissions_ca.pem").string();
  f.governance = (dir / "governance.p7s").string();
  if (fs::exists(dir / "crl.pem")) f.crl = (dir / "crl.pem").string();
  f.certificate = (roles / s.role / "cert.pem").string();
  f.private_key = (roles / s.role / "key.pem").string();
  f.permissions = (roles / s.role / "permissions.p7s").string();
  return f;
}

void check_security(const Security& s, int domain_id, std::string_view topic_prefix,
                    const TopicUse& use) {
  const SecurityFiles f = security_files(s);
  const Cert identity_ca = load_certificate(f.identity_ca, "identity CA");
  check_validity(identity_ca.get(), "identity CA " + f.identity_ca);
  const Cert permissions_ca = load_certificate(f.permissions_ca, "permissions CA");
  check_validity(permissions_ca.get(), "permissions CA " + f.permissions_ca);
  const Cert cert = load_certificate(f.certificate, "certificate");
  check_validity(cert.get(), "certificate " + f.certificate + " of role " + s.role);
  verify_identity(cert.get(), identity_ca.get(), f);
  {
    Key pub(X509_get_pubkey(cert.get()));
    if (pub) check_key_kind(pub.get(), "certificate " + f.certificate);
  }
  check_private_key(cert.get(), f);
  const std::string governance =
      verified_document(f.governance, permissions_ca.get(), f.permissions_ca, "governance");
  check_governance(governance, domain_id, f);
  const std::string permissions =
      verified_document(f.permissions, permissions_ca.get(), f.permissions_ca, "permissions");
  check_permissions(permissions, cert.get(), domain_id, topic_prefix, use, s, f);
}

Qos security_qos(const Security& s) {
  const SecurityFiles f = security_files(s);
  Qos q;
  const auto file = [](const std::string& path) { return "file:" + path; };
  q.property("dds.sec.auth.library.path", "dds_security_auth")
      .property("dds.sec.auth.library.init", "init_authentication")
      .property("dds.sec.auth.library.finalize", "finalize_authentication")
      .property("dds.sec.auth.identity_ca", file(f.identity_ca))
      .property("dds.sec.auth.identity_certificate", file(f.certificate))
      .property("dds.sec.auth.private_key", file(f.private_key))
      .property("dds.sec.crypto.library.path", "dds_security_crypto")
      .property("dds.sec.crypto.library.init", "init_crypto")
      .property("dds.sec.crypto.library.finalize", "finalize_crypto")
      .property("dds.sec.access.library.path", "dds_security_ac")
      .property("dds.sec.access.library.init", "init_access_control")
      .property("dds.sec.access.library.finalize", "finalize_access_control")
      .property("dds.sec.access.permissions_ca", file(f.permissions_ca))
      .property("dds.sec.access.governance", file(f.governance))
      .property("dds.sec.access.permissions", file(f.permissions));
  if (!f.crl.empty()) q.property("org.eclipse.cyclonedds.sec.auth.crl", file(f.crl));
  return q;
}

std::string describe_security(const Security& s) {
  std::error_code ec;
  return "role " + s.role + " from " + fs::absolute(s.dir, ec).string();
}

}  // namespace adrc::dds
