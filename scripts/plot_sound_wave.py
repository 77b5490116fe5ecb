#!/usr/bin/env python3
"""Plots of a sound-wave run like the paper's Figures 5-7 (Khawaja et al.).

Reads OUTDIR/probes.csv (long format: time_s,height_m,pressure_Pa,particle_velocity_m_s)
and OUTDIR/fit.json (format "fluidbed standing-wave fit 1", written by
fluidbed::analysis::write_fit_json) and writes:
  fig5_pressure_vs_time.png           pressure fluctuation at one height, data and fitted curve
  fig6_particle_velocity_vs_time.png  particle velocity fluctuation at one height, data and fit
  fig7_amplitude_vs_height.png        per-height amplitudes with error bars and P0 cos(c y'),
                                      Up0 sin(c y') (the paper's Fig. 7 shapes)
The fluctuation shown is data minus the per-height mean/trend that the fit removed
(the least-squares offset/slope of data - model, the same projection as in the fit).

Run with an interpreter that has matplotlib: scripts/find_python_with_matplotlib.sh prints one.
Usage: plot_sound_wave.py OUTDIR [--height METRES] [--fit NAME] [--probes NAME] [--which joint|separate]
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
import numpy as np  # noqa: E402


def read_probes(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if line.strip() and not line.lstrip().startswith("#"))]
    header, data = rows[0], rows[1:]
    want = ["time_s", "height_m", "pressure_Pa", "particle_velocity_m_s"]
    missing = [c for c in want if c not in header]
    if missing:
        sys.exit(f"plot_sound_wave: {path} lacks columns {missing}")
    idx = [header.index(c) for c in want]
    table = np.array([[float(r[i]) for i in idx] for r in data], dtype=float)
    times = np.unique(table[:, 0])
    heights = np.unique(table[:, 1])
    p = np.full((times.size, heights.size), np.nan)
    u = np.full_like(p, np.nan)
    ti = np.searchsorted(times, table[:, 0])
    yi = np.searchsorted(heights, table[:, 1])
    p[ti, yi] = table[:, 2]
    u[ti, yi] = table[:, 3]
    return times, heights, p, u


def model(field, t, y):
    """The fitted fluctuation of one field (eqs. 16-17) at times t and height y."""
    tp = t - field["time_origin_s"]
    c = math.pi / (2.0 * field["height_m"])
    arg = c * (y - field["bottom_m"])
    shape = math.cos(arg) if field["shape"] == "cosine" else math.sin(arg)
    return (field["amplitude"] * np.exp(-field["decay_rate_per_s"] * tp) * shape
            * np.cos(field["omega_rad_s"] * tp + field["phase_rad"]))


def trend(times, residual, detrend):
    """Least-squares mean or line of a residual series (what the fit's projection removes)."""
    if detrend == "none":
        return np.zeros_like(residual)
    basis = [np.ones_like(times)] + ([times - times.mean()] if detrend == "linear" else [])
    a = np.stack(basis, axis=1)
    coef, *_ = np.linalg.lstsq(a, residual, rcond=None)
    return a @ coef


def fluctuation(times, series, field, y):
    ok = np.isfinite(series)
    t, x = times[ok], series[ok]
    fitted = model(field, t, y)
    return t, x - trend(t, x - fitted, field["detrend"])


def plot_time(path, times, series, field, y, ylabel, title, scale=1.0):
    t, x = fluctuation(times, series, field, y)
    fine = np.linspace(t.min(), t.max(), 2000)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, x * scale, "o", ms=3, mfc="none", color="tab:blue", label="probe data")
    ax.plot(fine, model(field, fine, y) * scale, "-", color="tab:red", label="fit, eqs. (16)-(17)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_profiles(path, fit, pf, uf):
    fig, (ax_u, ax_p) = plt.subplots(1, 2, figsize=(8, 4.5), sharey=True)
    for ax, field, key, label, scale in ((ax_u, uf, "velocity", "particle velocity amplitude (mm/s)", 1e3),
                                         (ax_p, pf, "pressure", "pressure amplitude (Pa)", 1.0)):
        prof = fit["profile"][key]
        y = np.array([q["height_m"] for q in prof])
        a = np.array([q["amplitude"] for q in prof]) * scale
        s = np.array([q["sigma"] for q in prof]) * scale
        ax.errorbar(a, y * 1e3, xerr=s, fmt="o", ms=3, color="tab:blue", label="per-height amplitude")
        yy = np.linspace(field["bottom_m"], max(y.max(), field["bottom_m"] + field["height_m"]), 200)
        c = math.pi / (2.0 * field["height_m"])
        arg = c * (yy - field["bottom_m"])
        shape = np.cos(arg) if field["shape"] == "cosine" else np.sin(arg)
        ax.plot(field["amplitude"] * shape * scale, yy * 1e3, "-", color="tab:red",
                label=("P0 cos(c y)" if key == "pressure" else "Up0 sin(c y)"))
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    ax_u.set_ylabel("height (mm)")
    fig.suptitle(f"amplitude against height (fitted h = {pf['height_m'] * 1e3:.1f} mm)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--height", type=float, default=None,
                    help="probe height for Figs 5-6 [m] (default 0.1 m as in the paper if inside the bed, else mid-bed)")
    ap.add_argument("--fit", default="fit.json")
    ap.add_argument("--probes", default="probes.csv")
    ap.add_argument("--which", choices=["joint", "separate"], default="joint")
    args = ap.parse_args()

    probes = os.path.join(args.outdir, args.probes)
    fit_path = os.path.join(args.outdir, args.fit)
    for p in (probes, fit_path):
        if not os.path.isfile(p):
            sys.exit(f"plot_sound_wave: {p} not found")
    with open(fit_path) as f:
        fit = json.load(f)
    if fit.get("format") != "fluidbed standing-wave fit 1":
        sys.exit(f"plot_sound_wave: {fit_path} is not a fluidbed standing-wave fit (format {fit.get('format')!r})")
    pf, uf = fit[args.which]["pressure"], fit[args.which]["velocity"]
    times, heights, p, u = read_probes(probes)

    bed_top = pf["bottom_m"] + pf["height_m"]
    target = args.height
    if target is None:
        target = 0.1 if pf["bottom_m"] < 0.1 < bed_top else 0.5 * (pf["bottom_m"] + bed_top)
    j = int(np.argmin(np.abs(heights - target)))
    y = heights[j]
    plot_time(os.path.join(args.outdir, "fig5_pressure_vs_time.png"), times, p[:, j], pf, y,
              "pressure fluctuation (Pa)", f"gas pressure at {y * 1e3:.1f} mm")
    ju = j if np.isfinite(u[:, j]).all() else int(np.nanargmin(
        np.where(np.isfinite(u).all(axis=0), np.abs(heights - target), np.nan)))
    plot_time(os.path.join(args.outdir, "fig6_particle_velocity_vs_time.png"), times, u[:, ju], uf, heights[ju],
              "particle velocity fluctuation (mm/s)", f"particle velocity at {heights[ju] * 1e3:.1f} mm", 1e3)
    plot_profiles(os.path.join(args.outdir, "fig7_amplitude_vs_height.png"), fit, pf, uf)
    print(f"plot_sound_wave: wrote fig5/fig6/fig7 PNGs to {args.outdir}")


if __name__ == "__main__":
    main()
