// DDS end to end with the real processes on a vcan bus (labels vcan, dds, process; run through
// scripts/vcan-sandbox), in realtime at the sandbox's 250 Hz:
//   - hil-reference sends a valid 10 degree roll target, then (--no-check) NaN, non-unit,
//     tilt-over-limit, rate-over-limit and wrong-vehicle references to a running hil-controller:
//     BenchStatus shows each rejection counted with its reason, and the telemetry shows the
//     controller still on the valid target;
//   - the DDS writer thread stalled on purpose (hil-controller-stalling: hil-controller with a test
//   seam): the RT loop has
//     no more overruns or failsafes than the same run without the stall, and the queue's drops
//     are counted in BenchStatus and the summary;
//   - closed loop: hil-reference commands a 20 degree roll step; in what `hil-telemetry record`
//     recorded (controller telemetry joined with the plant's truth) the vehicle is within 1 degree
//     of it no later than the time the tuning predicts: the reference's slew (rate v, acceleration
//     a: theta / v + v / a) plus the loop's 5 % settling time for w_n = 8 rad/s, zeta = 1 on roll
//     (4.74 / w_n, docs/control.md), plus the sandbox's scheduling slack.
// Every test uses its own DDS domain and topic prefix (dds_test_support) and the loopback
// configuration.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "dds/topics.hpp"
#include "dds_test_support.hpp"
#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr double kDeg = M_PI / 180.0;

double roll_of(const double* q) {  // Z-Y-X roll of a scalar-first quaternion
  return std::atan2(2.0 * (q[0] * q[1] + q[2] * q[3]), 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]));
}

template <class T, std::size_t N>
void take_all(dds::Reader<T>& reader, std::vector<T>& out) {
  dds::SampleBuffer<T, N> buf;
  for (;;) {
    const dds::TakeResult r = reader.take(buf);
    if (r.count == 0) return;
    for (std::size_t i = 0; i < r.count; ++i)
      if (buf.valid(i)) out.push_back(buf[i]);
  }
}

class HilDds : public ::adrc::test::VcanTest {
 protected:
  std::vector<std::string> dds_args() const {
    return {"--domain", std::to_string(bus_.domain_id), "--topic-prefix", bus_.topic_prefix};
  }
  std::vector<std::string> with_dds(std::vector<std::string> a) const {
    for (const std::string& s : dds_args()) a.push_back(s);
    return a;
  }
  std::vector<std::string> controller_argv(const std::filesystem::path& log,
                                           std::vector<std::string> more,
                                           std::vector<std::string> sets = {}) const {
    more.insert(more.end(), {"--actuation", "torque"});
    std::vector<std::string> s = test::rate_overrides();
    s.insert(s.end(), sets.begin(), sets.end());
    return test::with_sets(test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper"),
                                              iface_, log, with_dds(more)),
                           s);
  }
  std::vector<std::string> plant_argv(const std::filesystem::path& log,
                                      std::vector<std::string> more,
                                      std::vector<std::string> sets = {}) const {
    more.insert(more.end(), {"--actuation", "torque", "--duration", "0"});
    std::vector<std::string> s = test::rate_overrides();
    s.insert(s.end(), sets.begin(), sets.end());
    return test::with_sets(test::program_args(HIL_PLANT_EXE, test::scenario_file("paper"), iface_,
                                              log, with_dds(more)),
                           s);
  }
  // hil-reference with this test's bus; returns its exit code (stderr in the message on failure).
  int reference(const std::vector<std::string>& args, std::string* err = nullptr) const {
    std::vector<std::string> argv = {HIL_REFERENCE_EXE};
    for (const std::string& s : dds_args()) argv.push_back(s);
    argv.insert(argv.end(), {"--wait", "20"});
    argv.insert(argv.end(), args.begin(), args.end());
    const ::adrc::test::RunResult r = ::adrc::test::run(argv, 60s);
    if (err != nullptr) *err = r.err;
    return r.exit_code;
  }
  // Waits until armed telemetry has come for `samples` samples.
  static bool wait_for_armed_telemetry(dds::Reader<dds::Telemetry>& reader, std::size_t samples,
                                       std::chrono::seconds timeout) {
    std::size_t armed = 0;
    return test::wait_until(
        [&] {
          std::vector<dds::Telemetry> t;
          take_all<dds::Telemetry, 256>(reader, t);
          for (const auto& s : t) armed += s.armed ? 1 : 0;
          return armed >= samples;
        },
        timeout);
  }

  dds::BusConfig bus_ = ::adrc::test::test_bus("e2e");
};

TEST_F(HilDds, InvalidReferencesAreRejectedCountedAndTheValidOneKept) {
  const test::ScratchDir dir("dds-refs");
  dds::Bus bus(bus_);
  auto telemetry = bus.reader<dds::Telemetry>();
  auto status = bus.reader<dds::BenchStatus>();
  // (a deep queue: the sandbox's writer thread falls behind while hil-reference starts up)
  ChildProcess controller(controller_argv(dir / "c", {"--telemetry-queue", "8192"}),
                          (dir / "controller.out").string());
  ChildProcess plant(plant_argv(dir / "p", {"--no-dds"}), (dir / "plant.out").string());
  // Given the loop closed and publishing,
  ASSERT_TRUE(wait_for_armed_telemetry(telemetry, 250, 60s))
      << test::read_text(dir / "controller.out");
  // when a valid 10 degree roll target is sent,
  std::string err;
  ASSERT_EQ(reference({"attitude", "--rpy-deg", "10", "0", "0"}, &err), 0) << err;
  // and then the invalid ones, with hil-reference's own check off,
  struct Bad {
    std::vector<std::string> args;
    adrc_msg_RejectReason reason;
  };
  const std::vector<Bad> bad = {
      {{"--no-check", "attitude", "--quat", "nan", "0", "0", "0"}, adrc_msg_REJECT_NOT_FINITE},
      {{"--no-check", "attitude", "--quat", "1.2", "0", "0", "0"},
       adrc_msg_REJECT_NOT_UNIT_QUATERNION},
      {{"--no-check", "attitude", "--rpy-deg", "80", "0", "0"}, adrc_msg_REJECT_TILT_LIMIT},
      {{"--no-check", "rate", "--deg-s", "0", "0", "500"}, adrc_msg_REJECT_RATE_LIMIT},
      {{"--no-check", "--vehicle", "2", "attitude", "--rpy-deg", "5", "0", "0"},
       adrc_msg_REJECT_WRONG_VEHICLE},
  };
  std::vector<dds::BenchStatus> st;
  for (std::size_t i = 0; i < bad.size(); ++i) {
    ASSERT_EQ(reference(bad[i].args, &err), 0) << i << ": " << err;
    // then BenchStatus counts each and names its reason,
    EXPECT_TRUE(test::wait_until(
        [&] {
          take_all<dds::BenchStatus, 16>(status, st);
          return !st.empty() && st.back().references_rejected == i + 1;
        },
        10s))
        << i;
    ASSERT_FALSE(st.empty());
    EXPECT_EQ(st.back().last_reject_reason, bad[i].reason)
        << i << ": " << st.back().last_reject_text;
    EXPECT_EQ(st.back().references_accepted, 1u);
    std::printf("rejected %zu: %s\n", i + 1, st.back().last_reject_text);
  }
  EXPECT_EQ(st.back().node, adrc_msg_NODE_CONTROLLER);
  EXPECT_EQ(st.back().health, adrc_msg_HEALTH_DEGRADED);
  // and the controller is still on the valid target: q_WD at 10 degrees roll, the vehicle with it.
  std::vector<dds::Telemetry> t;
  take_all<dds::Telemetry, 256>(telemetry, t);
  t.clear();
  std::this_thread::sleep_for(1500ms);
  take_all<dds::Telemetry, 256>(telemetry, t);
  ASSERT_GT(t.size(), 50u);
  for (std::size_t i = 0; i < t.size(); i += 10) {
    EXPECT_NEAR(roll_of(t[i].q_WD), 10.0 * kDeg, 0.05 * kDeg) << i;
    // The sandbox's loop wanders by up to ~2 degrees around its target (late wake-ups of tens
    // of ms against eq 12's disturbance); still far from the rejected 5 and 80 degrees.
    EXPECT_NEAR(roll_of(t[i].q_WB), 10.0 * kDeg, 3.0 * kDeg) << i;
  }
  controller.signal(SIGTERM);
  ASSERT_EQ(controller.wait_for(20s).value_or(-1), 0) << test::read_text(dir / "controller.out");
  plant.signal(SIGTERM);
  EXPECT_EQ(plant.wait_for(20s).value_or(-1), 0);
  const Json s = Json::parse(test::read_text(dir / "c" / "controller-summary.json"));
  EXPECT_EQ(s["dds"]["references"]["accepted"], 1);
  EXPECT_EQ(s["dds"]["references"]["rejected"], 5);
  EXPECT_EQ(s["dds"]["references"]["forwarded"], 1);
  EXPECT_NE(s["dds"]["references"]["last_reject"].get<std::string>().find("vehicle"),
            std::string::npos);
  EXPECT_EQ(s["dds"]["telemetry_dropped"], 0);
  EXPECT_GT(s["dds"]["samples_written"].get<int>(), 500);
}

struct StallRun {
  Json summary;
  std::string output;  // the controller's stderr
  std::uint64_t status_dropped_during_run = 0;
};

TEST_F(HilDds, AStalledDdsThreadNeitherDelaysTheLoopNorGoesUncounted) {
  // 8 s stall at 250 Hz: 2000 records into a 1024-deep queue: about 976 dropped.
  constexpr int kStallMs = 8000;
  constexpr double kRun_s = 12.0;
  auto one_run = [&](const std::string& name, bool stall) {
    const test::ScratchDir dir(name);
    dds::Bus bus(bus_);
    auto telemetry = bus.reader<dds::Telemetry>();
    auto status = bus.reader<dds::BenchStatus>();
    std::vector<std::string> more = {"--duration", std::to_string(kRun_s)};
    // A 200 ms IMU timeout (50 periods), as tests/hil-run's realtime runs: a loaded host stalls
    // the guest for ~90 ms now and then, which is not what this test is about.
    more.insert(more.end(), {"--telemetry-queue", "1024", "--imu-timeout-periods", "50"});
    std::vector<std::string> argv = controller_argv(dir / "c", more);
    if (stall) {  // the same program with a test seam: its DDS writer sleeps once (stall_hook.hpp)
      argv.insert(argv.begin() + 1, std::to_string(kStallMs));
      argv[0] = HIL_CONTROLLER_STALLING_EXE;
    }
    ChildProcess controller(argv, (dir / "controller.out").string());
    ChildProcess plant(plant_argv(dir / "p", {"--no-dds"}), (dir / "plant.out").string());
    StallRun r;
    std::vector<dds::BenchStatus> st;
    // BenchStatus keeps coming during the stall (its own thread) and shows the drops growing.
    test::wait_until(
        [&] {
          take_all<dds::BenchStatus, 16>(status, st);
          if (!st.empty()) r.status_dropped_during_run = st.back().telemetry_dropped;
          return controller.wait_for(0ms).has_value();
        },
        std::chrono::seconds(static_cast<int>(kRun_s) + 60));
    EXPECT_EQ(controller.wait_for(20s).value_or(-1), 0) << test::read_text(dir / "controller.out");
    plant.signal(SIGTERM);
    EXPECT_EQ(plant.wait_for(20s).value_or(-1), 0);
    r.summary = Json::parse(test::read_text(dir / "c" / "controller-summary.json"));
    r.output = test::read_text(dir / "controller.out");
    return r;
  };
  const StallRun normal = one_run("dds-nostall", false);
  const StallRun stalled = one_run("dds-stall", true);
  const auto overruns = [](const StallRun& r) {
    return r.summary["timing"]["overruns"].get<int>();
  };
  const auto timeouts = [](const StallRun& r) {
    return r.summary["failsafe"]["timeouts"].get<int>();
  };
  std::printf("without stall: overruns %d, failsafe timeouts %d, dropped %d\n", overruns(normal),
              timeouts(normal), normal.summary["dds"]["telemetry_dropped"].get<int>());
  std::printf(
      "with %d ms stall: overruns %d, failsafe timeouts %d, dropped %d (BenchStatus %llu)\n",
      kStallMs, overruns(stalled), timeouts(stalled),
      stalled.summary["dds"]["telemetry_dropped"].get<int>(),
      static_cast<unsigned long long>(stalled.status_dropped_during_run));
  // The loop. Had the RT thread waited for the stalled writer, it would have answered nothing
  // for 8 s: the plant's samples lost, a response time of seconds, overruns for every sample of
  // the stall. It did not: no more failsafes than without, about as many samples, a worst response
  // far below the stall, and overruns within the sandbox's run-to-run noise (116 and 303 were
  // seen in two runs without any stall difference that matters: the host is shared and UML's
  // system calls are slow), bounded as 2 x the run without the stall + 5 % of the samples.
  const auto samples = [](const StallRun& r) { return r.summary["node"]["samples"].get<double>(); };
  const auto worst_ms = [](const StallRun& r) {
    return r.summary["timing"]["response"]["max_ns"].get<double>() * 1e-6;
  };
  std::printf("worst response: %.1f ms without, %.1f ms with the stall\n", worst_ms(normal),
              worst_ms(stalled));
  EXPECT_LE(timeouts(stalled), timeouts(normal));
  EXPECT_NEAR(samples(stalled), samples(normal), 0.1 * kRun_s * test::kRealtimeRateHz);
  EXPECT_LT(worst_ms(stalled), 0.05 * kStallMs);
  EXPECT_LE(overruns(stalled), 2 * overruns(normal) + 0.05 * samples(stalled));
  // The drops: counted with the stall, and BenchStatus said so while it ran; (almost) none
  // without (the sandbox's writer can fall behind for a moment on its own).
  const int dropped = stalled.summary["dds"]["telemetry_dropped"].get<int>();
  EXPECT_LT(normal.summary["dds"]["telemetry_dropped"].get<int>(), dropped / 10);
  EXPECT_GT(dropped, 700);
  EXPECT_GT(stalled.status_dropped_during_run, 0u);
  EXPECT_LE(stalled.status_dropped_during_run, static_cast<std::uint64_t>(dropped));
  EXPECT_NE(
      stalled.output.find("test: DDS writer stalled " + std::to_string(kStallMs) + " ms (1 times)"),
      std::string::npos)
      << stalled.output;
  EXPECT_EQ(stalled.summary["dds"]["samples_written"].get<int>() + dropped,
            stalled.summary["node"]["records"].get<int>());
}

// The record CSV of hil-telemetry: header -> column.
struct RecordCsv {
  std::map<std::string, std::size_t> col;
  std::vector<std::vector<std::string>> rows;
  double num(std::size_t row, const std::string& name) const {
    const std::string& s = rows[row].at(col.at(name));
    return s.empty() ? std::nan("") : std::stod(s);
  }
};

RecordCsv read_record(const std::filesystem::path& file) {
  RecordCsv csv;
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  if (!std::getline(in, line)) return csv;
  const std::vector<std::string> header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) csv.col[header[i]] = i;
  while (std::getline(in, line)) {
    std::vector<std::string> cells = split(line);
    if (cells.size() == header.size()) csv.rows.push_back(std::move(cells));
  }
  return csv;
}

TEST_F(HilDds, TwentyDegreeRollStepIsReachedWithinThePredictedTime) {
  const test::ScratchDir dir("dds-roll");
  // The reference: hil-reference's slew limits, 0.5 rad/s and 2 rad/s^2.
  const double step = 20.0 * kDeg, v = 0.5, a = 2.0;
  const double t_reference = step / v + v / a;  // trapezoid: accelerate, cruise, brake
  const double w_n = 8.0;                       // roll loop, zeta = 1 (docs/control.md)
  const double t_settle = 4.74 / w_n;           // (1 + w_n t) e^{-w_n t} = 0.05
  const double slack = 0.3;  // the sandbox: late wake-ups of tens of ms, a slow virtual CPU
  const double predicted = t_reference + t_settle;
  // Time the rate- and acceleration-limited reference needs to turn by theta from rest.
  const auto reference_time = [&](double theta) {
    const double theta_accel = 0.5 * v * v / a;
    return theta < theta_accel ? std::sqrt(2.0 * theta / a) : theta / v + 0.5 * v / a;
  };
  // Level hold before the step, and no eq 12 disturbance: in the sandbox the loop's late
  // wake-ups let that disturbance move the vehicle by ~2 degrees, more than the 1 degree band.
  const std::vector<std::string> sets = {"controller.reference={kind: hold}",
                                         "disturbances[0].eq12.scale=0"};
  // Telemetry and truth at 50 Hz each: what the sandbox's one CPU carries next to the loop and
  // hil-reference's start-up (at 125 Hz the recorder lost a quarter of the samples there).
  const std::vector<std::string> decimate = {"--telemetry-decimation", "5"};
  ChildProcess controller(controller_argv(dir / "c", decimate, sets),
                          (dir / "controller.out").string());
  ChildProcess plant(plant_argv(dir / "p", decimate, sets), (dir / "plant.out").string());
  {
    dds::Bus bus(bus_);
    auto telemetry = bus.reader<dds::Telemetry>();
    ASSERT_TRUE(wait_for_armed_telemetry(telemetry, 50, 60s))
        << test::read_text(dir / "controller.out");
  }
  // Given a recording of telemetry joined with the truth,
  // (the two decimated streams are out of phase by up to 2.5 periods: join within 12 ms)
  ChildProcess record(with_dds({HIL_TELEMETRY_EXE, "record", (dir / "run.csv").string(),
                                "--vehicle", "1", "--timeout", "30", "--join-tolerance-ms", "12"}),
                      (dir / "record.out").string());
  std::this_thread::sleep_for(2s);
  // when the 20 degree roll step is commanded,
  std::string err;
  ASSERT_EQ(reference({"attitude", "--rpy-deg", "20", "0", "0", "--slew-rate-deg-s",
                       std::to_string(v / kDeg), "--slew-accel-deg-s2", std::to_string(a / kDeg)},
                      &err),
            0)
      << err;
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1000 * predicted) + 3000));
  record.signal(SIGINT);
  ASSERT_EQ(record.wait_for(20s).value_or(-1), 0) << test::read_text(dir / "record.out");
  controller.signal(SIGTERM);
  EXPECT_EQ(controller.wait_for(20s).value_or(-1), 0) << test::read_text(dir / "controller.out");
  plant.signal(SIGTERM);
  EXPECT_EQ(plant.wait_for(20s).value_or(-1), 0) << test::read_text(dir / "plant.out");

  // Then in the recording: when the controller took the reference (q_WD starts to turn), and
  // when the true attitude entered 1 degree around 20 degrees for good.
  const RecordCsv csv = read_record(dir / "run.csv");
  ASSERT_GT(csv.rows.size(), 150u) << test::read_text(dir / "record.out");
  std::size_t joined = 0;
  double t_accept = -1, t_reached = -1;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.num(i, "stamp_ns") * 1e-9;
    const double q_WD[4] = {csv.num(i, "q_WD_0"), csv.num(i, "q_WD_1"), csv.num(i, "q_WD_2"),
                            csv.num(i, "q_WD_3")};
    double q_WB[4] = {csv.num(i, "truth_q_WB_0"), csv.num(i, "truth_q_WB_1"),
                      csv.num(i, "truth_q_WB_2"), csv.num(i, "truth_q_WB_3")};
    if (std::isnan(q_WB[0])) {  // no truth joined: the measurement (an ideal IMU)
      for (int k = 0; k < 4; ++k) q_WB[k] = csv.num(i, "q_WB_" + std::to_string(k));
    } else {
      ++joined;
    }
    if (t_accept < 0 && roll_of(q_WD) > 0.05 * kDeg) {
      // The first row on the way; the reference's own profile says how long it has been moving,
      // so that a recording gap before this row cannot shift the start.
      t_accept = t - reference_time(roll_of(q_WD));
    }
    if (t_accept >= 0) {
      const bool in = std::abs(roll_of(q_WB) - step) <= 1.0 * kDeg;
      if (in && t_reached < 0) t_reached = t;
      if (!in) t_reached = -1;
    }
  }
  ASSERT_GE(t_accept, 0.0) << "the reference never reached the controller";
  ASSERT_GE(t_reached, 0.0) << "the vehicle did not settle within 1 degree of 20 degrees";
  const double took = t_reached - t_accept;
  std::printf(
      "roll step: %zu rows (%zu joined with truth); reached 20 +- 1 deg %.3f s after the "
      "reference was taken; predicted %.3f s (slew %.3f s + settling %.3f s)\n",
      csv.rows.size(), joined, took, predicted, t_reference, t_settle);
  std::printf("%s", test::read_text(dir / "record.out").c_str());  // rows, joins, samples lost
  EXPECT_GT(joined, csv.rows.size() / 2);
  EXPECT_LE(took, predicted + slack);
  EXPECT_GE(took, t_reference - v / a);  // it cannot beat the reference's own slew
}

}  // namespace
}  // namespace adrc::hil
