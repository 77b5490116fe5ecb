#!/usr/bin/env python3
"""Helpers for the LIGGGHTS race (bench/peers/race_liggghts.sh); standard library only.

Subcommands
  make-state    write a dense, non-overlapping start of the paper's scene (state file)
  to-data       convert a state file into a LIGGGHTS data file (atom_style granular)
  dump-to-state convert the last frame of a LIGGGHTS custom dump back into a state file
  deck          fill an input-deck template (string.Template, $name placeholders)
  loop          read a LIGGGHTS log/screen file: the last "Loop time of ..." line
  fluidbed      read fluidbed's bench output: the last JSON line with particle_steps_per_second
  state-info    particles, box, bed height and solid fraction of a state file
  summary       medians of the race results and the fluidbed/LIGGGHTS ratio (table + JSON)

The state file format (fluidbed "simple state", version 1) is described in
bench/peers/README.md: text, one particle per line "x y z radius" in metres, lines
starting with '#' are comments, and one header comment "# box xlo xhi ylo yhi zlo zhi".
"""

import argparse
import json
import math
import random
import re
import statistics
import string
import sys


# ----------------------------------------------------------------------------- state files

def read_state(path):
    """Return (box, particles) where box = [xlo, xhi, ylo, yhi, zlo, zhi] and
    particles = list of (x, y, z, r). Raises ValueError on malformed input."""
    box = None
    parts = []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            s = line.strip()
            if not s:
                continue
            if s.startswith('#'):
                tok = s[1:].split()
                if tok and tok[0] == 'box':
                    if len(tok) != 7:
                        raise ValueError(f"{path}:{lineno}: '# box' needs 6 numbers")
                    box = [float(v) for v in tok[1:]]
                continue
            tok = s.split()
            if len(tok) != 4:
                raise ValueError(f"{path}:{lineno}: expected 'x y z radius', got {s!r}")
            x, y, z, r = (float(v) for v in tok)
            if not r > 0.0:
                raise ValueError(f"{path}:{lineno}: radius {r} must be > 0")
            parts.append((x, y, z, r))
    if box is None:
        raise ValueError(f"{path}: missing header '# box xlo xhi ylo yhi zlo zhi'")
    xlo, xhi, ylo, yhi, zlo, zhi = box
    if not (xlo < xhi and ylo < yhi and zlo < zhi):
        raise ValueError(f"{path}: box {box} is empty")
    for i, (x, y, z, r) in enumerate(parts):
        if not (xlo + r <= x <= xhi - r and ylo + r <= y <= yhi - r and zlo + r <= z <= zhi - r):
            # a particle may press a few nm into a wall after settling; allow 1 % of r
            tol = 0.01 * r
            if not (xlo + r - tol <= x <= xhi - r + tol and ylo + r - tol <= y <= yhi - r + tol
                    and zlo + r - tol <= z <= zhi - r + tol):
                raise ValueError(f"{path}: particle {i} at ({x}, {y}, {z}) r={r} is outside the box")
    return box, parts


def write_state(path, box, parts, comments=()):
    with open(path, 'w') as f:
        f.write("# fluidbed simple state v1: one particle per line, x y z radius (m)\n")
        for c in comments:
            f.write(f"# {c}\n")
        f.write("# box %.10e %.10e %.10e %.10e %.10e %.10e\n" % tuple(box))
        for (x, y, z, r) in parts:
            f.write("%.12e %.12e %.12e %.10e\n" % (x, y, z, r))


def rest_position(x, z, r, below, beside, vgap):
    """Position of a sphere of radius r dropped vertically at lattice site (x, z): it sits on the
    highest sphere (or the floor) it would touch, plus vgap, so it can never overlap anything."""
    cand = below + beside
    y_top = r + vgap
    for (px, py, pz, pr) in cand:
        reach = r + pr + vgap
        h2 = (x - px) ** 2 + (z - pz) ** 2
        if h2 < reach * reach:
            y_top = max(y_top, py + math.sqrt(reach * reach - h2))
    return x, y_top, z


def cmd_make_state(a):
    """Dense start: triangular layers in x-z (spacing s = d_max + gap), stacked ABC in y.
    Each particle's height is chosen so that it just touches (with a vertical gap `vgap`)
    the highest particle below it, so the column starts almost settled and no two
    particles overlap. Radii are uniform in [r_min, r_max]; x, z jittered by +-jitter."""
    rng = random.Random(a.seed)
    d_mean, d_half = a.diameter, a.diameter_spread
    r_min, r_max = (d_mean - d_half) / 2.0, (d_mean + d_half) / 2.0
    lx, ly, lz = a.width, a.height, a.depth
    gap = a.gap
    s = 2.0 * r_max + gap
    jitter = 0.45 * gap  # keeps in-layer centre distance >= 2 r_max
    row = s * math.sqrt(3.0) / 2.0
    lo = r_max + gap / 2.0
    xmax, zmax = lx - lo, lz - lo
    shifts = [(0.0, 0.0), (s / 2.0, s / (2.0 * math.sqrt(3.0))), (0.0, s / math.sqrt(3.0))]
    cell = 2.5 * r_max + gap  # horizontal hash: +-1 cell covers every sphere a shifted site can touch
    parts = []
    prev = []  # particles of the previous two layers: list of (x, y, z, r)
    last = []
    layer = 0
    while len(parts) < a.particles:
        dx, dz = shifts[layer % 3]
        grid = {}
        for p in prev:
            grid.setdefault((int(p[0] // cell), int(p[2] // cell)), []).append(p)
        new = []
        cur = {}  # this layer, hashed like grid
        j = 0
        while True:
            z0 = lo + dz + j * row
            if z0 > zmax:
                break
            x0 = lo + dx + (j % 2) * s / 2.0
            i = 0
            while True:
                xs = x0 + i * s
                if xs > xmax or len(parts) + len(new) >= a.particles:
                    break
                r = rng.uniform(r_min, r_max)
                x = min(max(xs + rng.uniform(-jitter, jitter), r + gap / 2.0), lx - r - gap / 2.0)
                z = min(max(z0 + rng.uniform(-jitter, jitter), r + gap / 2.0), lz - r - gap / 2.0)
                cx, cz = int(x // cell), int(z // cell)
                below, beside = [], []
                for ix in (cx - 1, cx, cx + 1):
                    for iz in (cz - 1, cz, cz + 1):
                        below.extend(grid.get((ix, iz), ()))
                        beside.extend(cur.get((ix, iz), ()))
                x, y, z = rest_position(x, z, r, below, beside, a.vgap)
                cur.setdefault((int(x // cell), int(z // cell)), []).append((x, y, z, r))
                new.append((x, y, z, r))
                i += 1
            j += 1
        if not new:
            raise SystemExit("make-state: a layer holds no particle; box too small")
        top = max(p[1] + p[3] for p in new)
        if top > ly:
            raise SystemExit(f"make-state: column reaches y = {top:.4g} m > box height {ly} m; "
                             f"raise --height")
        parts.extend(new)
        prev = last + new  # the two most recent layers
        last = new
        layer += 1
    box = [0.0, lx, 0.0, ly, 0.0, lz]
    write_state(a.out, box, parts, comments=[
        f"generated by bench/peers/peers.py make-state: N={len(parts)} seed={a.seed}",
        f"d = {d_mean} +- {d_half} m uniform; ABC triangular layers, gap {gap} m, vertical gap {a.vgap} m",
        f"layers {layer}"])
    print(f"make-state: {len(parts)} particles in {layer} layers, top of column "
          f"{max(p[1] + p[3] for p in parts) * 1e3:.3f} mm, box {lx} x {ly} x {lz} m -> {a.out}")


def cmd_to_data(a):
    box, parts = read_state(a.state)
    with open(a.out, 'w') as f:
        f.write("LIGGGHTS data file from %s (bench/peers/peers.py)\n\n" % a.state)
        f.write("%d atoms\n%d atom types\n\n" % (len(parts), a.types))
        f.write("%.10e %.10e xlo xhi\n%.10e %.10e ylo yhi\n%.10e %.10e zlo zhi\n\n" % tuple(box))
        f.write("Atoms\n\n")
        # atom_style granular: atom-ID atom-type diameter density x y z
        for i, (x, y, z, r) in enumerate(parts, 1):
            f.write("%d 1 %.10e %g %.12e %.12e %.12e\n" % (i, 2.0 * r, a.density, x, y, z))
    print(" ".join("%.10e" % v for v in box))


def cmd_dump_to_state(a):
    box, _ = read_state(a.template)
    frames = []
    with open(a.dump) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF ATOMS"):
            n = int(lines[k + 1])
            while not lines[k].startswith("ITEM: ATOMS"):
                k += 1
            cols = lines[k].split()[2:]
            frames.append((cols, lines[k + 1:k + 1 + n]))
            k += 1 + n
        else:
            k += 1
    if not frames:
        raise SystemExit(f"dump-to-state: no frame in {a.dump}")
    cols, rows = frames[-1]
    ix, iy, iz, ir, iid = (cols.index(c) for c in ("x", "y", "z", "radius", "id"))
    recs = []
    for line in rows:
        t = line.split()
        recs.append((int(t[iid]), float(t[ix]), float(t[iy]), float(t[iz]), float(t[ir])))
    recs.sort()
    parts = [(x, y, z, r) for (_, x, y, z, r) in recs]
    write_state(a.out, box, parts, comments=[
        f"settled by LIGGGHTS (bench/peers/race_liggghts.sh) from {a.template}"] + list(a.comment or []))
    print(f"dump-to-state: {len(parts)} particles -> {a.out}")


def cmd_state_info(a):
    box, parts = read_state(a.state)
    area = (box[1] - box[0]) * (box[5] - box[4])
    vol = sum(4.0 / 3.0 * math.pi * p[3] ** 3 for p in parts)
    tops = sorted(p[1] + p[3] for p in parts)
    # bed height: 99th percentile of particle tops (robust against a few rattlers)
    h = tops[min(len(tops) - 1, int(0.99 * len(tops)))] - box[2]
    info = {"particles": len(parts), "box": box, "bed_height_m": h,
            "solid_fraction": vol / (area * h) if h > 0 else float('nan')}
    print(json.dumps(info))


def cmd_deck(a):
    with open(a.template) as f:
        t = string.Template(f.read())
    kv = {}
    for item in a.set:
        k, _, v = item.partition('=')
        kv[k] = v
    out = t.substitute(kv)  # KeyError on a missing key: deliberate
    with open(a.out, 'w') as f:
        f.write(out)


LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs? for (\d+) steps with (\d+) atoms")


def cmd_loop(a):
    last = None
    with open(a.log, errors='replace') as f:
        for line in f:
            m = LOOP_RE.search(line)
            if m:
                last = m
    if last is None:
        raise SystemExit(f"loop: no 'Loop time of' line in {a.log}")
    t, procs, steps, atoms = float(last.group(1)), int(last.group(2)), int(last.group(3)), int(last.group(4))
    print(json.dumps({"loop_seconds": t, "procs": procs, "steps": steps, "particles": atoms,
                      "particle_steps_per_second": atoms * steps / t}))


def cmd_fluidbed(a):
    last = None
    with open(a.log, errors='replace') as f:
        for line in f:
            s = line.strip()
            if s.startswith('{') and 'particle_steps_per_second' in s:
                try:
                    last = json.loads(s)
                except json.JSONDecodeError:
                    pass
    if last is None:
        raise SystemExit(f"fluidbed: no JSON line with particle_steps_per_second in {a.log}")
    print(json.dumps(last))


def cmd_summary(a):
    """Input: lines 'engine cores particle_steps_per_second' (one per run)."""
    runs = {}
    with open(a.results) as f:
        for line in f:
            t = line.split()
            if len(t) >= 3 and not line.startswith('#'):
                runs.setdefault((t[0], int(t[1])), []).append(float(t[2]))
    cores = sorted({c for (_, c) in runs})
    rows = []
    print("")
    print("%-6s %-22s %-22s %-8s %s" % ("cores", "fluidbed [p-steps/s]", "LIGGGHTS [p-steps/s]",
                                        "ratio", "runs (fluidbed | LIGGGHTS)"))
    for c in cores:
        fb = runs.get(("fluidbed", c), [])
        lg = runs.get(("liggghts", c), [])
        mfb = statistics.median(fb) if fb else None
        mlg = statistics.median(lg) if lg else None
        ratio = (mfb / mlg) if (mfb and mlg) else None
        rows.append({"cores": c, "fluidbed_median": mfb, "liggghts_median": mlg,
                     "ratio_fluidbed_over_liggghts": ratio, "fluidbed_runs": fb, "liggghts_runs": lg})
        print("%-6d %-22s %-22s %-8s %s | %s" % (
            c, "%.4g" % mfb if mfb else "-", "%.4g" % mlg if mlg else "-",
            "%.3f" % ratio if ratio else "-",
            " ".join("%.4g" % v for v in fb) or "-", " ".join("%.4g" % v for v in lg) or "-"))
    print("")
    print(json.dumps({"bench": "race_liggghts", "particles": a.particles, "steps": a.steps,
                      "state": a.state, "cpu": a.cpu, "results": rows}))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)

    q = sub.add_parser("make-state")
    q.add_argument("--particles", type=int, default=107800)
    q.add_argument("--seed", type=int, default=1)
    q.add_argument("--width", type=float, default=5.4e-3, help="x extent (m)")
    q.add_argument("--height", type=float, default=0.1248, help="y extent, vertical (m)")
    q.add_argument("--depth", type=float, default=1.25e-3, help="z extent (m)")
    q.add_argument("--diameter", type=float, default=1.5e-4, help="mean diameter (m)")
    q.add_argument("--diameter-spread", type=float, default=6.25e-6, help="half-width of the uniform d distribution (m)")
    q.add_argument("--gap", type=float, default=1.0e-6, help="horizontal gap added to the lattice spacing (m)")
    q.add_argument("--vgap", type=float, default=0.0, help="vertical gap to the supporting particle (m)")
    q.add_argument("--out", required=True)
    q.set_defaults(func=cmd_make_state)

    q = sub.add_parser("to-data")
    q.add_argument("state")
    q.add_argument("out")
    q.add_argument("--density", type=float, default=1000.0)
    q.add_argument("--types", type=int, default=2, help="atom types (type 2 = walls)")
    q.set_defaults(func=cmd_to_data)

    q = sub.add_parser("dump-to-state")
    q.add_argument("dump")
    q.add_argument("template", help="state file that supplies the box")
    q.add_argument("out")
    q.add_argument("--comment", action="append")
    q.set_defaults(func=cmd_dump_to_state)

    q = sub.add_parser("state-info")
    q.add_argument("state")
    q.set_defaults(func=cmd_state_info)

    q = sub.add_parser("deck")
    q.add_argument("template")
    q.add_argument("out")
    q.add_argument("set", nargs="*", help="name=value")
    q.set_defaults(func=cmd_deck)

    q = sub.add_parser("loop")
    q.add_argument("log")
    q.set_defaults(func=cmd_loop)

    q = sub.add_parser("fluidbed")
    q.add_argument("log")
    q.set_defaults(func=cmd_fluidbed)

    q = sub.add_parser("summary")
    q.add_argument("results")
    q.add_argument("--particles", type=int)
    q.add_argument("--steps", type=int)
    q.add_argument("--state")
    q.add_argument("--cpu")
    q.set_defaults(func=cmd_summary)

    a = p.parse_args(argv)
    try:
        a.func(a)
    except ValueError as e:
        raise SystemExit(f"peers.py {a.cmd}: {e}")


if __name__ == "__main__":
    main()
