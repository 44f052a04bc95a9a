#!/usr/bin/python3
"""Plots a campaign folder (hil-campaign --out DIR): pass/fail and the worst metric over two
parameters.

    /usr/bin/python3 scripts/plot_campaign.py DIR [--x NAME] [--y NAME] [--metric NAME] [--dpi N]

Reads DIR/campaign.csv and DIR/campaign.json (its "plot": x, y, metric; the options override it)
and writes
    DIR/campaign_verdict.png   each point at (x, y): passed, failed, incomplete, error
    DIR/campaign_worst.png     each point at (x, y) coloured by the metric's worst axis; the worst
                               point of the campaign marked
With one parameter the y axis is the metric. Needs matplotlib (Debian python3-matplotlib).
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {  # verdict: (marker, colour, label)
    "pass": ("o", "tab:green", "pass"),
    "fail": ("x", "tab:red", "fail"),
    "incomplete": ("s", "tab:orange", "incomplete"),
    "error": ("D", "black", "error (did not run)"),
}


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def worst(row, metric):
    values = [number(v) for k, v in row.items()
              if (k == metric or (k.startswith(metric + ".") and len(k) == len(metric) + 2)) and v != ""]
    if not values:
        return math.nan
    if any(math.isnan(v) for v in values):
        return math.inf  # a diverged run: the worst there is
    return max(values)


def main(argv):
    ap = argparse.ArgumentParser(description="Plots a campaign folder (pass/fail, worst metric).")
    ap.add_argument("dir")
    ap.add_argument("--x")
    ap.add_argument("--y")
    ap.add_argument("--metric")
    ap.add_argument("--dpi", type=int, default=100)
    a = ap.parse_args(argv)
    try:
        with open(os.path.join(a.dir, "campaign.json"), encoding="utf-8") as f:
            manifest = json.load(f)
        with open(os.path.join(a.dir, "campaign.csv"), encoding="utf-8", newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError) as e:
        print(f"plot_campaign.py: error: {e}", file=sys.stderr)
        return 2
    plot = manifest.get("plot", {})
    params = manifest.get("parameters", [])
    x = a.x or plot.get("x") or params[0]
    y = a.y or plot.get("y") or ""
    metric = a.metric or plot.get("metric") or "q_err_v.max"
    for name in (x, y):
        if name and name not in params:
            print(f"plot_campaign.py: error: '{name}' is not a parameter ({', '.join(params)})",
                  file=sys.stderr)
            return 2
    title = f"campaign {manifest.get('campaign', '?')} (scenario {manifest.get('scenario', '?')})"
    ys = (lambda r: number(r[y])) if y else (lambda r: worst(r, metric))
    ylabel = y if y else f"worst {metric}"

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    for verdict, (marker, colour, label) in STYLE.items():
        pts = [r for r in rows if r["verdict"] == verdict]
        if pts:
            ax.scatter([number(r[x]) for r in pts], [ys(r) for r in pts], marker=marker,
                       c=colour, label=f"{label} ({len(pts)})", s=36)
    ax.set_xlabel(x)
    ax.set_ylabel(ylabel)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8)
    passed = sum(r["verdict"] == "pass" for r in rows)
    ax.set_title(f"{title}\nverdict of each point: {passed} of {len(rows)} passed", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "campaign_verdict.png"), dpi=a.dpi,
                metadata={"Software": None})
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    ran = [r for r in rows if r["verdict"] != "error"]
    values = [worst(r, metric) for r in ran]
    finite = [v for v in values if math.isfinite(v)]
    if ran:
        sc = ax.scatter([number(r[x]) for r in ran], [ys(r) for r in ran],
                        c=[v if math.isfinite(v) else (max(finite) if finite else 0) for v in values],
                        cmap="viridis", s=40)
        fig.colorbar(sc, ax=ax, label=f"{metric}, worst axis")
        i = max(range(len(ran)), key=lambda k: values[k] if not math.isnan(values[k]) else -math.inf)
        ax.scatter([number(ran[i][x])], [ys(ran[i])], s=160, facecolors="none", edgecolors="red",
                   label=f"worst: #{ran[i]['index']} ({values[i]:.4g})")
        ax.legend(fontsize=8)
    ax.set_xlabel(x)
    ax.set_ylabel(ylabel)
    ax.grid(True, linewidth=0.3)
    ax.set_title(f"{title}\nworst axis of {metric} at each point", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(a.dir, "campaign_worst.png"), dpi=a.dpi, metadata={"Software": None})
    plt.close(fig)
    print(os.path.join(a.dir, "campaign_verdict.png"))
    print(os.path.join(a.dir, "campaign_worst.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
