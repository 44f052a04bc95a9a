// DDS Security with real participants and real processes, on this host (labels dds, process).
// The credentials come from the ctest fixture dds.security.credentials (make_test_credentials.sh,
// once per build); the bench is adrc-bridge-publisher --references, the controller's own DDS
// path (hil::DdsNode: Telemetry out, AttitudeReference through the ReferenceGate into the
// mailbox) without a CAN bus. Given the bench with security on,
//   - every role may do what the table of docs/dds.md says and nothing else;
//   - bad credentials (permissions of another CA or edited after signing, a certificate expired,
//     revoked, of another identity CA or of another role, a missing key, an unknown role, a role
//     without the permission) are one line at start from each program, and Cyclone itself
//     refuses them too;
//   - the operator's reference is taken, and an observer reads the telemetry;
//   - a participant without credentials neither discovers the bench nor gets a reference through;
//   - an observer cannot get a reference accepted: refused at start, and its writer refused by
//     Cyclone when our check is bypassed;
//   - a revoked operator that kept its files (and the old CRL) gets nothing accepted;
//   - a capture of the loopback traffic shows the telemetry values with security off and none
//     of them with security on.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <thread>

#include "dds/security.hpp"
#include "dds/topics.hpp"
#include "dds_test_support.hpp"

namespace adrc::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kCredentials = ADRC_TEST_SECURITY_DIR;
const std::string kBench = ADRC_BRIDGE_PUBLISHER;
const std::string kPublisher = ADRC_TEST_PUBLISHER;
const std::string kTelemetry = ADRC_HIL_TELEMETRY;
const std::string kReference = ADRC_HIL_REFERENCE;
const std::string kScript = ADRC_DDS_SECURITY_SCRIPT;

std::string cred(const std::string& name) {
  return kCredentials + "/" + name;
}

std::vector<std::string> bus_args(const dds::BusConfig& c) {
  return {"--domain", std::to_string(c.domain_id), "--topic-prefix", c.topic_prefix};
}
std::vector<std::string> sec_args(const std::string& dir, const std::string& role) {
  return {"--dds-security", dir, "--dds-role", role};
}
std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < s.size()) {
    std::size_t b = s.find('\n', a);
    if (b == std::string::npos) b = s.size();
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

// "references accepted=1 rejected=0 forwarded=1" from the bench's last line.
std::map<std::string, long> bench_counts(const std::string& out) {
  std::map<std::string, long> m;
  static const std::regex kv("([a-z_]+)=([0-9]+)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), kv); it != std::sregex_iterator();
       ++it) {
    m[(*it)[1]] = std::stol((*it)[2]);
  }
  return m;
}

// The bench with security on: runs `seconds` at 100 Hz, takes references, waits for nobody.
class SecureBench {
 public:
  SecureBench(const dds::BusConfig& bus, double seconds, const std::string& dir = cred("main"))
      : out_(temp_path("bench.out")),
        child_(cat(cat({kBench, "--rate", "100", "--duration", std::to_string(seconds),
                        "--wait-timeout", "0", "--references"},
                       bus_args(bus)),
                   sec_args(dir, "controller")),
               out_, temp_path("bench.err")) {}
  // Waits for the end; the counters of its last line.
  std::map<std::string, long> finish() {
    EXPECT_EQ(child_.wait(30s), 0) << read_file(out_);
    return bench_counts(read_file(out_));
  }

 private:
  std::string out_;
  Child child_;
};

// ---------------------------------------------------------------------------------------------
TEST(Security, EachRoleMayDoWhatTheTableSaysAndNothingElse) {
  const dds::BusConfig bus = test_bus("table");
  const std::vector<std::string> types = {"Telemetry", "PlantTruth", "AttitudeReference",
                                          "BenchStatus"};
  const std::map<std::string, std::vector<std::string>> publishes = {
      {"controller", {"Telemetry", "BenchStatus"}},
      {"plant", {"PlantTruth", "BenchStatus"}},
      {"operator", {"AttitudeReference"}},
      {"observer", {}}};
  for (const auto& [role, allowed] : publishes) {
    const dds::Security s{cred("main"), role};
    for (const std::string& type : types) {
      const bool may = std::find(allowed.begin(), allowed.end(), type) != allowed.end();
      const dds::TopicUse pub{.publish = {type}, .subscribe = {}};
      if (may) {
        EXPECT_NO_THROW(dds::check_security(s, bus.domain_id, bus.topic_prefix, pub))
            << role << type;
      } else {
        try {
          dds::check_security(s, bus.domain_id, bus.topic_prefix, pub);
          ADD_FAILURE() << role << " may publish " << type;
        } catch (const dds::SecurityError& e) {
          EXPECT_NE(std::string(e.what()).find("role " + role + " may not publish"),
                    std::string::npos)
              << e.what();
        }
      }
      // Everyone reads everything.
      EXPECT_NO_THROW(dds::check_security(s, bus.domain_id, bus.topic_prefix,
                                          {.publish = {}, .subscribe = {type}}))
          << role << type;
    }
    // Another bench's prefix is not covered ('t*' only).
    EXPECT_THROW(
        dds::check_security(s, bus.domain_id, "adrc", {.publish = {}, .subscribe = {"Telemetry"}}),
        dds::SecurityError);
  }
}

TEST(Security, TopicExpressionsMatchLikeFnmatch) {
  EXPECT_TRUE(dds::topic_matches("*", "adrc/Telemetry"));
  EXPECT_TRUE(dds::topic_matches("t*/Telemetry", "t123_x/Telemetry"));
  EXPECT_TRUE(dds::topic_matches("a?rc/[A-Z]elemetry", "adrc/Telemetry"));
  EXPECT_TRUE(dds::topic_matches("adrc/[!X]*", "adrc/Telemetry"));
  EXPECT_FALSE(dds::topic_matches("t*/Telemetry", "adrc/Telemetry"));
  EXPECT_FALSE(dds::topic_matches("adrc/Telemetry", "adrc/TelemetryX"));
  EXPECT_FALSE(dds::topic_matches("adrc/[!T]*", "adrc/Telemetry"));
  EXPECT_FALSE(dds::topic_matches("", "a"));
}

// The script's refusals need no openssl run: they come before any.
TEST(Security, TheScriptNeverOverwritesAndNamesWhatIsWrong) {
  const std::string main_dir = cred("main");
  const auto stamp = fs::last_write_time(main_dir + "/roles/operator/cert.pem");
  // init on credentials it made: nothing changed, exit 0.
  RunResult r = run({kScript, "init", main_dir}, 30s);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("already holds credentials; nothing changed"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(main_dir + "/roles/operator/cert.pem"), stamp);
  // init into a folder with other content: refused.
  const std::string other = temp_path("notcreds");
  fs::create_directories(other);
  { std::ofstream(other + "/notes.txt") << "mine\n"; }
  r = run({kScript, "init", other}, 30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("not empty: not writing into it (--force"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(other + "/notes.txt"));
  // an existing role, an unknown one, bad values, no command.
  r = run({kScript, "add-role", main_dir, "operator"}, 30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("role 'operator' exists already"), std::string::npos) << r.err;
  r = run({kScript, "revoke", main_dir, "nobody"}, 30s);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no role 'nobody'"), std::string::npos) << r.err;
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{kScript, "init", other + "/x", "--domains", "5-300"},
        {kScript, "init", other + "/x", "--topic-prefix", "bad prefix"},
        {kScript, "add-role", main_dir, "Bad/Name"},
        {kScript, "add-role", main_dir, "x", "--valid-from", "2020"},
        {kScript, "frobnicate"},
        {kScript}}) {
    r = run(bad, 30s);
    EXPECT_EQ(r.exit_code, 2) << bad.back() << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  EXPECT_FALSE(fs::exists(other + "/x"));
  r = run({kScript, "--help"}, 30s);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd :
       {"init DIR", "add-role DIR NAME", "revoke DIR NAME", "export DIR ROLE DEST"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  }
  // export: the role's files and the public ones, never the CA keys.
  const std::string dest = temp_path("exported");
  fs::remove_all(dest);
  r = run({kScript, "export", main_dir, "observer", dest}, 30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dest + "/roles/observer/key.pem"));
  EXPECT_FALSE(fs::exists(dest + "/roles/operator"));
  EXPECT_FALSE(fs::exists(dest + "/private"));
  EXPECT_NO_THROW(dds::check_security({dest, "observer"}, 0, "t1",
                                      {.publish = {}, .subscribe = {"Telemetry"}}));
}

// ---------------------------------------------------------------------------------------------
struct BadCase {
  std::string dir;
  std::string role;
  std::string expected;  // in the one line
  bool cyclone_refuses_participant;
};

// main, with the observer's certificate and key in the operator's folder.
std::string swapped_certificate() {
  const std::string dir = temp_path("swapped");
  fs::remove_all(dir);
  fs::copy(cred("main"), dir, fs::copy_options::recursive);
  for (const char* f : {"cert.pem", "key.pem"}) {
    fs::copy_file(dir + "/roles/observer/" + f, dir + "/roles/operator/" + f,
                  fs::copy_options::overwrite_existing);
  }
  return dir;
}

std::string without_key() {
  const std::string dir = temp_path("nokey");
  fs::remove_all(dir);
  fs::copy(cred("main"), dir, fs::copy_options::recursive);
  fs::remove(dir + "/roles/operator/key.pem");
  return dir;
}

TEST(Security, BadCredentialsAreOneClearLineAtStartAndCycloneRefusesThemToo) {
  const dds::BusConfig bus = test_bus("bad");
  const std::vector<BadCase> cases = {
      {cred("foreign"), "observer", "is not signed by the permissions CA", true},
      {cred("tampered"), "observer", "was changed after it was signed", true},
      {cred("main"), "expired", "expired on 2020-01-02 00:00:00 UTC", true},
      {cred("revoked"), "visitor", "is revoked", true},
      {cred("alien"), "operator", "is not issued by the identity CA", true},
      {swapped_certificate(), "operator", "have no grant for this certificate's subject", true},
      {without_key(), "operator", "key.pem is missing", false},
      {cred("main"), "nobody", "no role 'nobody'", false},
      {cred("main"), "observer", "role observer may not publish", false},  // hil-reference only
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.dir + " " + c.role);
    std::vector<std::vector<std::string>> programs = {
        cat(cat({kReference}, cat(bus_args(bus), sec_args(c.dir, c.role))),
            {"--wait", "1", "hold"}),
        cat(cat({kBench, "--duration", "1", "--references"}, bus_args(bus)),
            sec_args(c.dir, c.role))};
    if (c.expected.find("may not publish") == std::string::npos) {  // observers may read
      programs.push_back(cat(cat({kTelemetry, "stats"}, bus_args(bus)), sec_args(c.dir, c.role)));
    }
    for (const auto& argv : programs) {
      SCOPED_TRACE(argv[0]);
      const auto t0 = std::chrono::steady_clock::now();
      const RunResult r = run(argv, 20s);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      const auto err = lines(r.err);
      ASSERT_EQ(err.size(), 1u) << r.err;
      EXPECT_NE(err[0].find("DDS Security: "), std::string::npos) << err[0];
      EXPECT_NE(err[0].find(c.expected), std::string::npos) << err[0];
      EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);  // at start, not after a timeout
    }
    // Not just our check: Cyclone refuses the participant itself with these files.
    if (c.cyclone_refuses_participant) {
      const dds::Qos qos = dds::security_qos({c.dir, c.role});
      EXPECT_THROW(dds::Participant(static_cast<dds_domainid_t>(bus.domain_id), &qos),
                   dds::DdsError);
    }
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Security, TheOperatorsReferenceIsTakenAndTheObserverReadsTheTelemetry) {
  const dds::BusConfig bus = test_bus("op");
  SecureBench bench(bus, 8.0);
  const RunResult stats =
      run(cat(cat({kTelemetry, "stats", "--duration", "3", "--interval", "0", "--timeout", "6"},
                  bus_args(bus)),
              sec_args(cred("main"), "observer")),
          20s);
  EXPECT_EQ(stats.exit_code, 0) << stats.err;
  EXPECT_NE(stats.out.find("summary topic=Telemetry"), std::string::npos) << stats.out;
  const RunResult ref =
      run(cat(cat({kReference, "--wait", "10"}, bus_args(bus)),
              cat(sec_args(cred("main"), "operator"), {"attitude", "--rpy-deg", "10", "0", "0"})),
          20s);
  EXPECT_EQ(ref.exit_code, 0) << ref.err;
  const auto counts = bench.finish();
  EXPECT_EQ(counts.at("accepted"), 1);
  EXPECT_EQ(counts.at("rejected"), 0);
  EXPECT_EQ(counts.at("forwarded"), 1);
  EXPECT_GT(counts.at("written"), 0);
}

// Topic names of the publications a participant has discovered, for `seconds`.
std::vector<std::string> discovered_publications(const dds::Participant& p, double seconds) {
  const dds_entity_t reader =
      dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  EXPECT_GT(reader, 0);
  std::vector<std::string> names;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    void* samples[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        names.emplace_back(static_cast<dds_builtintopic_endpoint_t*>(samples[i])->topic_name);
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(50ms);
  }
  dds_delete(reader);
  return names;
}

TEST(Security, AParticipantWithoutCredentialsNeitherDiscoversTheBenchNorGetsAReferenceThrough) {
  const dds::BusConfig bus = test_bus("plain");
  SecureBench bench(bus, 8.0);
  // The same tools, without credentials.
  Child blind(
      cat(cat({kReference, "--rate", "20", "--duration", "4", "--wait", "1"}, bus_args(bus)),
          {"attitude", "--rpy-deg", "10", "0", "0"}),
      temp_path("blind.out"), temp_path("blind.err"));
  const RunResult once = run(cat(cat({kReference, "--wait", "3"}, bus_args(bus)), {"hold"}), 20s);
  EXPECT_EQ(once.exit_code, 1) << once.err;
  EXPECT_NE(once.err.find("no subscriber"), std::string::npos) << once.err;
  const RunResult stats =
      run(cat({kTelemetry, "stats", "--timeout", "3", "--interval", "0"}, bus_args(bus)), 20s);
  EXPECT_EQ(stats.exit_code, 1) << stats.err;
  EXPECT_NE(stats.err.find("no data"), std::string::npos) << stats.err;
  // Discovery itself: the bench's endpoints stay invisible to a plain participant (discovery is
  // protected), while a participant with credentials sees them.
  {
    dds::Bus plain(bus);
    const auto seen = discovered_publications(plain.participant(), 2.0);
    for (const std::string& t : seen) {
      EXPECT_NE(t.rfind(bus.topic_prefix + "/", 0), 0u) << "plain participant discovered " << t;
    }
  }
  EXPECT_EQ(blind.wait(20s), 0);
  const auto counts = bench.finish();
  EXPECT_EQ(counts.at("accepted"), 0);
  EXPECT_EQ(counts.at("rejected"), 0);
  EXPECT_EQ(counts.at("forwarded"), 0);
}

TEST(Security, APlainParticipantCannotSeeWhatACredentialedOneSees) {
  // The control of the test above: the same discovery with the observer's credentials finds the
  // bench's Telemetry writer, so "nothing discovered" there is not a broken discovery.
  const dds::BusConfig bus = test_bus("ctl");
  SecureBench bench(bus, 5.0);
  dds::BusConfig secure = bus;
  secure.security = dds::Security{cred("main"), "observer"};
  dds::Bus observer(secure);
  const auto seen = discovered_publications(observer.participant(), 3.0);
  EXPECT_NE(std::find(seen.begin(), seen.end(), bus.topic_prefix + "/Telemetry"), seen.end());
  bench.finish();
}

TEST(Security, AnObserverCannotGetAReferenceAccepted) {
  const dds::BusConfig bus = test_bus("obs");
  SecureBench bench(bus, 7.0);
  // The tool refuses at start.
  const RunResult r = run(cat(cat({kReference, "--wait", "3"}, bus_args(bus)),
                              cat(sec_args(cred("main"), "observer"), {"hold"})),
                          20s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("role observer may not publish " + bus.topic_prefix + "/AttitudeReference"),
            std::string::npos)
      << r.err;
  // Past our check, Cyclone's access control refuses the writer.
  dds::BusConfig secure = bus;
  secure.security = dds::Security{cred("main"), "observer"};
  dds::Bus observer(secure);
  try {
    auto w = observer.writer<dds::AttitudeReference>();
    ADD_FAILURE() << "the observer created an AttitudeReference writer";
  } catch (const dds::DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << e.what();
  }
  const auto counts = bench.finish();
  EXPECT_EQ(counts.at("accepted"), 0);
  EXPECT_EQ(counts.at("forwarded"), 0);
}

TEST(Security, ARevokedOperatorThatKeptItsFilesGetsNothingAccepted) {
  const dds::BusConfig bus = test_bus("rev");
  SecureBench bench(bus, 8.0);
  // With the old CRL its own check passes; the bench has the new one and refuses the handshake.
  const RunResult once = run(cat(cat({kReference, "--wait", "3"}, bus_args(bus)),
                                 cat(sec_args(cred("stolen"), "visitor"), {"hold"})),
                             20s);
  EXPECT_EQ(once.exit_code, 1) << once.err;
  EXPECT_NE(once.err.find("no subscriber"), std::string::npos) << once.err;
  // The operator that was not revoked gets through in the same run.
  const RunResult ok = run(cat(cat({kReference, "--wait", "10"}, bus_args(bus)),
                               cat(sec_args(cred("main"), "operator"), {"hold"})),
                           20s);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  const auto counts = bench.finish();
  EXPECT_EQ(counts.at("accepted"), 1);
}

// ---------------------------------------------------------------------------------------------
// Raw capture of the UDP traffic of one DDS domain on lo (AF_PACKET: needs CAP_NET_RAW, root).
class LoopbackCapture {
 public:
  explicit LoopbackCapture(int domain_id)
      : port_lo_(7400 + 250 * domain_id), port_hi_(port_lo_ + 249) {
    fd_ = socket(AF_PACKET, SOCK_DGRAM, htons(ETH_P_ALL));
    if (fd_ < 0) {
      throw std::runtime_error(std::string("raw socket: ") + std::strerror(errno) +
                               " (the capture test needs CAP_NET_RAW: run it as root)");
    }
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (addr.sll_ifindex == 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      throw std::runtime_error(std::string("bind to lo: ") + std::strerror(errno));
    }
  }
  ~LoopbackCapture() { close(fd_); }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;

  // Collects the UDP payloads to this domain's ports for `d`.
  void collect(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    std::vector<unsigned char> buf(70000);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
      if (n < static_cast<ssize_t>(sizeof(iphdr) + sizeof(udphdr))) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data());
      if (ip->version != 4 || ip->protocol != IPPROTO_UDP) continue;
      const std::size_t ihl = ip->ihl * 4u;
      if (static_cast<std::size_t>(n) < ihl + sizeof(udphdr)) continue;
      const auto* udp = reinterpret_cast<const udphdr*>(buf.data() + ihl);
      const int port = ntohs(udp->dest);
      if (port < port_lo_ || port > port_hi_) continue;
      payload_.insert(payload_.end(), buf.begin() + static_cast<long>(ihl + sizeof(udphdr)),
                      buf.begin() + n);
      ++packets_;
    }
  }
  bool contains(const std::vector<unsigned char>& pattern) const {
    return std::search(payload_.begin(), payload_.end(), pattern.begin(), pattern.end()) !=
           payload_.end();
  }
  std::size_t packets() const { return packets_; }
  std::size_t bytes() const { return payload_.size(); }

 private:
  int fd_ = -1;
  int port_lo_, port_hi_;
  std::vector<unsigned char> payload_;
  std::size_t packets_ = 0;
};

// motor_thrust_N[4] = 0.075 and motor_u[4] = 0.5 of every test Telemetry sample, as serialised
// (little-endian doubles, contiguous).
std::vector<unsigned char> telemetry_value_bytes() {
  std::vector<unsigned char> out;
  for (double v : {0.075, 0.075, 0.075, 0.075, 0.5, 0.5, 0.5, 0.5}) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    out.insert(out.end(), b, b + 8);
  }
  return out;
}

struct CaptureResult {
  bool values_seen;
  std::size_t packets, bytes;
  std::string received;  // the subscriber's summary
};

CaptureResult capture_telemetry(const dds::BusConfig& bus, bool secure) {
  LoopbackCapture capture(bus.domain_id);
  const auto sec_pub = secure ? sec_args(cred("main"), "controller") : std::vector<std::string>{};
  const auto sec_sub = secure ? sec_args(cred("main"), "observer") : std::vector<std::string>{};
  Child sub(cat(cat({kTelemetry, "stats", "--duration", "3", "--interval", "0", "--timeout", "6"},
                    bus_args(bus)),
                sec_sub),
            temp_path("capsub.out"), temp_path("capsub.err"));
  Child pub(cat(cat({kPublisher, "--rate", "200", "--duration", "3", "--wait-readers", "1"},
                    bus_args(bus)),
                sec_pub),
            temp_path("cappub.out"), temp_path("cappub.err"));
  capture.collect(4500ms);
  EXPECT_EQ(pub.wait(20s), 0) << read_file(temp_path("cappub.err"));
  EXPECT_EQ(sub.wait(20s), 0) << read_file(temp_path("capsub.err"));
  return {capture.contains(telemetry_value_bytes()), capture.packets(), capture.bytes(),
          read_file(temp_path("capsub.out"))};
}

TEST(Security, APlainCaptureSeesTheTelemetryValuesOnlyWithSecurityOff) {
  const CaptureResult off = capture_telemetry(test_bus("capoff"), false);
  const CaptureResult on = capture_telemetry(test_bus("capon"), true);
  // Both runs delivered telemetry (the subscriber counted it) and the capture saw the traffic.
  EXPECT_NE(off.received.find("summary topic=Telemetry"), std::string::npos) << off.received;
  EXPECT_NE(on.received.find("summary topic=Telemetry"), std::string::npos) << on.received;
  EXPECT_GT(off.packets, 100u);
  EXPECT_GT(on.packets, 100u);
  EXPECT_TRUE(off.values_seen) << "security off: the values should be readable on the wire ("
                               << off.bytes << " bytes captured)";
  EXPECT_FALSE(on.values_seen) << "security on: telemetry values readable on the wire";
}

}  // namespace
}  // namespace adrc::test
