#!/usr/bin/python3
"""Plots several hil-sim run directories against each other: the attitude error and the torque.

    /usr/bin/python3 scripts/plot_compare.py OUT.png DIR=LABEL [DIR=LABEL ...] [--from S] [--to S]
        [--ylim-q LO HI] [--title TEXT] [--dpi N]

For each DIR (a hil-sim --out directory) it reads DIR/log.csv and DIR/metrics.json and draws,
against time: |q~_v| (the norm of the vector part of the attitude error, eq 3, log scale), and
Gamma_x / Gamma_bar_x (the law's torque over its bound, eq 10-11). The grey band is the settling
time the metrics leave out. Needs matplotlib and numpy (Debian: python3-matplotlib,
python3-numpy; use /usr/bin/python3).
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_columns(path, names):
    """The named columns (names without their [unit]) of a log.csv, as arrays."""
    with open(path, encoding="ascii") as f:
        header = [h.split("[")[0] for h in f.readline().rstrip("\n").split(",")]
    missing = [n for n in names if n not in header]
    if missing:
        raise ValueError(f"{path}: no column {', '.join(missing)}")
    idx = [header.index(n) for n in names]
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=idx, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", help="the PNG to write")
    p.add_argument("runs", nargs="+", help="DIR=LABEL, a hil-sim run directory and its legend")
    p.add_argument("--from", dest="t0", type=float, default=0.0, help="first time shown [s]")
    p.add_argument("--to", dest="t1", type=float, default=None, help="last time shown [s]")
    p.add_argument("--ylim-q", type=float, nargs=2, default=None, metavar=("LO", "HI"),
                   help="limits of the |q~_v| axis")
    p.add_argument("--title", default="", help="the figure's title")
    p.add_argument("--dpi", type=int, default=90)
    a = p.parse_args(argv)

    fig, (ax_q, ax_g) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    settle = None
    for spec in a.runs:
        if "=" not in spec:
            p.error(f"expected DIR=LABEL, got '{spec}'")
        d, label = spec.split("=", 1)
        try:
            with open(os.path.join(d, "metrics.json"), encoding="utf-8") as f:
                m = json.load(f)["metrics"]
            c = read_columns(os.path.join(d, "log.csv"),
                             ["t", "q_DB.x", "q_DB.y", "q_DB.z", "gamma_B.x"])
        except (OSError, ValueError, KeyError) as e:
            print(f"plot_compare: error: {e}", file=sys.stderr)
            return 1
        settle = m["settle_time_s"]
        t = c["t"]
        keep = (t >= a.t0) & (t <= (a.t1 if a.t1 is not None else t[-1]))
        qv = np.sqrt(c["q_DB.x"] ** 2 + c["q_DB.y"] ** 2 + c["q_DB.z"] ** 2)
        ax_q.semilogy(t[keep], np.maximum(qv[keep], 1e-7), lw=0.8, label=label)
        ax_g.plot(t[keep], c["gamma_B.x"][keep] / m["gamma_bar_Nm"][0], lw=0.8, label=label)
    for ax in (ax_q, ax_g):
        if settle and settle > a.t0:
            ax.axvspan(a.t0, settle, color="0.9", zorder=0)
        ax.grid(True, which="major", lw=0.3)
    ax_q.set_ylabel("|q~_v|")
    if a.ylim_q:
        ax_q.set_ylim(*a.ylim_q)
    ax_g.set_ylabel("Gamma_x / Gamma_bar_x")
    ax_g.set_ylim(-1.05, 1.05)
    ax_g.set_xlabel("t [s]")
    ax_q.legend(loc="upper right", fontsize=8)
    if a.title:
        ax_q.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=a.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
