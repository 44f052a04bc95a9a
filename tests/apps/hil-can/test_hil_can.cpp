// hil-can as users run it: a candump log in, JSON out. The expected JSON is written by hand from
// the meaning of each frame (the reference frames of docs/protocol.md and
// /work/shared/reference/dronecan.md, and literal bench frames), not from the decoder. The
// default candump format is produced from the log by can-utils' own log2long.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "can/bench_frames.hpp"
#include "can/candump_parse.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "golden_frames.hpp"

namespace dc = adrc::can::dronecan;
namespace bench = adrc::can::bench;
using Json = nlohmann::json;

namespace {

struct ProcessResult {
  int status = -1;
  std::string out;
  std::string err;
};

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "hil_can_" + std::to_string(::getpid()) + "_" + name;
}

// Runs a shell command; stdout and stderr captured separately.
ProcessResult run(const std::string& cmd) {
  const std::string out = temp_path("out"), err = temp_path("err");
  const int rc = std::system(("(" + cmd + ") >" + out + " 2>" + err).c_str());
  ProcessResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

std::string hil_can() {
  return HIL_CAN_EXE;
}

// GetSet request 127 -> 42, priority 24, transfer ID 0: ESC_INDEX = 2 (19 bytes, three frames),
// as candump log lines after the first one's "ID#".
std::string getset_frames() {
  dc::GetSet::Request q;
  q.value = dc::param::Value::integer(2);
  q.name.assign("ESC_INDEX");
  dc::Payload p;
  const std::size_t n = *dc::encode(q, p);
  dc::TxFrames tx;
  dc::encode_transfer({dc::GetSet::kDataTypeId, dc::GetSet::kSignature, 24,
                       dc::TransferKind::service_request, 127, 42, 0},
                      {p.data(), n}, tx);
  std::string out;
  for (std::size_t i = 0; i < tx.count; ++i) {
    if (i > 0) out += "(2.000000) vcan0 180BAAFF#";
    for (std::size_t k = 0; k < tx.frames[i].len; ++k) {
      char b[3];
      std::snprintf(b, sizeof b, "%02X", tx.frames[i].data[k]);
      out += b;
    }
    out += "\n";
  }
  return out;
}

std::vector<Json> json_lines(const std::string& text) {
  std::vector<Json> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    try {
      v.push_back(Json::parse(line));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not JSON: " << line;
    }
  }
  return v;
}

// Same keys; strings, integers and booleans equal; numbers within tol.
void expect_json_near(const Json& got, const Json& want, double tol, const std::string& where) {
  if (want.is_number() && !want.is_number_float()) {  // integers: exact, signed or not
    ASSERT_TRUE(got.is_number_integer()) << where << ": " << got << " vs " << want;
    EXPECT_EQ(got.get<std::int64_t>(), want.get<std::int64_t>()) << where;
    return;
  }
  ASSERT_EQ(got.type(), want.type()) << where << ": " << got << " vs " << want;
  if (want.is_object()) {
    for (const auto& [k, v] : want.items()) {
      ASSERT_TRUE(got.contains(k)) << where << ": missing " << k << " in " << got;
      expect_json_near(got[k], v, tol, where + "." + k);
    }
    for (const auto& [k, v] : got.items()) {
      EXPECT_TRUE(want.contains(k)) << where << ": unexpected field " << k << " = " << v;
    }
  } else if (want.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << where;
    for (std::size_t i = 0; i < want.size(); ++i) {
      expect_json_near(got[i], want[i], tol, where + "[" + std::to_string(i) + "]");
    }
  } else if (want.is_number_float()) {
    EXPECT_NEAR(got.get<double>(), want.get<double>(), tol) << where;
  } else {
    EXPECT_EQ(got, want) << where;
  }
}

// The ID#DATA part of a frame in candump log format.
std::string frame_text(const adrc::can::Frame& f) {
  adrc::can::LoggedFrame lf;
  lf.frame = f;
  lf.iface = {'x'};
  char buf[192];
  const std::string line(buf, adrc::can::format_candump_log(lf, buf, sizeof buf));
  return line.substr(line.rfind(' ') + 1);
}

class HilCanDecode : public ::testing::Test {
 protected:
  void SetUp() override {
    std::uint64_t t = 1'700'000'000'000'000ULL;
    auto add = [&](const std::string& frame_text, Json expected) {
      t += 1000;
      lines_.push_back("(" + std::to_string(t / 1'000'000) + "." +
                       std::string(6 - std::to_string(t % 1'000'000).size(), '0') +
                       std::to_string(t % 1'000'000) + ") vcan0 " + frame_text);
      if (!expected.is_null()) {
        expected["rx_timestamp_us"] = t;
        expected["iface"] = "vcan0";
        expected_.push_back(expected);
      }
    };
    auto dronecan = [](const char* type, int prio, int tid) {
      return Json{{"type", type}, {"source_node", 10}, {"priority", prio}, {"transfer_id", tid}};
    };
    // The five reference frames.
    Json j = dronecan("uavcan.protocol.NodeStatus", 24, 0);
    j.update({{"uptime_sec", 1},
              {"health", 0},
              {"mode", 0},
              {"sub_mode", 0},
              {"vendor_specific_status_code", 0}});
    add("1801550A#01000000000000C0", j);
    j = dronecan("uavcan.equipment.esc.RawCommand", 8, 0);
    j["cmd"] = {0, 1229};
    add("0804060A#00033440C0", j);
    j = dronecan("uavcan.equipment.esc.RawCommand", 8, 3);
    j["cmd"] = {8191, 4096, 0, -1};
    add("0804060A#FF7C0100003FFFC3", j);
    j = dronecan("uavcan.equipment.esc.RawCommand", 8, 1);
    j["cmd"] = {-8192};
    add("0804060A#0080C1", j);
    j = dronecan("uavcan.equipment.safety.ArmingStatus", 16, 0);
    j["status"] = 255;
    add("10044C0A#FFC0", j);

    // Two ESC Status transfers (3 frames each) interleaved, then one with a bad CRC.
    dc::TransferIdTable tids;
    dc::TxFrames a, b, c;
    const auto s0 = adrc::test::sample_esc_status(0), s1 = adrc::test::sample_esc_status(1);
    ASSERT_EQ(dc::encode_message(s0, 16, 20, tids, a), dc::TxStatus::ok);
    ASSERT_EQ(dc::encode_message(s1, 16, 21, tids, b), dc::TxStatus::ok);
    ASSERT_EQ(dc::encode_message(s1, 16, 21, tids, c), dc::TxStatus::ok);
    c.frames[1].data[2] ^= 0x10;
    auto status_json = [&](int node, int index) {
      Json e{{"type", "uavcan.equipment.esc.Status"},
             {"source_node", node},
             {"priority", 16},
             {"transfer_id", 0},
             {"error_count", 123456},
             {"voltage", 16.5},
             {"current", 3.25},
             {"temperature", 310.0},
             {"rpm", -4200},
             {"power_rating_pct", 42},
             {"esc_index", index}};
      return e;
    };
    add(frame_text(a.frames[0]), nullptr);
    add(frame_text(b.frames[0]), nullptr);
    add(frame_text(a.frames[1]), nullptr);
    add(frame_text(b.frames[1]), nullptr);
    add(frame_text(b.frames[2]), status_json(21, 1));
    add(frame_text(a.frames[2]), status_json(20, 0));
    for (std::size_t k = 0; k < c.count; ++k) add(frame_text(c.frames[k]), nullptr);

    // Bench frames, bytes written by hand (little-endian int16 fields, counter, flags).
    add("080#E803FEFF204EC801", Json{{"type", "bench.ImuRate"},
                                     {"rate_x", 1.0},
                                     {"rate_y", -0.002},
                                     {"rate_z", 20.0},
                                     {"sample_counter", 200},
                                     {"valid", true},
                                     {"clipped", false}});
    add("081#000000000000C801", Json{{"type", "bench.ImuAttitude"},
                                     {"q_small_0", 0.0},
                                     {"q_small_1", 0.0},
                                     {"q_small_2", 0.0},
                                     {"sample_counter", 200},
                                     {"valid", true},
                                     {"q_largest_index", 0},
                                     {"q_WB", {1.0, 0.0, 0.0, 0.0}}});
    const double h = std::sqrt(0.5);  // 90 deg about z: q0 = q3 = 1/sqrt 2, q3 sent as 32767
    add("081#00000000FF7F0501", Json{{"type", "bench.ImuAttitude"},
                                     {"q_small_0", 0.0},
                                     {"q_small_1", 0.0},
                                     {"q_small_2", h},
                                     {"sample_counter", 5},
                                     {"valid", true},
                                     {"q_largest_index", 0},
                                     {"q_WB", {h, 0.0, 0.0, h}}});
    add("0C0#E8030CFE80250701", Json{{"type", "bench.TorqueCommand"},
                                     {"torque_x", 0.001},
                                     {"torque_y", -0.0005},
                                     {"torque_z", 0.0096},
                                     {"imu_counter", 7},
                                     {"armed", true},
                                     {"clipped", false}});
    adrc::can::Frame fd;
    ASSERT_EQ(
        bench::encode(bench::ImuFd{42, 123456, {0.5, -0.25, 2.0}, {1, 0, 0, 0}, true, false}, fd),
        bench::BenchStatus::ok);
    add(frame_text(fd), Json{{"type", "bench.ImuFd"},
                             {"sample_counter", 42},
                             {"timestamp_us", 123456},
                             {"rate_x", 0.5},
                             {"rate_y", -0.25},
                             {"rate_z", 2.0},
                             {"q0", 1.0},
                             {"q1", 0.0},
                             {"q2", 0.0},
                             {"q3", 0.0},
                             {"valid", true},
                             {"clipped", false}});
    // Lines that print nothing: unknown bench ID, an error frame, a malformed line, a comment.
    add("7FF#00", nullptr);
    add("20000004#0004000000000000", nullptr);
    lines_.push_back("this is not candump output");
    lines_.push_back("# a comment");

    log_path_ = temp_path("log.txt");
    std::ofstream(log_path_) << join(lines_);
  }
  void TearDown() override { std::remove(log_path_.c_str()); }

  static std::string join(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }

  std::vector<std::string> lines_;
  std::vector<Json> expected_;
  std::string log_path_;
};

}  // namespace

TEST_F(HilCanDecode, LogFormatGivesTheExpectedJsonAndReportsWhatItSkipped) {
  const ProcessResult r = run(hil_can() + " decode --json " + log_path_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Json> got = json_lines(r.out);
  ASSERT_EQ(got.size(), expected_.size()) << r.out;
  for (std::size_t i = 0; i < got.size(); ++i) {
    expect_json_near(got[i], expected_[i], 1e-9, "line " + std::to_string(i));
  }
  EXPECT_NE(r.err.find("1 malformed lines"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 error frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 frames of unknown types"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad_crc: 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("this is not candump output"), std::string::npos) << r.err;
  // --strict turns what was skipped into a failure; stdin works as a file does.
  EXPECT_EQ(run(hil_can() + " decode --json --strict " + log_path_).status, 1);
  const ProcessResult piped = run("cat " + log_path_ + " | " + hil_can() + " decode --json -q");
  EXPECT_EQ(piped.status, 0);
  EXPECT_EQ(piped.out, r.out);
  EXPECT_TRUE(piped.err.find("hil-can decode:") == std::string::npos ||
              piped.err.find("line") != std::string::npos);  // only the malformed-line warning
}

TEST_F(HilCanDecode, DefaultCandumpFormatFromLog2longDecodesIdentically) {
  const std::string long_path = temp_path("long.txt");
  // log2long stops at the first line it cannot parse: give it the frame lines only.
  const ProcessResult conv = run("grep '^(' " + log_path_ + " | log2long > " + long_path +
                                 " && echo junk >> " + long_path);
  ASSERT_EQ(conv.status, 0) << "log2long (can-utils) is needed: " << conv.err;
  const std::string long_text = read_file(long_path);
  ASSERT_NE(long_text.find("[48]"), std::string::npos) << long_text;  // the FD frame
  ASSERT_NE(long_text.find("  [8]  "), std::string::npos) << long_text;
  const ProcessResult a = run(hil_can() + " decode --json " + log_path_);
  const ProcessResult b = run(hil_can() + " decode --json " + long_path);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(json_lines(b.out).size(), expected_.size());
  EXPECT_EQ(b.out, a.out);
  // Without timestamps (plain `candump vcan0`), the same messages without rx_timestamp_us.
  const std::string bare_path = temp_path("bare.txt");
  ASSERT_EQ(run("sed -e 's/^([^)]*)//' " + long_path + " > " + bare_path).status, 0);
  const ProcessResult c = run(hil_can() + " decode --json " + bare_path);
  const std::vector<Json> bare = json_lines(c.out);
  ASSERT_EQ(bare.size(), expected_.size());
  for (std::size_t i = 0; i < bare.size(); ++i) {
    Json want = expected_[i];
    want.erase("rx_timestamp_us");
    expect_json_near(bare[i], want, 1e-9, "bare line " + std::to_string(i));
  }
  std::remove(long_path.c_str());
  std::remove(bare_path.c_str());
}

TEST_F(HilCanDecode, TextOutputNamesEachTransferAndItsFields) {
  const ProcessResult r = run(hil_can() + " decode " + log_path_);
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("vcan0 uavcan.equipment.esc.RawCommand source_node=10 priority=8 "
                       "transfer_id=3 cmd=[8191,4096,0,-1]"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(1700000000.001000) vcan0 uavcan.protocol.NodeStatus"), std::string::npos);
  EXPECT_NE(r.out.find("bench.TorqueCommand torque_x=0.001"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), static_cast<long>(expected_.size()));
}

TEST(HilCanDecodeNodeTypes, TheSpecificationsAllocationExchangeAndServicesDecode) {
  // The allocation exchange printed in the DroneCAN specification (section 6), then a GetSet
  // request from 127 to 42 (ESC_INDEX = 2, three frames) and RestartNode's response.
  const std::string log = temp_path("alloc.log");
  std::ofstream(log) << "(1.117000) vcan0 1EEE8100#0144C08B635E05C0\n"
                        "(1.117000) vcan0 1E000101#0044C08B635E05C0\n"
                        "(1.406000) vcan0 1EEBE500#00F4BC1096DF11C1\n"
                        "(1.406000) vcan0 1E000101#05B00044C08B6381\n"
                        "(1.406000) vcan0 1E000101#5E05F4BC1096DF21\n"
                        "(1.406000) vcan0 1E000101#1141\n"
                        "(1.485000) vcan0 1E41E100#00A8BA5447C2\n"
                        "(1.485000) vcan0 1E000101#29BAFA44C08B6382\n"
                        "(1.485000) vcan0 1E000101#5E05F4BC1096DF22\n"
                        "(1.485000) vcan0 1E000101#11A8BA544742\n"
                        "(2.000000) vcan0 180BAAFF#" + getset_frames() +
                        "(2.100000) vcan0 18057FAA#80C5\n";
  const ProcessResult r = run(hil_can() + " decode --json --strict " + log);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Json> got = json_lines(r.out);
  ASSERT_EQ(got.size(), 8u) << r.out;
  EXPECT_EQ(got[0]["type"], "uavcan.protocol.dynamic_node_id.Allocation");
  EXPECT_EQ(got[0]["anonymous"], true);
  EXPECT_EQ(got[0]["first_part_of_unique_id"], true);
  EXPECT_EQ(got[0]["unique_id"], "44c08b635e05");
  EXPECT_EQ(got[1]["source_node"], 1);
  EXPECT_FALSE(got[1].contains("anonymous"));
  EXPECT_EQ(got[3]["unique_id"], "44c08b635e05f4bc1096df11");
  EXPECT_EQ(got[5]["node_id"], 125);
  EXPECT_EQ(got[5]["unique_id"], "44c08b635e05f4bc1096df11a8ba5447");
  EXPECT_EQ(got[6]["type"], "uavcan.protocol.param.GetSet");
  EXPECT_EQ(got[6]["kind"], "request");
  EXPECT_EQ(got[6]["destination_node"], 42);
  EXPECT_EQ(got[6]["name"], "ESC_INDEX");
  EXPECT_EQ(got[6]["value"], 2);
  EXPECT_EQ(got[6]["value_type"], "integer");
  EXPECT_EQ(got[7]["type"], "uavcan.protocol.RestartNode");
  EXPECT_EQ(got[7]["kind"], "response");
  EXPECT_EQ(got[7]["ok"], true);
  std::remove(log.c_str());
}

TEST(HilCanUsage, HelpAndBadUsage) {
  EXPECT_EQ(run(hil_can() + " --help").status, 0);
  const ProcessResult dh = run(hil_can() + " decode --help");
  EXPECT_EQ(dh.status, 0);
  EXPECT_NE(dh.out.find("--json"), std::string::npos);
  EXPECT_EQ(run(hil_can() + " busload --help").status, 0);
  EXPECT_NE(run(hil_can()).status, 0);  // no subcommand
  EXPECT_NE(run(hil_can() + " frobnicate").status, 0);
  EXPECT_NE(run(hil_can() + " decode --bogus").status, 0);
  EXPECT_NE(run(hil_can() + " decode --timeout-ms 0 -").status, 0);
  const ProcessResult missing = run(hil_can() + " decode /nonexistent/candump.log");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("cannot open '/nonexistent/candump.log'"), std::string::npos)
      << missing.err;
  EXPECT_NE(run(hil_can() + " busload --escs 0").status, 0);
  EXPECT_NE(run(hil_can() + " busload --actuation warp").status, 0);
  EXPECT_NE(run(hil_can() + " busload --bitrate 0").status, 0);
}

TEST(HilCanUsage, DronecanCommandsHaveHelpAndExit2OnBadUsage) {
  for (const char* cmd : {"dna", "nodes", "param", "restart", "esc-test"}) {
    const ProcessResult h = run(hil_can() + " " + cmd + " --help");
    EXPECT_EQ(h.status, 0) << cmd;
    EXPECT_NE(h.out.find("--node-id"), std::string::npos) << cmd << ": " << h.out;
    EXPECT_EQ(run(hil_can() + " " + cmd).status, 2) << cmd << " without IFACE";
  }
  EXPECT_EQ(run(hil_can() + " param vcan0").status, 2);             // NODE is required
  EXPECT_EQ(run(hil_can() + " param vcan0 0").status, 2);           // node 0 is not a node
  EXPECT_EQ(run(hil_can() + " param vcan0 128").status, 2);
  EXPECT_EQ(run(hil_can() + " restart vcan0 200").status, 2);
  EXPECT_EQ(run(hil_can() + " nodes vcan0 --node-id 0").status, 2);
  EXPECT_EQ(run(hil_can() + " dna vcan0 --attempts 9").status, 2);
  EXPECT_EQ(run(hil_can() + " esc-test vcan0 20 0.1 1").status, 2);  // index 0..19
  EXPECT_EQ(run(hil_can() + " esc-test vcan0 0 1.5 1").status, 2);   // throttle -1..1
  EXPECT_EQ(run(hil_can() + " esc-test vcan0 0 0.1").status, 2);     // SECONDS is required
  EXPECT_EQ(run(hil_can() + " esc-test vcan0 0 0.1 0").status, 2);
  const ProcessResult both = run(hil_can() + " param nosuch0 5 --save --erase");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("--save and --erase"), std::string::npos) << both.err;
}

TEST(HilCanUsage, DronecanCommandsOnAMissingInterfaceAreClearErrors) {
  // Exit 1 with what to do: no SocketCAN in this kernel, or no such interface where there is.
  for (const std::string cmd : {"dna nosuch0", "nodes nosuch0", "param nosuch0 5",
                                "restart nosuch0 5", "esc-test nosuch0 0 0.1 1"}) {
    const ProcessResult r = run(hil_can() + " " + cmd);
    EXPECT_EQ(r.status, 1) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("nosuch0"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << cmd << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << cmd << ": " << r.out;
  }
  // A corrupt allocation table stops the server before it joins the bus.
  const std::string table = temp_path("corrupt.table");
  std::ofstream(table) << "adrc-hil-dna-table 1\n125 zz allocated\nend 1\n";
  const ProcessResult r = run(hil_can() + " dna nosuch0 --table " + table);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(table + ":2: unique ID 'zz' is not 32 hex digits"), std::string::npos) << r.err;
  std::remove(table.c_str());
}

TEST(HilCanStatus, NonCanAndMissingInterfacesAreClearErrors) {
  const ProcessResult lo = run(hil_can() + " status lo");
  EXPECT_EQ(lo.status, 2);
  EXPECT_NE(lo.err.find("lo is not a CAN interface"), std::string::npos) << lo.err;
  EXPECT_TRUE(lo.out.empty()) << lo.out;
  const ProcessResult missing = run(hil_can() + " status nosuch0");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("No interface 'nosuch0' exists"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("scripts/vcan-sandbox"), std::string::npos) << missing.err;
  EXPECT_NE(run(hil_can() + " status").status, 0);                        // IFACE is required
  EXPECT_NE(run(hil_can() + " status vcan0 --restart-ms -5").status, 0);  // out of range
}

TEST(HilCanDecodeRobustness, BinaryGarbageIsCountedNeverACrash) {
  const std::string path = temp_path("garbage.bin");
  {
    std::ofstream f(path, std::ios::binary);
    std::uint32_t x = 12345;
    for (int i = 0; i < 20000; ++i) {
      x = x * 1664525u + 1013904223u;
      f.put(static_cast<char>(x >> 24));
    }
  }
  const ProcessResult r = run(hil_can() + " decode --json " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("malformed lines"), std::string::npos);
  std::remove(path.c_str());
}

TEST(HilCanBusload, BenchDefaultsAtOneMegabitAndTheWarningAtHalfOfIt) {
  const ProcessResult r = run(hil_can() + " busload");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("51.8 %"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("WARNING"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;
  const ProcessResult slow = run(hil_can() + " busload --bitrate 500000");
  EXPECT_EQ(slow.status, 0);
  EXPECT_NE(slow.out.find("WARNING"), std::string::npos);
  EXPECT_NE(slow.err.find("warning: estimated bus load 104 %"), std::string::npos) << slow.err;
  const ProcessResult j =
      run(hil_can() + " busload --json --actuation torque --fd --data-bitrate 4000000");
  ASSERT_EQ(j.status, 0);
  const Json e = Json::parse(j.out);
  EXPECT_LT(e["load"].get<double>(), 0.35);
  EXPECT_FALSE(e["warning"].get<bool>());
  EXPECT_EQ(e["frames"][0]["name"], "bench.ImuFd");
  EXPECT_EQ(e["frames"][0]["len"], 48);
}
