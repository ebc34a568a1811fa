"""Plots the rebound of the Gondret, Lance & Petit (2002) verify cases: a steel sphere towed
towards a wall in oil, released 1.5 d above it, at St = 100 and St = 5.2.

Usage (from the repository root):
    target/release/settle verify gondret_st_100_rebound gondret_st_5_no_rebound --curves docs/data
    python3 docs/plots/gondret.py docs/data docs/gondret_rebound.png

Left: the gap to the wall over the diameter against time (negative while the contact is
compressed). Right: the velocity over the velocity of approach; the shaded band is the wet
restitution the experiments give at St = 100 (0.6-0.8).
"""

import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

CASES = [
    ("gondret_st_100_rebound", "St = 100", 0.577, "C0"),
    ("gondret_st_5_no_rebound", "St = 5.2", 0.24, "C1"),
]


def read(path):
    with open(path, newline="") as f:
        rows = [[float(v) for v in row] for row in list(csv.reader(f))[1:]]
    return [r[0] for r in rows], [r[1] for r in rows], [r[2] for r in rows]


def main(folder, output):
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6))
    for key, label, approach, colour in CASES:
        t, gap, w = read(f"{folder}/{key}.csv")
        t0 = t[0]
        ms = [1e3 * (ti - t0) for ti in t]
        left.plot(ms, gap, color=colour, label=label)
        right.plot(ms, [wi / approach for wi in w], color=colour, label=label)
    left.axhline(0.0, color="k", lw=0.8)
    left.set_xlabel("time after release [ms]")
    left.set_ylabel("gap / d")
    left.set_title("Gondret et al. 2002: trajectory")
    left.legend(fontsize=8)
    right.axhspan(0.6, 0.8, color="C0", alpha=0.15, label="measured e_wet, St ≈ 100")
    right.axhline(0.0, color="k", lw=0.8)
    right.set_xlabel("time after release [ms]")
    right.set_ylabel("u_z / U_in")
    right.set_title("velocity")
    right.legend(loc="center right", fontsize=8)
    fig.tight_layout()
    fig.savefig(output, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
