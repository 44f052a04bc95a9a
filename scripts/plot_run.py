#!/usr/bin/python3
"""Plots a hil-sim run directory as the paper's Figs. 4 to 10.

    /usr/bin/python3 scripts/plot_run.py DIR [--out OUTDIR] [--dpi N]

Reads DIR/log.csv (one row per control step, a header row "name[unit]") and DIR/metrics.json
(Gamma_bar, the settling time), and writes into OUTDIR (default DIR):

    fig04_disturbance.png       true lumped disturbance xi, its estimate xi_hat, external torque
    fig05_estimation_error.png  xi_hat - xi
    fig06_angular_velocity.png  w_d and w
    fig07_rate_error.png        w_e
    fig08_attitude.png          q_d and q
    fig09_torque.png            Gamma with its bounds +-Gamma_bar
    fig10_attitude_error.png    q~

The grey band is the settling time the metrics leave out. Needs matplotlib and numpy (Debian:
python3-matplotlib, python3-numpy; use /usr/bin/python3).
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = ("x", "y", "z")
QUAT = ("w", "x", "y", "z")
QUAT_LABEL = ("0", "1", "2", "3")


def read_log(path):
    """Returns {column name without unit: array}, {name: unit}."""
    with open(path, encoding="ascii") as f:
        header = f.readline().rstrip("\n").split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {len(header)} header columns but {data.shape[1]} data columns")
    columns, units = {}, {}
    for i, col in enumerate(header):
        name, _, unit = col.partition("[")
        columns[name] = data[:, i]
        units[name] = unit.rstrip("]")
    return columns, units


def unit_label(unit):
    return "" if unit in ("", "1") else f" [{unit}]"


class Plotter:
    def __init__(self, log, units, metrics, out_dir, dpi, title):
        self.log, self.units, self.metrics = log, units, metrics
        self.out_dir, self.dpi, self.title = out_dir, dpi, title
        self.t = log["t"]
        self.settle = metrics.get("metrics", {}).get("settle_time_s", 0.0)
        self.written = []

    def figure(self, rows, caption):
        fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(8.0, 1.9 * rows + 0.9))
        fig.suptitle(f"{caption}\n{self.title}", fontsize=10)
        for ax in axes:
            ax.grid(True, linewidth=0.3)
            if self.settle > 0.0:
                ax.axvspan(self.t[0], self.settle, color="0.92", zorder=0)
        axes[-1].set_xlabel("t [s]")
        return fig, axes

    def save(self, fig, name):
        fig.tight_layout()
        path = os.path.join(self.out_dir, name)
        fig.savefig(path, dpi=self.dpi)
        plt.close(fig)
        self.written.append(path)

    def ylabel(self, ax, symbol, column):
        ax.set_ylabel(symbol + unit_label(self.units[column]))

    def vector_figure(self, name, caption, curves, symbol_of_axis):
        """curves: list of (column prefix, legend label, style); one subplot per axis."""
        fig, axes = self.figure(3, caption)
        for i, (ax, c) in enumerate(zip(axes, AXES)):
            for prefix, label, style in curves:
                ax.plot(self.t, self.log[f"{prefix}.{c}"], style, linewidth=0.9, label=label)
            self.ylabel(ax, symbol_of_axis(i), f"{curves[0][0]}.{c}")
        axes[0].legend(loc="upper right", fontsize=8, ncol=len(curves))
        self.save(fig, name)

    def all(self):
        log = self.log
        self.vector_figure(
            "fig04_disturbance.png",
            "Fig. 4: disturbance xi (true lumped, eq 7), its ESO estimate xi_hat, external torque",
            [("xi_B", "xi", "-"), ("xi_hat_B", "xi_hat", "--"), ("tau_ext_B", "external", ":")],
            lambda i: f"xi_{i + 1}",
        )
        fig, axes = self.figure(3, "Fig. 5: disturbance estimation error xi_hat - xi")
        for i, (ax, c) in enumerate(zip(axes, AXES)):
            ax.plot(self.t, log[f"xi_hat_B.{c}"] - log[f"xi_B.{c}"], linewidth=0.9)
            self.ylabel(ax, f"xi~_{i + 1}", f"xi_B.{c}")
        self.save(fig, "fig05_estimation_error.png")
        self.vector_figure(
            "fig06_angular_velocity.png",
            "Fig. 6: desired angular velocity w_d (in D) and angular velocity w (in B)",
            [("w_d_D", "w_d", "--"), ("w_WB_B", "w", "-")],
            lambda i: f"w_{i + 1}",
        )
        self.vector_figure(
            "fig07_rate_error.png",
            "Fig. 7: angular velocity error w_e (eq 5)",
            [("w_e_B", "w_e", "-")],
            lambda i: f"w_e{i + 1}",
        )
        fig, axes = self.figure(4, "Fig. 8: desired attitude q_d and attitude q")
        for ax, c, k in zip(axes, QUAT, QUAT_LABEL):
            ax.plot(self.t, log[f"q_WD.{c}"], "--", linewidth=0.9, label="q_d")
            ax.plot(self.t, log[f"q_WB.{c}"], "-", linewidth=0.9, label="q")
            self.ylabel(ax, f"q_{k}", f"q_WB.{c}")
        axes[0].legend(loc="lower left", fontsize=8, ncol=2)
        self.save(fig, "fig08_attitude.png")
        fig, axes = self.figure(3, "Fig. 9: control torque Gamma (eq 10) and its bounds +-Gamma_bar")
        bar = self.metrics.get("metrics", {}).get("gamma_bar_Nm") if self.metrics else None
        for i, (ax, c) in enumerate(zip(axes, AXES)):
            ax.plot(self.t, log[f"gamma_B.{c}"], linewidth=0.9, label="Gamma")
            if bar is not None:
                for sign in (-1.0, 1.0):
                    ax.axhline(sign * bar[i], color="r", linestyle="--", linewidth=0.8,
                               label="+-Gamma_bar" if sign > 0 else None)
            self.ylabel(ax, f"Gamma_{i + 1}", f"gamma_B.{c}")
        axes[0].legend(loc="upper right", fontsize=8, ncol=2)
        self.save(fig, "fig09_torque.png")
        fig, axes = self.figure(4, "Fig. 10: attitude error q~ = q_d^-1 (x) q (eq 3)")
        for ax, c, k in zip(axes, QUAT, QUAT_LABEL):
            ax.plot(self.t, log[f"q_DB.{c}"], linewidth=0.9)
            self.ylabel(ax, f"q~_{k}", f"q_DB.{c}")
        self.save(fig, "fig10_attitude_error.png")


def run_title(metrics, run_dir):
    """The figures' subtitle: the scenario and its file's name, never a path of this machine."""
    kind = "bus run (hil-run)" if "hil" in metrics else "offline run (hil-sim)"
    source = os.path.basename(metrics.get("source", "")) or os.path.basename(os.path.abspath(run_dir))
    return f"scenario {metrics.get('scenario', '?')} ({source}), {kind}"


def main(argv):
    parser = argparse.ArgumentParser(
        description="Plots a hil-sim run (DIR/log.csv, DIR/metrics.json) as the paper's Figs. 4-10.")
    parser.add_argument("dir", help="run directory written by hil-sim --out")
    parser.add_argument("--out", help="where to write the PNGs (default: DIR)")
    parser.add_argument("--dpi", type=int, default=100, help="resolution (default 100)")
    args = parser.parse_args(argv)

    log_path = os.path.join(args.dir, "log.csv")
    if not os.path.isfile(log_path):
        print(f"plot_run.py: error: {log_path} not found (run hil-sim --out {args.dir} first)",
              file=sys.stderr)
        return 2
    metrics_path = os.path.join(args.dir, "metrics.json")
    metrics = {}
    if os.path.isfile(metrics_path):
        with open(metrics_path, encoding="utf-8") as f:
            metrics = json.load(f)
    try:
        log, units = read_log(log_path)
    except (ValueError, OSError) as e:
        print(f"plot_run.py: error: {e}", file=sys.stderr)
        return 2
    out_dir = args.out or args.dir
    os.makedirs(out_dir, exist_ok=True)
    title = run_title(metrics, args.dir)
    plotter = Plotter(log, units, metrics, out_dir, args.dpi, title)
    plotter.all()
    for path in plotter.written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
