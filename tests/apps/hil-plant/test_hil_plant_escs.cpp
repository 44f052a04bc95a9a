// hil-plant's ESCs as real processes on a vcan bus (labels vcan, process), candump observing:
//   ESC in the loop   scenarios/paper-esc.yaml in realtime with `hil-plant --escs external` and
//                     four hil-esc nodes (the controller's preflight starts the run once all
//                     report) converges; the same run with the plant's emulated ESCs next to it
//                     (both sets of figures are printed);
//   an ESC that stops the plant ends the run with exit 5, naming the ESC and its silence;
//   lockstep          refused at start with external ESCs (exit 2, hil-plant and hil-run); with
//                     emulated ESCs their esc.Status keeps 50 Hz of plant time (the plant's
//                     count, and per ESC on candump against the IMU samples).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr double kDuration_s = 12.0;  // 7 s after the scenario's settling time of 5 s

using test::read_json;

std::vector<std::string> sets(std::vector<std::string> argv, double duration_s) {
  argv.push_back("--set");
  argv.push_back("duration_s=" + std::to_string(duration_s));
  for (const std::string& s : test::rate_overrides()) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

class HilPlantEscs : public ::adrc::test::VcanTest {};

// hil-esc on the bus: `count` ESC nodes from ESC_INDEX first_index; static node IDs from
// node_id, or anonymous (node_id 0). Real ESCs have their own processors: here they share the
// one CPU of the sandbox with the two SCHED_FIFO loops, which starve a normal process for
// seconds (measured: every ESC silent for 1.5 s), so as root they run at SCHED_FIFO 85.
ChildProcess start_escs(const std::string& iface, int count, int first_index, int node_id,
                        const std::filesystem::path& log) {
  std::vector<std::string> argv = {HIL_ESC_EXE,
                                   iface,
                                   "--count",
                                   std::to_string(count),
                                   "--first-index",
                                   std::to_string(first_index),
                                   "--node-id",
                                   std::to_string(node_id)};
  if (geteuid() == 0) argv.insert(argv.begin(), {"/usr/bin/chrt", "-f", "85"});
  return ChildProcess(argv, log.string());
}

struct RunFigures {
  double q_v_max = 0.0;             // max |q~_v| after settling (norm)
  Json q_v_axes;                    // per axis
  double w_e_rms = 0.0;             // RMS |w_e| after settling (norm)
  double gamma_over_bar_max = 0.0;  // max |Gamma_i| / Gamma_bar_i
  double xi_err_over_xi_max = 0.0;  // max over the axes of max |xi_hat - xi| / max |xi|
  int overruns = 0;
};

// One realtime run of paper-esc.yaml through hil-run; external: with hil-esc nodes.
RunFigures run_paper_esc(const std::string& iface, const std::filesystem::path& dir,
                         bool external) {
  RunFigures f;
  std::optional<ChildProcess> escs;
  // The IMU timeout is 50 periods here (as in tests/apps/hil-run): User-Mode Linux stalls.
  std::vector<std::string> argv = {HIL_RUN_EXE, test::scenario_file("paper-esc"), "--can", iface,
                                   "--out", (dir / "run").string(), "--mode", "realtime",
                                   "--no-dds", "--controller-arg=--imu-timeout-periods=50"};
  if (external) {
    // Static node IDs 30..33 (the allocation of four anonymous ones is tests/apps/hil-esc's).
    escs.emplace(start_escs(iface, 4, 0, 30, dir / "hil-esc.log"));
    // The controller starts once all four report; the plant waits for it meanwhile. The
    // silence timeout is 1 s here: the sandbox's one CPU delays reports by up to 0.15 s.
    for (const char* a : {"--escs", "external", "--plant-arg=--esc-silence-timeout=1.0",
                          "--controller-arg=--require-escs=4",
                          "--controller-arg=--preflight-timeout=60",
                          "--plant-arg=--start-timeout=90", "--timeout=200"}) {
      argv.push_back(a);
    }
  }
  argv.push_back("--no-report");
  ChildProcess run(sets(argv, kDuration_s), (dir / "hil-run.log").string());
  const std::optional<int> code = run.wait_for(300s);
  if (!code) run.signal(SIGKILL);
  if (escs) {
    escs->signal(SIGTERM);
    EXPECT_EQ(escs->wait_for(10s).value_or(-1), 0) << test::read_text(dir / "hil-esc.log");
  }
  // The run completes: 0, or 3 when a claim of the paper's 1 kHz fails at 250 Hz in User-Mode
  // Linux -- only "no lost sample" may (a stalled guest loses a few), as in tests/apps/hil-run;
  // with external ESCs also the estimation claim (5 %): the plant holds each motor's speed from
  // one esc.Status (50 Hz) to the next, a delay the observer's motor model does not have (the
  // figure is printed).
  const int exit_code = code.value_or(-1);
  EXPECT_TRUE(exit_code == 0 || exit_code == 3) << test::read_text(dir / "hil-run.log");
  if (exit_code != 0 && exit_code != 3) return f;
  const Json m = read_json(dir / "run" / "metrics.json");
  EXPECT_TRUE(m["verdict"]["completed"].get<bool>()) << m["verdict"].dump(1);
  for (const Json& c : m["verdict"]["criteria"]) {
    const bool may_fail = c["metric"] == "lost_samples" ||
                          (external && c["metric"] == "xi_err_max_over_xi_max");
    if (!may_fail) {
      EXPECT_NE(c["outcome"], "fail") << c.dump();
    }
  }
  const Json& mm = m["metrics"];
  f.q_v_max = mm["q_err_v"]["norm_max"].get<double>();
  f.q_v_axes = mm["q_err_v"]["max"];
  f.w_e_rms = mm["w_e_rad_s"]["norm_rms"].get<double>();
  for (const Json& x : mm["xi_err_max_over_xi_max"]) {
    f.xi_err_over_xi_max = std::max(f.xi_err_over_xi_max, x.get<double>());
  }
  for (const Json& g : mm["gamma_over_bar_max"]) {
    f.gamma_over_bar_max = std::max(f.gamma_over_bar_max, g.get<double>());
  }
  const Json c = read_json(dir / "run" / "controller-summary.json");
  const Json p = read_json(dir / "run" / "plant-summary.json");
  f.overruns = p["timing"]["overruns"].get<int>();
  EXPECT_EQ(p["status"].get<std::string>(), "finished");
  EXPECT_TRUE(p["allocations"]["counted"].get<bool>());
  EXPECT_EQ(p["allocations"]["count"].get<int>(), 0);
  EXPECT_EQ(c["allocations"]["count"].get<int>(), 0);
  EXPECT_GT(mm["samples_after_settle"].get<int>(), 0.5 * (kDuration_s - 5.0) * test::kRealtimeRateHz);
  EXPECT_EQ(p["esc_source"].get<std::string>(), external ? "external" : "emulated");
  if (external) {
    // The plant sent nothing for ESC nodes and took every motor's speed from its hil-esc node.
    EXPECT_EQ(p["node"]["esc_status_sent"].get<int>(), 0);
    EXPECT_TRUE(c["preflight"]["ok"].get<bool>()) << c["preflight"].dump();
    int late = 0;
    for (const Json& e : p["external_escs"]) {
      // hil-esc reports at 50 Hz: nearly every report of the run reaches the plant.
      EXPECT_GT(e["statuses"].get<int>(), 0.9 * 50 * kDuration_s) << e.dump();
      EXPECT_GE(e["node_id"].get<int>(), 1) << e.dump();
      late += e["late"].get<int>();
    }
    EXPECT_EQ(p["external_escs"].size(), 4u);
    std::printf("external ESCs: %s\n", p["external_escs"].dump().c_str());
    std::printf("late esc.Status (gap > 0.1 s) over the run, all four ESCs: %d\n", late);
  }
  return f;
}

TEST_F(HilPlantEscs, EscInTheLoopPaperEscConvergesNextToTheEmulatedEscs) {
  const test::ScratchDir dir("esc-in-the-loop");
  std::filesystem::create_directories(dir / "emulated");
  std::filesystem::create_directories(dir / "external");
  const RunFigures emulated = run_paper_esc(iface_, dir / "emulated", false);
  const RunFigures external = run_paper_esc(iface_, dir / "external", true);
  // Both converge: max |q~_v| <= 0.1 after 5 s, as the other realtime tests require.
  EXPECT_GT(emulated.q_v_max, 0.0);
  EXPECT_GT(external.q_v_max, 0.0);
  EXPECT_LE(emulated.q_v_max, 0.1);
  EXPECT_LE(external.q_v_max, 0.1);
  for (const auto& [name, r] : {std::pair{"emulated", emulated}, std::pair{"external", external}}) {
    std::printf(
        "paper-esc realtime %g Hz, %s ESCs: max |q~_v| after 5 s %.4f (x y z %s), RMS |w_e| "
        "%.4f rad/s, max |Gamma|/Gamma_bar %.3f, max |xi_hat - xi|/max |xi| %.4f, plant overruns "
        "%d\n",
        test::kRealtimeRateHz, name, r.q_v_max, r.q_v_axes.dump().c_str(), r.w_e_rms,
        r.gamma_over_bar_max, r.xi_err_over_xi_max, r.overruns);
  }
}

TEST_F(HilPlantEscs, AnEscThatStopsReportingEndsTheRunNamingIt) {
  const test::ScratchDir dir("esc-stops");
  // ESCs 0..2 in one hil-esc process, ESC 3 alone in another (static node IDs 30..33), so that
  // it can die alone; two processes, not four: the sandbox has one CPU.
  std::vector<std::optional<ChildProcess>> escs(2);
  escs[0].emplace(start_escs(iface_, 3, 0, 30, dir / "esc012.log"));
  escs[1].emplace(start_escs(iface_, 1, 3, 33, dir / "esc3.log"));
  test::BusLog bus(iface_, dir / "bus.log");
  const std::uint64_t start_us = test::realtime_now_us();
  ChildProcess plant(
      sets(test::program_args(HIL_PLANT_EXE, test::scenario_file("paper-esc"), iface_, dir / "p",
                              {"--no-dds", "--escs", "external", "--duration", "0",
                               "--esc-silence-timeout", "1.0"}),
           kDuration_s),
      (dir / "plant.out").string());
  ChildProcess controller(
      sets(test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper-esc"), iface_,
                              dir / "c", {"--no-dds", "--no-dna", "--imu-timeout-periods", "50",
                               "--require-escs", "4", "--preflight-timeout", "60"}),
           kDuration_s),
      (dir / "controller.out").string());
  // Given the loop closed through the four ESCs for 2 s,
  ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 500, 60s))
      << test::read_text(dir / "plant.out");
  // when ESC 3 dies,
  escs[1]->signal(SIGKILL);
  ASSERT_TRUE(escs[1]->wait_for(5s));
  // then the plant stops by itself with exit 5 and names it.
  const std::optional<int> code = plant.wait_for(20s);
  if (!code) plant.signal(SIGKILL);
  controller.signal(SIGTERM);
  controller.wait_for(10s);
  for (auto& e : escs) {
    if (e && !e->exit_code()) e->signal(SIGTERM);
    if (e) e->wait_for(10s);
  }
  const std::string out = test::read_text(dir / "plant.out");
  ASSERT_EQ(code.value_or(-1), 5) << out;
  EXPECT_NE(out.find("external ESC 3 (node 33) sent no uavcan.equipment.esc.Status for 1."),
            std::string::npos)
      << out;
  const Json s = read_json(dir / "p" / "plant-summary.json");
  EXPECT_EQ(s["status"].get<std::string>(), "esc_silent");
  EXPECT_EQ(s["failed_esc"]["esc_index"].get<int>(), 3);
  EXPECT_EQ(s["failed_esc"]["last_node_id"].get<int>(), 33);
  EXPECT_FALSE(s["failed_esc"]["never_reported"].get<bool>());
  const double silent_s = s["failed_esc"]["silent_s"].get<double>();
  EXPECT_GT(silent_s, 1.0);
  EXPECT_LT(silent_s, 1.3);  // the first step past the timeout (an overrun steps several periods)
  for (std::size_t i : {0u, 1u, 2u}) {
    EXPECT_GT(s["external_escs"][i]["statuses"].get<int>(), 50) << i;
  }
  std::printf("ESC 3 killed: the plant stopped after %.3f s of its silence (timeout 1.0 s)\n",
              silent_s);
}

TEST_F(HilPlantEscs, LockstepWithExternalEscsIsRefusedAtStart) {
  const test::ScratchDir dir("esc-lockstep-refused");
  ChildProcess plant(test::program_args(HIL_PLANT_EXE, test::scenario_file("paper-esc"), iface_,
                                        dir / "p",
                                        {"--no-dds", "--mode", "lockstep", "--escs", "external"}),
                     (dir / "plant.out").string());
  EXPECT_EQ(plant.wait_for(30s).value_or(-1), 2);
  const std::string out = test::read_text(dir / "plant.out");
  EXPECT_NE(out.find("--mode = lockstep"), std::string::npos) << out;
  EXPECT_NE(out.find("realtime with external ESCs"), std::string::npos) << out;
  // The scenario key, through the launcher: the same refusal before anything starts.
  ChildProcess run({HIL_RUN_EXE, test::scenario_file("paper-esc"), "--can", iface_, "--out",
                    (dir / "run").string(), "--mode", "lockstep", "--set",
                    "actuation.escs=external"},
                   (dir / "run.out").string());
  EXPECT_EQ(run.wait_for(30s).value_or(-1), 2);
  EXPECT_NE(test::read_text(dir / "run.out").find("realtime with external ESCs"),
            std::string::npos)
      << test::read_text(dir / "run.out");
}

TEST_F(HilPlantEscs, LockstepEmulatedEscsReportAtFiftyHertzOfPlantTime) {
  const test::ScratchDir dir("esc-lockstep-rate");
  test::BusLog bus(iface_, dir / "bus.log");
  constexpr double kPlant_s = 6.0;  // the scenario settles at 5 s
  const std::vector<std::string> argv =
      sets({HIL_RUN_EXE, test::scenario_file("paper-esc"), "--can", iface_, "--out",
            (dir / "run").string(), "--mode", "lockstep", "--no-dds"},
           kPlant_s);
  ChildProcess run(argv, (dir / "run.out").string());
  const std::optional<int> code = run.wait_for(300s);
  if (!code) run.signal(SIGKILL);
  ASSERT_EQ(code.value_or(-1), 0) << test::read_text(dir / "run.out");
  bus.stop();
  // The plant's count: kPlant_s of plant time at 50 Hz per ESC, plus the few sent on the wall
  // clock while it waited for the controller (at 50 Hz: at most the run's wall time).
  const Json p = read_json(dir / "run" / "plant-summary.json");
  const double wall_s = p["wall_time_s"].get<double>();
  const int sent = p["node"]["esc_status_sent"].get<int>();
  EXPECT_GE(sent, 4 * 50 * kPlant_s);
  EXPECT_LE(sent, 4 * 50 * (kPlant_s + wall_s) + 4);
  // On the bus, per ESC node, against the IMU samples (one ImuRate frame each, 250 Hz of plant
  // time) between the first and the last one: candump loses frames at this pace, both kinds
  // alike, so the ratio is what counts.
  const std::vector<test::BusLog::Entry> frames = bus.frames();
  std::uint64_t first_us = 0;
  std::uint64_t last_us = 0;
  int samples = 0;
  for (const test::BusLog::Entry& f : frames) {
    if (!test::is_imu_frame(f.event)) continue;
    if (first_us == 0) first_us = f.t_us;
    last_us = f.t_us;
    ++samples;
  }
  ASSERT_GT(samples, 100);
  std::map<int, int> status;
  for (const test::BusLog::Entry& f : frames) {
    if (f.t_us < first_us || f.t_us > last_us || f.event.kind != RxEvent::Kind::dronecan) continue;
    if (std::holds_alternative<can::dronecan::EscStatus>(f.event.dronecan)) {
      ++status[f.event.source_node];
    }
  }
  ASSERT_EQ(status.size(), 4u);
  const double plant_s = samples / test::kRealtimeRateHz;
  const double span_s = static_cast<double>(last_us - first_us) * 1e-6;
  for (const auto& [node, n] : status) {
    EXPECT_NEAR(n / plant_s, 50.0, 5.0) << "node " << node;
    std::printf("lockstep: ESC node %d: %d esc.Status on candump over %d IMU samples (%.2f s of "
                "plant time): %.1f Hz of plant time; %.1f Hz of wall time\n",
                node, n, samples, plant_s, n / plant_s, n / span_s);
  }
  std::printf("lockstep: the plant sent %d esc.Status in all: %.1f s of plant time, %.2f s of wall "
              "time\n",
              sent, kPlant_s, wall_s);
}

}  // namespace
}  // namespace adrc::hil
