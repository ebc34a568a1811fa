"""Plots the settling velocity u(t) of the ten Cate et al. (2002) E1 and E4 verify cases.

Usage (from the repository root):
    target/release/settle verify ten_cate_e1_peak_velocity ten_cate_e4_peak_velocity --curves docs/data
    python3 docs/plots/ten_cate.py docs/data docs/ten_cate_u_t.png

Each curve is the sphere's settling velocity against time; the dashed line is the measured
peak velocity u_max of the experiment (VALIDATION.md §1), the dotted line marks where the gap to
the bottom is one diameter.
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

EXPERIMENTS = [("e1", "E1, Re 1.5", 0.035986), ("e4", "E4, Re 32", 0.12224)]
DIAMETER = 0.015


def read(path):
    with open(path, newline="") as f:
        rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]
    return [r[0] for r in rows], [r[1] for r in rows], [r[2] for r in rows]


def main(folder, output):
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, (key, title, u_max) in zip(axes, EXPERIMENTS):
        t, u, gap = read(f"{folder}/ten_cate_{key}_peak_velocity.csv")
        ax.plot(t, u, color="C0", label="settle, d/h = 24")
        ax.axhline(u_max, color="k", ls="--", lw=0.8, label="measured u_max")
        one_d = next((ti for ti, g in zip(t, gap) if g < DIAMETER), None)
        if one_d is not None:
            ax.axvline(one_d, color="0.5", ls=":", lw=0.8, label="gap = d")
        ax.set_title(f"ten Cate et al. 2002, {title}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("settling velocity [m/s]")
        ax.set_ylim(0, 1.15 * u_max)
        ax.legend(loc="lower center", fontsize=8)
    fig.tight_layout()
    fig.savefig(output, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
