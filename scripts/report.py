#!/usr/bin/python3
"""report.html of a run folder or a campaign folder: one self-contained page (images embedded as
base64, no script, nothing fetched from the network).

    /usr/bin/python3 scripts/report.py DIR [--bus BUS_DIR] [--offline OFFLINE_DIR] [--out FILE]

DIR is one of
  - a hil-sim run folder (log.csv, metrics.json): the verdict table, the metrics, the paper's
    Figs. 4-10; with --bus BUS_DIR also the bus run's verdicts beside them, the two runs overlaid
    with their difference, and the bus run's own sections (below);
  - a hil-run folder (metrics.json with a "hil" part, controller.csv, plant.csv, the summaries):
    the same, and latency histograms (wake-up, IMU-in to command-out), overruns and failsafe
    events on the time axis, bus load, DDS counts, ESC telemetry (esc actuation); with --offline
    OFFLINE_DIR the overlay against the offline run;
  - a scripts/run folder (offline/ and hil/ inside): both, the report in DIR/report.html;
  - a campaign folder (campaign.csv, campaign.json, summary.json): pass rate, the plots, the
    worst cases, the points that did not pass, the bus subset (hil.csv) if any.
A section appears only when its data exists. Writes DIR/report.html (or FILE) and prints its
path. Figures name the scenario, never a path of this machine. Needs matplotlib and numpy.
"""

import argparse
import base64
import csv
import html
import io
import json
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402

AXES = ("x", "y", "z")
CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #f0f0f0; }
.pass { background: #d9f2d9; } .fail, .incomplete, .error { background: #f8d0d0; }
.na { color: #777; background: #f4f4f4; }
.status { display: inline-block; padding: 0.2em 0.8em; font-weight: bold; border-radius: 4px; }
img { max-width: 100%; border: 1px solid #eee; margin: 0.3em 0; }
.grid { display: grid; grid-template-columns: 1fr 1fr; gap: 0.5em; }
.note { color: #555; font-size: 0.9em; }
"""


def esc(text):
    return html.escape(str(text))


def png_of(fig, dpi=90):
    buf = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def img(b64, alt):
    return f'<img alt="{esc(alt)}" src="data:image/png;base64,{b64}">'


def img_file(path, alt):
    with open(path, "rb") as f:
        return img(base64.b64encode(f.read()).decode("ascii"), alt)


def read_json(path):
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def status_badge(status):
    cls = {"pass": "pass", "fail": "fail", "incomplete": "incomplete"}.get(status, "error")
    return f'<span class="status {cls}">{esc(status)}</span>'


def fmt(v, unit=""):
    if v is None:
        return "-"
    if isinstance(v, (int, float)) and float(v).is_integer() and abs(v) < 1e15:
        text = f"{int(v)}"
    elif isinstance(v, (int, float)):
        text = f"{v:.4g}"
    else:
        text = str(v)
    return text + (f" {unit}" if unit else "")


class Run:
    """A run folder: its metrics.json, log.csv, and for a bus run the two programs' files."""

    def __init__(self, path):
        self.path = path
        self.metrics = read_json(os.path.join(path, "metrics.json"))
        if self.metrics is None:
            raise ValueError(f"{path}: no metrics.json (not a run folder)")
        self.bus = "hil" in self.metrics
        self.kind = "bus run (hil-run)" if self.bus else "offline run (hil-sim)"
        self.label = "bus" if self.bus else "offline"
        self.verdict = self.metrics.get("verdict")
        self._log = None
        self.controller = read_json(os.path.join(path, "controller-summary.json"))
        self.plant = read_json(os.path.join(path, "plant-summary.json"))

    def log(self):
        if self._log is None:
            p = os.path.join(self.path, "log.csv")
            self._log = plot_run.read_log(p) if os.path.isfile(p) else ({}, {})
        return self._log

    def csv(self, name):
        p = os.path.join(self.path, name)
        return plot_run.read_log(p)[0] if os.path.isfile(p) else None


def verdict_section(runs):
    judged = [r for r in runs if r.verdict]
    if not judged:
        return ('<h2>Verdict</h2><p class="note">No verdict in metrics.json (a folder written before '
                'criteria existed, or by a program that does not judge yet).</p>')
    names = []
    for r in judged:
        for c in r.verdict["criteria"]:
            if c["name"] not in names:
                names.append(c["name"])
    head = "<tr><th>criterion</th><th>threshold</th>" + "".join(
        f"<th>{esc(r.label)} value</th><th>{esc(r.label)}</th>" for r in judged) + "</tr>"
    rows = []
    for name in names:
        cells, threshold = [], ""
        for r in judged:
            c = next((c for c in r.verdict["criteria"] if c["name"] == name), None)
            if c is None:
                cells.append('<td class="na">-</td><td class="na">-</td>')
                continue
            bounds = []
            if "min" in c:
                bounds.append(f">= {fmt(c['min'])}")
            if "max" in c:
                bounds.append(f"<= {fmt(c['max'])}")
            threshold = threshold or ", ".join(bounds)
            axis = f" ({c['value_axis']})" if c.get("value_axis") else ""
            value = fmt(c.get("value"), c.get("unit", "")) + axis
            cls = {"pass": "pass", "fail": "fail"}.get(c["outcome"], "na")
            cells.append(f'<td class="{cls}" title="{esc(c["message"])}">{esc(value)}</td>'
                         f'<td class="{cls}">{esc(c["outcome"])}</td>')
        rows.append(f"<tr><td>{esc(name)}</td><td>{esc(threshold)}</td>{''.join(cells)}</tr>")
    badges = " ".join(f"{esc(r.label)}: {status_badge(r.verdict['status'])}" for r in judged)
    return (f"<h2>Verdict</h2><p>{badges}</p><table>{head}{''.join(rows)}</table>"
            '<p class="note">n/a: a bus-only criterion on an offline run (measured by hil-run). '
            "A run that did not complete never passes.</p>")


METRIC_ROWS = [
    ("gamma_over_bar_max", "max |Gamma_i| / Gamma_bar_i (whole run)", ""),
    ("q_err_v.max", "max |q~_v,i|", ""),
    ("q_err_v.rms", "RMS |q~_v,i|", ""),
    ("w_e_rad_s.max", "max |w_e,i|", "rad/s"),
    ("w_e_rad_s.rms", "RMS |w_e,i|", "rad/s"),
    ("xi_err_Nm.max", "max |xi_hat_i - xi_i|", "N m"),
    ("xi_err_max_over_xi_max", "max |xi_hat - xi| / max |xi|", ""),
]


def metric_value(metrics, key):
    node = metrics
    for part in key.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def metrics_section(runs):
    head = "<tr><th>metric (after the settling time)</th>" + "".join(
        f"<th>{esc(r.label)} x / y / z</th>" for r in runs) + "</tr>"
    rows = []
    for key, label, unit in METRIC_ROWS:
        cells = []
        for r in runs:
            v = metric_value(r.metrics.get("metrics", {}), key)
            cells.append("<td>" + (" / ".join(fmt(x) for x in v) + (f" {unit}" if unit else "")
                                   if isinstance(v, list) else "-") + "</td>")
        rows.append(f"<tr><td>{esc(label)}</td>{''.join(cells)}</tr>")
    return f"<h2>Metrics</h2><table>{head}{''.join(rows)}</table>"


def paper_figures(run):
    log, units = run.log()
    if not log:
        return ""
    with tempfile.TemporaryDirectory() as tmp:
        plotter = plot_run.Plotter(log, units, run.metrics, tmp, 80,
                                   plot_run.run_title(run.metrics, run.path))
        plotter.all()
        imgs = [img_file(p, os.path.basename(p)) for p in plotter.written]
    return (f"<h2>The paper's Figs. 4-10 ({esc(run.label)} run)</h2>"
            '<p class="note">The grey band is the settling time the metrics leave out.</p>'
            f'<div class="grid">{"".join(imgs)}</div>')


def overlay_section(offline, bus):
    a, _ = offline.log()
    b, _ = bus.log()
    if not a or not b:
        return ""
    t = a["t"]
    parts = []
    for prefix, symbol, unit in (("q_DB", "q~", ""), ("w_e_B", "w_e", "rad/s"),
                                 ("gamma_B", "Gamma", "N m")):
        fig, axes = plt.subplots(3, 2, sharex=True, figsize=(10, 6.5))
        fig.suptitle(f"offline (hil-sim) and bus (hil-run) runs of scenario "
                     f"{offline.metrics.get('scenario', '?')}: {symbol}, and bus - offline",
                     fontsize=10)
        for i, c in enumerate(AXES):
            col = f"{prefix}.{c}"
            if col not in a or col not in b:
                continue
            on_a = np.interp(b["t"], t, a[col])
            axes[i][0].plot(t, a[col], linewidth=0.8, label="offline")
            axes[i][0].plot(b["t"], b[col], "--", linewidth=0.8, label="bus")
            axes[i][0].set_ylabel(f"{symbol}_{c}" + (f" [{unit}]" if unit else ""))
            axes[i][1].plot(b["t"], b[col] - on_a, linewidth=0.8, color="tab:red")
            axes[i][1].set_ylabel(f"diff {c}")
            for ax in axes[i]:
                ax.grid(True, linewidth=0.3)
        axes[0][0].legend(fontsize=8)
        axes[-1][0].set_xlabel("t [s]")
        axes[-1][1].set_xlabel("t [s]")
        parts.append(img(png_of(fig), f"overlay {prefix}"))
    n = min(len(a["t"]), len(b["t"]))
    return ("<h2>Offline and bus runs overlaid</h2>"
            f'<p class="note">{len(a["t"])} offline rows, {len(b["t"])} bus rows (joined samples); '
            f"the difference is the bus row minus the offline run at the same time.</p>"
            + "".join(parts) if n else "")


def latency_section(run):
    c = run.csv("controller.csv")
    if c is None or "rx" not in c or "woke" not in c or "sent" not in c:
        return ""
    ok = (c["sent"] > 0) & (c["rx"] > 0)
    wake = (c["woke"][ok] - c["rx"][ok]) * 1e-6
    response = (c["sent"][ok] - c["rx"][ok]) * 1e-6
    if len(wake) == 0:
        return ""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, data, what in ((axes[0], wake, "wake-up: kernel receive to thread running"),
                           (axes[1], response, "IMU-in to command-out")):
        ax.hist(data, bins=80, color="tab:blue")
        ax.set_yscale("log")
        ax.set_xlabel("ms")
        ax.set_title(f"{what}\np50 {np.percentile(data, 50):.3f} ms, p99 "
                     f"{np.percentile(data, 99):.3f} ms, max {data.max():.3f} ms", fontsize=9)
        ax.grid(True, linewidth=0.3)
    fig.suptitle(f"controller latency, scenario {run.metrics.get('scenario', '?')}", fontsize=10)
    return "<h2>Latency (hil-controller)</h2>" + img(png_of(fig), "latency histograms")


def events_section(run):
    c = run.csv("controller.csv")
    p = run.csv("plant.csv")
    if c is None and p is None:
        return ""
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(10, 5.5))
    if c is not None and "failsafe" in c:
        axes[0].step(c["t"], c["failsafe"], where="post", linewidth=0.9)
        axes[0].set_ylabel("failsafe state")
    if c is not None and "overruns" in c:
        axes[1].plot(c["t"], c["overruns"], label="controller (cumulative)")
    if p is not None and "skipped_periods" in p:
        axes[1].plot(p["t"], np.cumsum(p["skipped_periods"] > 0), label="plant overruns (cumulative)")
    axes[1].set_ylabel("overruns")
    axes[1].legend(fontsize=8)
    if c is not None and "lost_samples" in c:
        axes[2].plot(c["t"], c["lost_samples"], color="tab:red")
    axes[2].set_ylabel("lost samples")
    axes[2].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, linewidth=0.3)
    fig.suptitle(f"overruns and failsafe events, scenario {run.metrics.get('scenario', '?')}",
                 fontsize=10)
    rows = ""
    # Event times are the host's CLOCK_MONOTONIC; the log's first wake-up is the run's start.
    start_ns = float(c["woke"][0]) if c is not None and "woke" in c and len(c["woke"]) else 0.0
    for e in (run.controller or {}).get("failsafe", {}).get("events", []):
        since = (e.get("time_ns", 0) - start_ns) * 1e-9
        rows += (f"<tr><td>{since:.3f}</td><td>{esc(e.get('from'))}</td>"
                 f"<td>{esc(e.get('to'))}</td><td>{esc(e.get('reason'))}</td></tr>")
    table = ("<table><tr><th>wall time since the first sample [s]</th><th>from</th><th>to</th>"
             f"<th>reason</th></tr>{rows}</table>" if rows else "")
    return "<h2>Overruns and failsafe events</h2>" + img(png_of(fig), "events") + table


def bus_section(run):
    if not run.controller and not run.plant:
        return ""
    rows = ""
    # A classic frame with 8 data bytes is at most 135 bits with stuffing: the load estimate.
    for who, s in (("hil-controller", run.controller), ("hil-plant", run.plant)):
        if not s:
            continue
        b = s.get("bus", {})
        wall = s.get("wall_time_s", 0) or 0
        rate = (b.get("sent", 0) / wall) if wall > 0 else 0
        rows += (f"<tr><td>{who}</td><td>{fmt(b.get('sent'))}</td><td>{fmt(b.get('received'))}</td>"
                 f"<td>{fmt(b.get('rejected_frames'))}</td><td>{fmt(b.get('kernel_rx_drops'))}</td>"
                 f"<td>{fmt(b.get('send_dropped'))}</td><td>{rate:.0f}</td>"
                 f"<td>{100 * rate * 135 / 1e6:.1f} %</td></tr>")
    return ("<h2>Bus load</h2><table><tr><th>node</th><th>sent</th><th>received</th>"
            "<th>rejected</th><th>kernel drops</th><th>send drops</th><th>sent frames/s</th>"
            f"<th>its load at 1 Mbit/s (at most)</th></tr>{rows}</table>"
            '<p class="note">Load: sent frames per second of wall time x 135 bits (a classic '
            "8-byte frame with worst-case stuffing) at 1 Mbit/s; an upper estimate.</p>")


def dds_section(run):
    rows = ""
    for who, s in (("hil-controller", run.controller), ("hil-plant", run.plant)):
        d = (s or {}).get("dds")
        if not d:
            continue
        flat = {k: v for k, v in d.items() if not isinstance(v, (dict, list))}
        for k, v in d.items():
            if isinstance(v, dict):
                flat.update({f"{k}.{kk}": vv for kk, vv in v.items() if not isinstance(vv, (dict, list))})
        rows += "".join(f"<tr><td>{who}</td><td>{esc(k)}</td><td>{esc(fmt(v))}</td></tr>"
                        for k, v in flat.items())
    if not rows:
        return ""
    return ("<h2>DDS</h2><table><tr><th>node</th><th>counter</th><th>value</th></tr>"
            f"{rows}</table>")


def esc_section(run):
    p = run.csv("plant.csv")
    if p is None or "motor_speed.0" not in p or not np.any(p["motor_speed.0"]):
        return ""
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(10, 4.5))
    for i in range(4):
        if f"motor_speed.{i}" in p:
            axes[0].plot(p["t"], p[f"motor_speed.{i}"], linewidth=0.8, label=f"ESC {i}")
        if f"esc_applied.{i}" in p:
            axes[1].plot(p["t"], p[f"esc_applied.{i}"], linewidth=0.8, label=f"ESC {i}")
    axes[0].set_ylabel("motor speed [rad/s]")
    axes[1].set_ylabel("RawCommand applied")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize=8, ncol=4)
    for ax in axes:
        ax.grid(True, linewidth=0.3)
    fig.suptitle(f"ESC telemetry (plant), scenario {run.metrics.get('scenario', '?')}", fontsize=10)
    rows = "".join(f"<tr><td>{e.get('index')}</td><td>{fmt(e.get('commands'))}</td>"
                   f"<td>{fmt(e.get('timeouts'))}</td><td>{fmt(e.get('arms'))}</td>"
                   f"<td>{fmt(e.get('disarms'))}</td></tr>" for e in (run.plant or {}).get("escs", []))
    table = ("<table><tr><th>ESC</th><th>commands</th><th>timeouts</th><th>arms</th><th>disarms</th>"
             f"</tr>{rows}</table>" if rows else "")
    return "<h2>ESC telemetry</h2>" + img(png_of(fig), "ESC telemetry") + table


def page(title, body):
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{esc(title)}</title>'
            f"<style>{CSS}</style></head><body>{body}</body></html>\n")


def run_report(primary, other):
    runs = [primary] + ([other] if other else [])
    offline = next((r for r in runs if not r.bus), None)
    bus = next((r for r in runs if r.bus), None)
    m = primary.metrics
    title = f"scenario {m.get('scenario', '?')}"
    head = (f"<h1>{esc(title)}: " + ", ".join(r.kind for r in runs) + "</h1>"
            f"<p>source {esc(os.path.basename(m.get('source', '')))}, seed {esc(m.get('seed'))}, "
            f"{fmt(m.get('duration_s'))} s at {fmt(m.get('control_rate_hz'))} Hz, "
            f"{esc(m.get('actuation'))} actuation</p>")
    body = [head, verdict_section(runs), metrics_section(runs), paper_figures(primary)]
    if offline and bus:
        body.append(overlay_section(offline, bus))
    if bus:
        for section in (latency_section, events_section, bus_section, dds_section, esc_section):
            body.append(section(bus))
    return page(title, "".join(body))


def campaign_report(d):
    manifest = read_json(os.path.join(d, "campaign.json")) or {}
    summary = read_json(os.path.join(d, "summary.json")) or {}
    title = f"campaign {manifest.get('campaign', '?')}"
    body = [f"<h1>{esc(title)}</h1><p>{esc(manifest.get('description', ''))}</p>"
            f"<p>scenario {esc(manifest.get('scenario'))}, {fmt(summary.get('points'))} points "
            f"(shard {esc(summary.get('shard'))}): {fmt(summary.get('passed'))} passed, "
            f"{fmt(summary.get('failed'))} failed, {fmt(summary.get('incomplete'))} incomplete, "
            f"{fmt(summary.get('errors'))} errors; pass rate "
            f"{100 * summary.get('pass_rate', 0):.1f} %</p>"]
    pngs = [p for p in ("campaign_verdict.png", "campaign_worst.png")
            if os.path.isfile(os.path.join(d, p))]
    if pngs:
        body.append("<h2>Plots</h2>" + "".join(img_file(os.path.join(d, p), p) for p in pngs))
    rows = "".join(
        f"<tr><td>{esc(k)}</td><td>{esc(fmt(w.get('value')) if w.get('value') is not None else 'NaN')}"
        f"</td><td>#{w.get('index')}</td><td>"
        + esc(", ".join(f"{pk}={pv}" for pk, pv in w.get("parameters", {}).items())) + "</td></tr>"
        for k, w in summary.get("worst", {}).items())
    body.append("<h2>Worst case of each metric</h2><table><tr><th>metric</th><th>value</th>"
                f"<th>point</th><th>parameters</th></tr>{rows}</table>")
    fails = "".join(
        f"<tr class=\"{esc(f['verdict'])}\"><td>#{f['index']}</td><td>"
        + esc(", ".join(f"{pk}={pv}" for pk, pv in f["parameters"].items()))
        + f"</td><td>{esc(f['verdict'])}</td><td>{esc(f['error'] or f['failed_criteria'])}</td></tr>"
        for f in summary.get("failures", []))
    if fails:
        body.append("<h2>Points that did not pass</h2><table><tr><th>point</th><th>parameters</th>"
                    f"<th>verdict</th><th>why</th></tr>{fails}</table>")
    hil = os.path.join(d, "hil.csv")
    if os.path.isfile(hil):
        with open(hil, encoding="utf-8", newline="") as f:
            table = list(csv.reader(f))
        if table:
            head = "".join(f"<th>{esc(h)}</th>" for h in table[0])
            cells = "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in r) + "</tr>" for r in table[1:])
            body.append(f"<h2>Points on the bus (hil-run)</h2><table><tr>{head}</tr>{cells}</table>")
    return page(title, "".join(body))


def main(argv):
    ap = argparse.ArgumentParser(description="Writes report.html for a run or campaign folder.")
    ap.add_argument("dir")
    ap.add_argument("--bus", help="a hil-run folder of the same scenario, to compare with")
    ap.add_argument("--offline", help="a hil-sim folder of the same scenario, to compare with")
    ap.add_argument("--out", help="the page (default DIR/report.html)")
    a = ap.parse_args(argv)
    out = a.out or os.path.join(a.dir, "report.html")
    try:
        if os.path.isfile(os.path.join(a.dir, "campaign.csv")):
            text = campaign_report(a.dir)
        elif (os.path.isfile(os.path.join(a.dir, "offline", "metrics.json"))
              and not os.path.isfile(os.path.join(a.dir, "metrics.json"))):
            hil = os.path.join(a.dir, "hil")
            other = Run(hil) if os.path.isfile(os.path.join(hil, "metrics.json")) else None
            text = run_report(Run(os.path.join(a.dir, "offline")), other)
        else:
            other = Run(a.bus) if a.bus else Run(a.offline) if a.offline else None
            text = run_report(Run(a.dir), other)
    except (OSError, ValueError, KeyError) as e:
        print(f"report.py: error: {e}", file=sys.stderr)
        return 2
    tmp = out + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
