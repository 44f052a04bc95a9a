// DDS Security with the real bench on a vcan bus (labels vcan, dds, process; run through
// scripts/vcan-sandbox): hil-run --dds-security starts hil-plant and hil-controller with the
// roles plant and controller. Given the loop closed and both publishing over DDS with security,
//   - an observer (this process, with the observer's credentials) reads Telemetry, PlantTruth and
//     BenchStatus;
//   - hil-reference without credentials finds no subscriber, hil-reference as observer is refused
//     at start; neither is counted by the controller;
//   - hil-reference as operator sends a 10 degree roll target: BenchStatus counts it accepted and
//     the telemetry shows q_WD at 10 degrees; stopped with SIGINT, hil-run stops both and the
//     controller's summary says 1 accepted, 0 rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "vcan_env.hpp"

namespace adrc::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

double roll_of(const double* q) {
  return std::atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

template <class T>
std::vector<T> take_all(dds::Reader<T>& reader) {
  std::vector<T> out;
  dds::SampleBuffer<T, 64> buf;
  for (;;) {
    const dds::TakeResult r = reader.take(buf);
    if (r.count == 0) return out;
    for (std::size_t i = 0; i < r.count; ++i)
      if (buf.valid(i)) out.push_back(buf[i]);
  }
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

class SecureHil : public VcanTest {};

TEST_F(SecureHil, TheControllerTakesTheOperatorsReferenceAndNoOneElses) {
  const std::string creds = std::string(ADRC_TEST_SECURITY_DIR) + "/main";
  const dds::BusConfig bus = test_bus("sechil");
  const std::vector<std::string> bus_args = {"--domain", std::to_string(bus.domain_id),
                                             "--topic-prefix", bus.topic_prefix};
  const std::string out = temp_path("sechil");
  fs::remove_all(out);
  std::vector<std::string> run_argv = {HIL_RUN_EXE,
                                       ADRC_SOURCE_DIR "/scenarios/paper.yaml",
                                       "--can",
                                       iface_,
                                       "--out",
                                       out,
                                       "--actuation",
                                       "torque",
                                       "--dds-security",
                                       creds,
                                       "--telemetry-decimation",
                                       "5",
                                       "--set",
                                       "rates.control_rate_hz=250",
                                       "--set",
                                       "rates.imu_rate_hz=250",
                                       "--set",
                                       "duration_s=900"};
  run_argv.insert(run_argv.end(), bus_args.begin(), bus_args.end());
  Child run_child(run_argv, out + ".out", out + ".err");

  dds::BusConfig secure = bus;
  secure.security = dds::Security{creds, "observer"};
  dds::Bus observer(secure);
  auto telemetry = observer.reader<dds::Telemetry>();
  auto truth = observer.reader<dds::PlantTruth>();
  auto status = observer.reader<dds::BenchStatus>();
  std::size_t armed = 0, truths = 0;
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& t : take_all(telemetry)) armed += t.armed ? 1 : 0;
        truths += take_all(truth).size();
        return armed >= 50 && truths >= 50;
      },
      120s))
      << "armed telemetry " << armed << ", truth " << truths << "\n"
      << read_file(out + ".err");

  const auto reference = [&](const std::vector<std::string>& sec,
                             const std::vector<std::string>& a) {
    std::vector<std::string> argv = {HIL_REFERENCE_EXE};
    argv.insert(argv.end(), bus_args.begin(), bus_args.end());
    argv.insert(argv.end(), sec.begin(), sec.end());
    argv.insert(argv.end(), a.begin(), a.end());
    return run(argv, 180s);  // a loaded guest makes the handshakes slow
  };
  // Without credentials: the controller's reader is not even discovered.
  const RunResult plain = reference({}, {"--wait", "4", "attitude", "--rpy-deg", "20", "0", "0"});
  EXPECT_EQ(plain.exit_code, 1) << plain.err;
  EXPECT_NE(plain.err.find("no subscriber"), std::string::npos) << plain.err;
  // As observer: refused at start.
  const RunResult obs = reference({"--dds-security", creds, "--dds-role", "observer"},
                                  {"attitude", "--rpy-deg", "20", "0", "0"});
  EXPECT_EQ(obs.exit_code, 2) << obs.err;
  EXPECT_NE(obs.err.find("role observer may not publish"), std::string::npos) << obs.err;
  // As operator (the default role of hil-reference): taken.
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult op = reference({"--dds-security", creds},
                                 {"--wait", "150", "attitude", "--rpy-deg", "10", "0", "0"});
  ASSERT_EQ(op.exit_code, 0) << op.err << read_file(out + ".err");
  std::cerr << "operator's reference delivered after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  std::uint32_t accepted = 0;
  std::size_t statuses = 0;
  EXPECT_TRUE(wait_until(
      [&] {
        for (const auto& s : take_all(status)) {
          ++statuses;
          if (s.node == adrc_msg_NODE_CONTROLLER) accepted = s.references_accepted;
        }
        return accepted == 1;
      },
      30s))
      << statuses << " BenchStatus samples, controller's references_accepted " << accepted;
  std::size_t samples = 0;
  double roll_deg = -1.0;
  EXPECT_TRUE(wait_until(
      [&] {
        for (const auto& s : take_all(telemetry)) {
          ++samples;
          roll_deg = roll_of(s.q_WD) / kDeg;
        }
        return std::abs(roll_deg - 10.0) < 0.05;
      },
      30s))
      << samples << " Telemetry samples, last q_WD roll " << roll_deg << " deg";
  // The run lasts until stopped (its 900 s are only a bound): SIGINT, and both write summaries.
  run_child.kill(SIGINT);
  EXPECT_EQ(run_child.wait(60s), 130) << read_file(out + ".err");
  std::ifstream f(out + "/controller-summary.json");
  ASSERT_TRUE(f) << "no controller summary in " << out;
  const nlohmann::json s = nlohmann::json::parse(f);
  EXPECT_EQ(s["dds"]["references"]["accepted"], 1);
  EXPECT_EQ(s["dds"]["references"]["rejected"], 0);
  EXPECT_EQ(s["dds"]["references"]["forwarded"], 1);
}

}  // namespace
}  // namespace adrc::test
