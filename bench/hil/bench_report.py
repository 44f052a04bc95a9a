#!/usr/bin/python3
"""Turns the raw outputs of scripts/bench-hil into results.json and results.md.

    bench_report.py RUN_DIR

RUN_DIR holds one folder per environment (native/, sandbox/), each with what the stages wrote:
  conditions.json     machine, kernel, load, UML or not, the run's parameters
  load_end.txt        "load_end L1 L5 L15"
  wakeup.txt          bench/rt/vs_cyclictest.sh's table (rt-latency vs cyclictest)
  sweep/rt-latency-R-K.txt, sweep/cyclictest-R-K.txt   the overrun sweep at R Hz, round K
  can_rtt.jsonl       one can_rtt --json object per round, with "responder" and "round"
Every ratio compares two figures of the same environment and run (same boot): figures from inside
User-Mode Linux mean nothing on their own. Prints results.md.
"""
import json
import re
import statistics
import sys
from pathlib import Path

WAKEUP_FIELDS = ["cycles", "min", "avg", "p50", "p99", "p999", "max"]
RATIO_FIELDS = ["p50", "p99", "p999", "max"]


def ratio(a, b):
    return round(a / b, 2) if a is not None and b else None


def fmt(v):
    if v is None:
        return "n/a"
    if isinstance(v, float):
        return f"{v:.2f}" if v < 100 else f"{v:.0f}"
    return str(v)


def parse_wakeup(text):
    """vs_cyclictest.sh table -> [{round, cyclictest: {...}, rt_latency: {...}, ratio: {...}}]."""
    rounds = {}
    for line in text.splitlines():
        m = re.match(r"^(cyclictest|rt-latency)\s+(\d+)((?:\s+-?\d+){7})\s*$", line)
        if not m:
            continue
        values = dict(zip(WAKEUP_FIELDS, (int(v) for v in m.group(3).split())))
        rounds.setdefault(int(m.group(2)), {})[m.group(1).replace("-", "_")] = values
    out = []
    for r in sorted(rounds):
        entry = {"round": r, **rounds[r]}
        if "cyclictest" in entry and "rt_latency" in entry:
            entry["ratio"] = {f: ratio(entry["rt_latency"][f], entry["cyclictest"][f])
                              for f in ["avg"] + RATIO_FIELDS}
        out.append(entry)
    return out


def parse_rt_latency_line(text):
    """The last rt-latency line -> {cycles, min_us, ..., overruns, skipped}, or None."""
    lines = [l for l in text.splitlines() if l.startswith("T: ")]
    if not lines:
        return None
    kv = dict(re.findall(r"([A-Za-z0-9.]+):\s*(-?\d+)", re.sub(r"^T: \d+ \(\s*\d+\)", "", lines[-1])))
    names = {"C": "cycles", "Min": "min_us", "Avg": "avg_us", "Max": "max_us", "P50": "p50_us",
             "P99": "p99_us", "P99.9": "p999_us", "Overruns": "overruns", "Skipped": "skipped",
             "P": "priority", "I": "interval_us"}
    return {names[k]: int(v) for k, v in kv.items() if k in names}


def parse_cyclictest_histogram(text, period_us):
    """cyclictest -q -h output -> {cycles, min_us, avg_us, max_us, p99_us, late}, where late counts
    wake-ups at least one period late (the ones a loop with no work would overrun on)."""
    bins = {}
    stats = {}
    for line in text.splitlines():
        m = re.match(r"^(\d+) (\d+)$", line)
        if m:
            if int(m.group(2)):
                bins[int(m.group(1))] = int(m.group(2))
            continue
        m = re.match(r"^# (Total|Min Latencies|Avg Latencies|Max Latencies|Histogram Overflows):\s*(\d+)", line)
        if m:
            stats[m.group(1)] = int(m.group(2))
    if "Max Latencies" not in stats:
        return None
    over = stats.get("Histogram Overflows", 0)
    total = sum(bins.values()) + over
    late = sum(c for us, c in bins.items() if us >= period_us) + over
    def percentile(per_mille):  # nearest rank; in the overflow only the max is known
        rank, seen = max(1, -(-per_mille * total // 1000)), 0
        for us in sorted(bins):
            seen += bins[us]
            if seen >= rank:
                return us
        return stats["Max Latencies"]
    return {"cycles": total, "min_us": stats.get("Min Latencies"), "avg_us": stats.get("Avg Latencies"),
            "p50_us": percentile(500), "p99_us": percentile(990), "p999_us": percentile(999),
            "max_us": stats["Max Latencies"], "late": late}


def combine(runs, sums, worst):
    """Rounds of one tool at one rate -> one entry: `sums` added up, `worst` the largest."""
    runs = [r for r in runs if r is not None]
    if not runs:
        return None
    out = {k: sum(r[k] for r in runs) for k in sums}
    out.update({k: max(r[k] for r in runs) for k in worst})
    out["rounds"] = len(runs)
    return out


def parse_sweep(folder):
    """sweep/<tool>-<rate>-<round>.txt -> one row per rate, the rounds combined."""
    by_rate = {}
    for f in folder.glob("*-*-*.txt"):
        m = re.match(r"^(rt-latency|cyclictest)-(\d+)-(\d+)$", f.stem)
        if m:
            by_rate.setdefault(int(m.group(2)), {}).setdefault(m.group(1), []).append(f)
    rows = []
    for rate in sorted(by_rate):
        period_us = 1_000_000 // rate
        files = by_rate[rate]
        rl = [parse_rt_latency_line(f.read_text()) for f in sorted(files.get("rt-latency", []))]
        ct = [parse_cyclictest_histogram(f.read_text(), period_us) for f in sorted(files.get("cyclictest", []))]
        a = combine(rl, ["cycles", "overruns", "skipped"], ["p99_us", "max_us"])
        b = combine(ct, ["cycles", "late"], ["p99_us", "max_us"])
        rows.append({"rate_hz": rate, "period_us": period_us, "rt_latency": a, "cyclictest": b,
                     "rounds": {"rt_latency": rl, "cyclictest": ct},
                     "overruns_to_late": ratio(a and a["overruns"], b and b["late"])})
    return rows


def highest_clean_rate(rows, tool, key):
    """The highest rate of the sweep at which `tool` had zero `key`, with every lower rate clean."""
    best = None
    for r in rows:
        s = r[tool]
        if s is None or s.get(key) is None or s["cycles"] == 0 or s[key] != 0:
            break
        best = r["rate_hz"]
    return best


def parse_can(text):
    runs = [json.loads(l) for l in text.splitlines() if l.strip().startswith("{")]
    by_responder = {}
    for r in runs:
        by_responder.setdefault(r["responder"], []).append(r)
    summary = {}
    for name, rs in by_responder.items():
        summary[name] = {f"{f}_us": (round(statistics.median(r[f"{f}_ns"] for r in rs) / 1000, 1))
                         for f in ["min", "mean"] + RATIO_FIELDS}
        summary[name].update({k: sum(r[k] for r in rs) for k in ["sent", "answered", "lost", "unmatched"]})
        summary[name]["rounds"] = len(rs)
    base = summary.get("can_echo")
    if base:
        for name, s in summary.items():
            s["ratio_to_can_echo"] = {f: ratio(s[f"{f}_us"], base[f"{f}_us"]) for f in RATIO_FIELDS}
    return {"runs": runs, "summary": summary}


def latency_us(j):
    """A process summary's latency object (count, *_ns) -> the same in us."""
    out = {"count": j["count"]}
    out.update({f"{k}_us": round(j[f"{k}_ns"] / 1000, 1) for k in ["min", "mean", "p50", "p99", "p999", "max"]})
    return out


def read_json(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def add_controller_cross_check(folder, can):
    """hil-controller-<actuation>/controller-summary.json: the controller's own receive stamp to
    send histogram, next to can_rtt's figures for that responder."""
    for name, s in can["summary"].items():
        j = read_json(folder / name / "controller-summary.json")
        if j and "timing" in j:
            s["self_reported_response"] = latency_us(j["timing"]["response"])


def parse_plant(folder, rate_hz):
    """plant/wake-K/plant-summary.json and plant/cyclictest-K.txt (same rate and priority, rounds
    alternating); plant/sweep-R/plant-summary.json."""
    period_us = 1_000_000 // rate_hz
    rounds = []
    for d in sorted(folder.glob("wake-*"), key=lambda d: int(d.name.split("-")[1])):
        k = int(d.name.split("-")[1])
        j = read_json(d / "plant-summary.json")
        ct_file = folder / f"cyclictest-{k}.txt"
        entry = {"round": k,
                 "hil_plant": None,
                 "cyclictest": parse_cyclictest_histogram(ct_file.read_text(), period_us) if ct_file.exists() else None}
        if j:
            t = j["timing"]
            entry["hil_plant"] = {**latency_us(t["wake_latency"]), "overruns": t["overruns"],
                                  "skipped": t["skipped_periods"]}
        if entry["hil_plant"] and entry["cyclictest"]:
            entry["ratio"] = {f: ratio(entry["hil_plant"][f"{f}_us"], entry["cyclictest"][f"{f}_us"])
                              for f in RATIO_FIELDS}
        rounds.append(entry)
    sweep = {}
    for d in folder.glob("sweep-*"):
        j = read_json(d / "plant-summary.json")
        sweep[int(d.name.split("-")[1])] = None if not j else {
            "cycles": j["timing"]["wake_latency"]["count"], "overruns": j["timing"]["overruns"],
            "skipped": j["timing"]["skipped_periods"], "max_us": round(j["timing"]["wake_latency"]["max_ns"] / 1000)}
    return {"wakeup": rounds, "sweep": sweep}


def load_env(folder):
    env = {"conditions": json.loads((folder / "conditions.json").read_text())}
    load_end = folder / "load_end.txt"
    if load_end.exists():
        env["conditions"]["load_end"] = load_end.read_text().split(" ", 1)[1].strip()
    if (folder / "wakeup.txt").exists():
        env["wakeup"] = parse_wakeup((folder / "wakeup.txt").read_text())
    if (folder / "sweep").is_dir():
        rows = parse_sweep(folder / "sweep")
        env["sweep"] = rows
        env["highest_zero_overrun_hz"] = {
            "rt_latency": highest_clean_rate(rows, "rt_latency", "overruns"),
            "cyclictest_no_late_wakeup": highest_clean_rate(rows, "cyclictest", "late"),
        }
    if (folder / "can_rtt.jsonl").exists():
        env["can"] = parse_can((folder / "can_rtt.jsonl").read_text())
        add_controller_cross_check(folder, env["can"])
    elif (folder / "no_can.txt").exists():
        env["can"] = {"not_run": (folder / "no_can.txt").read_text().strip()}
    if (folder / "plant").is_dir():
        env["plant"] = parse_plant(folder / "plant", env["conditions"]["rate_hz"])
        for row in env.get("sweep", []):
            row["hil_plant"] = env["plant"]["sweep"].get(row["rate_hz"])
        if env.get("sweep"):
            env["highest_zero_overrun_hz"]["hil_plant"] = highest_clean_rate(env["sweep"], "hil_plant", "overruns")
    elif (folder / "no_plant.txt").exists():
        env["plant"] = {"not_run": (folder / "no_plant.txt").read_text().strip()}
    return env


def markdown(results):
    md = []
    for name, env in results["envs"].items():
        c = env["conditions"]
        where = "User-Mode Linux guest (vcan sandbox)" if c.get("uml") else (
            "native, vcan" if c.get("vcan_sandbox") == "native" else "native host")
        md += [f"### {name}: {where}", "",
               f"{c['cpus']} CPU(s) ({c['cpu']}), kernel {c['kernel']} ({c['kernel_version']}), "
               f"load {c['load_start']} at the start, {c.get('load_end', '?')} at the end; "
               f"{c['rate_hz']} Hz, SCHED_FIFO {c['priority']}, {c['seconds']} s x {c['rounds']} round(s); "
               f"uid {c['uid']}.", ""]
        if env.get("wakeup"):
            md += ["Wake-up latency [us], rt-latency (rt::PeriodicTimer) vs cyclictest, same rate and priority:", "",
                   "| round | tool | cycles | min | avg | p50 | p99 | p99.9 | max |", "|---|---|---|---|---|---|---|---|---|"]
            for r in env["wakeup"]:
                for tool in ("cyclictest", "rt_latency"):
                    if tool in r:
                        v = r[tool]
                        md.append(f"| {r['round']} | {tool.replace('_', '-')} | "
                                  + " | ".join(fmt(v[f]) for f in WAKEUP_FIELDS) + " |")
                if "ratio" in r:
                    q = r["ratio"]
                    md.append(f"| {r['round']} | **ratio** | | | {fmt(q['avg'])} | {fmt(q['p50'])} | "
                              f"{fmt(q['p99'])} | {fmt(q['p999'])} | {fmt(q['max'])} |")
            md.append("")
        can = env.get("can")
        if can and "summary" in can:
            md += ["Bus response, IMU frame in to command out [us] (kernel receive timestamps on can_rtt's "
                   "measuring socket; median over rounds), and the ratio to can_echo:", "",
                   "| responder | rounds | answered / sent | lost | unmatched | min | mean | p50 | p99 | p99.9 | max | p50 ratio | p99 ratio | max ratio |",
                   "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
            for responder, s in can["summary"].items():
                q = s.get("ratio_to_can_echo", {})
                md.append(f"| {responder} | {s['rounds']} | {s['answered']} / {s['sent']} | {s['lost']} | "
                          f"{s['unmatched']} | {fmt(s['min_us'])} | {fmt(s['mean_us'])} | {fmt(s['p50_us'])} | "
                          f"{fmt(s['p99_us'])} | {fmt(s['p999_us'])} | {fmt(s['max_us'])} | "
                          f"{fmt(q.get('p50'))} | {fmt(q.get('p99'))} | {fmt(q.get('max'))} |")
            md.append("")
            checks = {n: s["self_reported_response"] for n, s in can["summary"].items() if "self_reported_response" in s}
            if checks:
                md += ["Cross-check: the controller's own histogram, kernel receive stamp of the IMU frame to "
                       "its send call, all rounds together (it leaves out the kernel's send path and the "
                       "loopback that can_rtt includes) [us]:", "",
                       "| responder | samples | p50 | p99 | p99.9 | max | can_rtt p50 / own p50 |", "|---|---|---|---|---|---|---|"]
                for n, c in checks.items():
                    md.append(f"| {n} | {c['count']} | {fmt(c['p50_us'])} | {fmt(c['p99_us'])} | {fmt(c['p999_us'])} | "
                              f"{fmt(c['max_us'])} | {fmt(ratio(can['summary'][n]['p50_us'], c['p50_us']))} |")
                md.append("")
        elif can:
            md += [f"Bus response: not measured here ({can['not_run']}).", ""]
        plant = env.get("plant")
        if plant and plant.get("wakeup"):
            md += ["Wake-up latency [us] of hil-plant's RT thread (real-time mode, with hil-controller; its "
                   "own LoopStats) vs cyclictest at the same rate and priority:", "",
                   "| round | tool | cycles | min | p50 | p99 | p99.9 | max | overruns |", "|---|---|---|---|---|---|---|---|---|"]
            for r in plant["wakeup"]:
                a, b = r["hil_plant"] or {}, r["cyclictest"] or {}
                md.append(f"| {r['round']} | cyclictest | {fmt(b.get('cycles'))} | {fmt(b.get('min_us'))} | {fmt(b.get('p50_us'))} | "
                          f"{fmt(b.get('p99_us'))} | {fmt(b.get('p999_us'))} | {fmt(b.get('max_us'))} | late {fmt(b.get('late'))} |")
                md.append(f"| {r['round']} | hil-plant | {fmt(a.get('count'))} | {fmt(a.get('min_us'))} | {fmt(a.get('p50_us'))} | "
                          f"{fmt(a.get('p99_us'))} | {fmt(a.get('p999_us'))} | {fmt(a.get('max_us'))} | {fmt(a.get('overruns'))} |")
                if "ratio" in r:
                    q = r["ratio"]
                    md.append(f"| {r['round']} | **ratio** | | | {fmt(q['p50'])} | {fmt(q['p99'])} | {fmt(q['p999'])} | {fmt(q['max'])} | |")
            md.append("")
        elif plant:
            md += [f"hil-plant wake-up latency: not measured ({plant['not_run']}).", ""]
        if env.get("sweep"):
            md += ["Overrun sweep, rt-latency vs cyclictest at the same rate, all rounds added up (late = "
                   "wake-ups at least one period late; p99 and max: the worst round):", "",
                   "| rate [Hz] | period [us] | rt-latency cycles | overruns | skipped | p99 [us] | max [us] | cyclictest cycles | late | p99 [us] | max [us] | overruns / late |",
                   "|---|---|---|---|---|---|---|---|---|---|---|---|"]
            for r in env["sweep"]:
                a, b = r["rt_latency"] or {}, r["cyclictest"] or {}
                md.append(f"| {r['rate_hz']} | {r['period_us']} | {fmt(a.get('cycles'))} | {fmt(a.get('overruns'))} | "
                          f"{fmt(a.get('skipped'))} | {fmt(a.get('p99_us'))} | {fmt(a.get('max_us'))} | "
                          f"{fmt(b.get('cycles'))} | {fmt(b.get('late'))} | {fmt(b.get('p99_us'))} | {fmt(b.get('max_us'))} | "
                          f"{fmt(r['overruns_to_late'])} |")
            plant_rows = [(r["rate_hz"], r.get("hil_plant")) for r in env["sweep"] if "hil_plant" in r]
            if plant_rows:
                md += ["", "hil-plant with hil-controller at the same rates (real-time mode, torque actuation):", "",
                       "| rate [Hz] | plant cycles | overruns | skipped | max wake-up [us] |", "|---|---|---|---|---|"]
                for rate_hz, v in plant_rows:
                    v = v or {}
                    md.append(f"| {rate_hz} | {fmt(v.get('cycles'))} | {fmt(v.get('overruns'))} | {fmt(v.get('skipped'))} | {fmt(v.get('max_us'))} |")
            h = env["highest_zero_overrun_hz"]
            def rate(v):
                return f"{v} Hz" if v else f"none (not even {env['sweep'][0]['rate_hz']} Hz)"
            md += ["", f"Highest rate with zero overruns: rt-latency **{rate(h['rt_latency'])}**; "
                   f"cyclictest with no wake-up a period late: {rate(h['cyclictest_no_late_wakeup'])}"
                   + (f"; hil-plant: **{rate(h['hil_plant'])}**" if "hil_plant" in h else "") + ".", ""]
    return "\n".join(md)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = Path(argv[1])
    envs = {d.name: load_env(d) for d in sorted(run.iterdir()) if (d / "conditions.json").exists()}
    if not envs:
        print(f"bench_report.py: no environment folder with conditions.json in {run}", file=sys.stderr)
        return 1
    results = {"run": run.name, "envs": envs}
    (run / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    md = markdown(results)
    (run / "results.md").write_text(md + "\n")
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
