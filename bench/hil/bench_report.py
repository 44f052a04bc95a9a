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
    rank, seen, p99 = -(-99 * total // 100), 0, stats["Max Latencies"]
    for us in sorted(bins):
        seen += bins[us]
        if seen >= rank:
            p99 = us
            break
    return {"cycles": total, "min_us": stats.get("Min Latencies"), "avg_us": stats.get("Avg Latencies"),
            "p99_us": p99, "max_us": stats["Max Latencies"], "late": late}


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
    elif (folder / "no_can.txt").exists():
        env["can"] = {"not_run": (folder / "no_can.txt").read_text().strip()}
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
        elif can:
            md += [f"Bus response: not measured here ({can['not_run']}).", ""]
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
            h = env["highest_zero_overrun_hz"]
            def rate(v):
                return f"{v} Hz" if v else f"none (not even {env['sweep'][0]['rate_hz']} Hz)"
            md += ["", f"Highest rate with zero overruns: rt-latency **{rate(h['rt_latency'])}**; "
                   f"cyclictest with no wake-up a period late: {rate(h['cyclictest_no_late_wakeup'])}.", ""]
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
