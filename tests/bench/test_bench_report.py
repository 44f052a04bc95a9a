#!/usr/bin/python3
"""bench/hil/bench_report.py on synthetic raw outputs: parsing, ratios, the zero-overrun rate,
cyclictest's late wake-ups from its histogram, and the error paths.

    test_bench_report.py PATH/TO/bench_report.py
"""
import importlib.util
import json
import sys
import tempfile
import unittest
from pathlib import Path

spec = importlib.util.spec_from_file_location("bench_report", sys.argv.pop(1))
br = importlib.util.module_from_spec(spec)
spec.loader.exec_module(br)

WAKEUP = """# interval 1000 us, priority 80, 2 s per run, cpu any, 2 CPUs, 6.1.0
tool        round   cycles    min    avg    p50    p99   p99.9     max
cyclictest      1     2000     10     40     30    300    1000    2000
rt-latency      1     2001     12     44     33    150    1000    6000
cyclictest      2     1999      8     50     40    400    1200    1000
rt-latency      2     2000      9     45     40    200    1300     500
# ratio rt-latency / cyclictest:     min    avg    p50    p99  p99.9    max
"""


def rt_line(cycles, overruns, skipped, interval, mx=100):
    return (f"T: 0 (  123) P:80 I:{interval} C:{cycles:7d} Min:      3 Act:    5 Avg:    4 "
            f"Max:{mx:8d} P50:      4 P99:     10 P99.9:     30 Overruns:{overruns:6d} Skipped:{skipped:6d}\n")


def cyclictest_hist(bins, overflows=0, mx=None):
    lines = ["# /dev/cpu_dma_latency set to 0us", "# Histogram"]
    lines += [f"{us:06d} {c:06d}" for us, c in sorted(bins.items())]
    total = sum(bins.values())
    mx = mx if mx is not None else max(us for us, c in bins.items() if c)
    lines += [f"# Total: {total:09d}", "# Min Latencies: 00003", "# Avg Latencies: 00010",
              f"# Max Latencies: {mx:05d}", f"# Histogram Overflows: {overflows:05d}", "# Thread 0:"]
    return "\n".join(lines) + "\n"


def conditions(env, uml):
    return json.dumps({"env": env, "cpu": "Test CPU", "cpus": 1 if uml else 2, "kernel": "6.1.0",
                       "kernel_version": "#1", "load_start": "0.1 0.2 0.3",
                       "vcan_sandbox": "uml" if uml else "none", "uml": uml, "seconds": 2,
                       "rounds": 2, "rate_hz": 1000, "priority": 80, "uid": 0})


def rtt(responder, rnd, p50_us, p99_us, max_us, sent=1000, lost=0):
    return json.dumps({"responder": responder, "round": rnd, "tool": "can_rtt", "sent": sent,
                       "answered": sent - lost, "lost": lost, "unmatched": 0, "min_ns": 10_000,
                       "mean_ns": p50_us * 1000, "p50_ns": p50_us * 1000, "p99_ns": p99_us * 1000,
                       "p999_ns": max_us * 1000, "max_ns": max_us * 1000})


class WakeupTable(unittest.TestCase):
    def test_rounds_and_ratios_of_the_same_round(self):
        rounds = br.parse_wakeup(WAKEUP)
        self.assertEqual([r["round"] for r in rounds], [1, 2])
        self.assertEqual(rounds[0]["cyclictest"]["p99"], 300)
        self.assertEqual(rounds[0]["rt_latency"]["cycles"], 2001)
        self.assertEqual(rounds[0]["ratio"], {"avg": 1.1, "p50": 1.1, "p99": 0.5, "p999": 1.0, "max": 3.0})
        self.assertEqual(rounds[1]["ratio"]["max"], 0.5)

    def test_a_missing_tool_gives_no_ratio(self):
        rounds = br.parse_wakeup("cyclictest      1     2000     10     40     30    300    1000    2000\n")
        self.assertNotIn("ratio", rounds[0])
        self.assertEqual(br.parse_wakeup("nothing here\n"), [])

    def test_zero_baseline_is_not_a_ratio(self):
        self.assertIsNone(br.ratio(5, 0))
        self.assertIsNone(br.ratio(None, 5))
        self.assertEqual(br.ratio(0, 5), 0.0)


class Sweep(unittest.TestCase):
    def test_rt_latency_line(self):
        v = br.parse_rt_latency_line("rt thread ...\n" + rt_line(4000, 3, 7, 250, mx=900))
        self.assertEqual((v["cycles"], v["overruns"], v["skipped"], v["max_us"], v["interval_us"]),
                         (4000, 3, 7, 900, 250))
        self.assertIsNone(br.parse_rt_latency_line("rt-latency: error: ...\n"))

    def test_cyclictest_late_counts_bins_at_or_beyond_the_period_and_overflows(self):
        for period, expected in [(1000, 0 + 4 + 2), (500, 5 + 4 + 2), (2000, 2), (10, 100 + 5 + 4 + 2)]:
            h = br.parse_cyclictest_histogram(cyclictest_hist({10: 100, 600: 5, 1000: 4}, overflows=2, mx=5000), period)
            self.assertEqual(h["late"], expected, period)
            self.assertEqual(h["cycles"], 111)
        h = br.parse_cyclictest_histogram(cyclictest_hist({5: 98, 50: 1, 70: 1}), 1000)
        self.assertEqual((h["late"], h["p99_us"], h["max_us"]), (0, 50, 70))
        self.assertIsNone(br.parse_cyclictest_histogram("cyclictest: error\n", 1000))

    def test_highest_zero_overrun_rate_stops_at_the_first_rate_with_overruns(self):
        def rows(overruns):
            return [{"rate_hz": r, "rt_latency": {"cycles": 100, "overruns": o}} for r, o in overruns]
        cases = [([(250, 0), (500, 0), (1000, 2), (2000, 0)], 500),
                 ([(250, 0), (500, 0)], 500),
                 ([(250, 1), (500, 0)], None),
                 ([], None)]
        for data, expected in cases:
            self.assertEqual(br.highest_clean_rate(rows(data), "rt_latency", "overruns"), expected, data)
        # A run that measured nothing is not a clean one.
        empty = [{"rate_hz": 250, "rt_latency": {"cycles": 0, "overruns": 0}}]
        self.assertIsNone(br.highest_clean_rate(empty, "rt_latency", "overruns"))
        self.assertIsNone(br.highest_clean_rate([{"rate_hz": 250, "rt_latency": None}], "rt_latency", "overruns"))


def latency(p50_us, p99_us, max_us, count=1000):
    return {"count": count, "min_ns": 1000, "mean_ns": p50_us * 1000, "p50_ns": p50_us * 1000,
            "p99_ns": p99_us * 1000, "p999_ns": max_us * 1000, "max_ns": max_us * 1000}


class HilProcesses(unittest.TestCase):
    """The summaries hil-controller and hil-plant write (timing.response, timing.wake_latency)."""

    def test_controller_cross_check_and_plant_against_cyclictest(self):
        with tempfile.TemporaryDirectory() as d:
            env = Path(d) / "sandbox"
            (env / "hil-controller-torque").mkdir(parents=True)
            (env / "conditions.json").write_text(conditions("sandbox", True))
            (env / "can_rtt.jsonl").write_text("\n".join([
                rtt("can_echo", 1, 50, 100, 400), rtt("hil-controller-torque", 1, 200, 800, 900),
                rtt("hil-controller-esc", 1, 300, 900, 1000)]) + "\n")
            (env / "hil-controller-torque" / "controller-summary.json").write_text(
                json.dumps({"timing": {"response": latency(80, 500, 700, count=1200)}}))
            plant = env / "plant"
            for k, (p50, over) in enumerate([(40, 0), (60, 3)], start=1):
                (plant / f"wake-{k}").mkdir(parents=True)
                (plant / f"wake-{k}" / "plant-summary.json").write_text(json.dumps(
                    {"timing": {"wake_latency": latency(p50, 2 * p50, 10 * p50), "overruns": over,
                                "skipped_periods": 2 * over}}))
                (plant / f"cyclictest-{k}.txt").write_text(cyclictest_hist({20: 50, 40: 49, 400: 1}))
            (plant / "wake-3").mkdir()  # a round whose plant wrote no summary
            (env / "sweep").mkdir()
            for rate, over in [(250, 0), (500, 1)]:
                us = 1_000_000 // rate
                (env / "sweep" / f"rt-latency-{rate}-1.txt").write_text(rt_line(rate, 0, 0, us))
                (plant / f"sweep-{rate}").mkdir()
                (plant / f"sweep-{rate}" / "plant-summary.json").write_text(json.dumps(
                    {"timing": {"wake_latency": latency(50, 90, 700, count=rate), "overruns": over,
                                "skipped_periods": over}}))

            e = br.load_env(env)
            torque = e["can"]["summary"]["hil-controller-torque"]
            self.assertEqual(torque["self_reported_response"]["p50_us"], 80.0)
            self.assertEqual(torque["ratio_to_can_echo"]["p50"], 4.0)
            self.assertNotIn("self_reported_response", e["can"]["summary"]["hil-controller-esc"])
            wake = e["plant"]["wakeup"]
            self.assertEqual([r["round"] for r in wake], [1, 2, 3])
            # cyclictest's p50 from its histogram: rank 50 of 100 is in the 20 us bin.
            self.assertEqual(wake[0]["cyclictest"]["p50_us"], 20)
            self.assertEqual(wake[0]["cyclictest"]["p99_us"], 40)
            self.assertEqual(wake[0]["ratio"]["p50"], 2.0)
            self.assertEqual(wake[1]["hil_plant"]["overruns"], 3)
            self.assertIsNone(wake[2]["hil_plant"])
            self.assertNotIn("ratio", wake[2])
            self.assertEqual([r["hil_plant"]["overruns"] for r in e["sweep"]], [0, 1])
            self.assertEqual(e["highest_zero_overrun_hz"]["hil_plant"], 250)
            md = br.markdown({"envs": {"sandbox": e}})
            self.assertIn("| hil-controller-torque | 1200 | 80.00 |", md)
            self.assertIn("| 2 | hil-plant | 1000 |", md)
            self.assertIn("hil-plant: **250 Hz**", md)


class WholeRun(unittest.TestCase):
    def make_run(self, root):
        sandbox = root / "sandbox"
        (sandbox / "sweep").mkdir(parents=True)
        (sandbox / "conditions.json").write_text(conditions("sandbox", True))
        (sandbox / "load_end.txt").write_text("load_end 1.0 0.5 0.2\n")
        (sandbox / "wakeup.txt").write_text(WAKEUP)
        for rate, over in [(250, [0, 0]), (500, [0, 0]), (1000, [0, 4])]:
            us = 1_000_000 // rate
            for k, o in enumerate(over, start=1):
                (sandbox / "sweep" / f"rt-latency-{rate}-{k}.txt").write_text(
                    rt_line(rate * 2, o, 2 * o, us, mx=100 * k))
                (sandbox / "sweep" / f"cyclictest-{rate}-{k}.txt").write_text(
                    cyclictest_hist({10: rate * 2 - 1, 900: 1}))
        (sandbox / "sweep" / "rt-latency-250-1.err").write_text("rt thread ...\n")
        (sandbox / "can_rtt.jsonl").write_text("\n".join([
            rtt("can_echo", 1, 50, 100, 400), rtt("can_echo", 2, 70, 300, 800), rtt("can_echo", 3, 60, 200, 600),
            rtt("hil-controller", 1, 120, 400, 1200, lost=2), rtt("hil-controller", 2, 180, 600, 1800)]) + "\n")
        native = root / "native"
        native.mkdir()
        (native / "conditions.json").write_text(conditions("native", False))
        (native / "no_can.txt").write_text("no SocketCAN in this kernel\n")
        (root / "not-an-env").mkdir()

    def test_results_json_and_markdown(self):
        with tempfile.TemporaryDirectory() as d:
            root = Path(d)
            self.make_run(root)
            self.assertEqual(br.main(["bench_report.py", str(root)]), 0)
            res = json.loads((root / "results.json").read_text())
            self.assertEqual(sorted(res["envs"]), ["native", "sandbox"])
            s = res["envs"]["sandbox"]
            self.assertEqual(s["conditions"]["load_end"], "1.0 0.5 0.2")
            self.assertEqual(s["highest_zero_overrun_hz"], {"rt_latency": 500, "cyclictest_no_late_wakeup": 1000})
            self.assertEqual([r["rate_hz"] for r in s["sweep"]], [250, 500, 1000])  # numeric order
            top = s["sweep"][2]
            self.assertEqual(top["rt_latency"], {"cycles": 4000, "overruns": 4, "skipped": 8, "p99_us": 10,
                                                 "max_us": 200, "rounds": 2})  # rounds added up
            self.assertEqual((top["cyclictest"]["late"], top["cyclictest"]["rounds"]), (0, 2))
            self.assertEqual(s["sweep"][0]["cyclictest"]["late"], 0)
            summary = s["can"]["summary"]
            self.assertEqual(summary["can_echo"]["p50_us"], 60.0)  # the median of 3 rounds
            self.assertEqual(summary["hil-controller"]["p50_us"], 150.0)
            self.assertEqual(summary["hil-controller"]["lost"], 2)
            self.assertEqual(summary["hil-controller"]["ratio_to_can_echo"]["p50"], 2.5)
            self.assertEqual(summary["can_echo"]["ratio_to_can_echo"]["max"], 1.0)
            self.assertEqual(res["envs"]["native"]["can"], {"not_run": "no SocketCAN in this kernel"})
            md = (root / "results.md").read_text()
            self.assertIn("### sandbox: User-Mode Linux guest (vcan sandbox)", md)
            self.assertIn("| hil-controller | 2 | 1998 / 2000 | 2 | 0 |", md)
            self.assertIn("rt-latency **500 Hz**", md)
            self.assertIn("Bus response: not measured here (no SocketCAN in this kernel).", md)

    def test_an_empty_run_folder_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(br.main(["bench_report.py", d]), 1)
            self.assertEqual(br.main(["bench_report.py"]), 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
