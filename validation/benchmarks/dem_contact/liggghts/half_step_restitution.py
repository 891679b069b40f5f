#!/usr/bin/env python3
"""LIGGGHTS 3.8 reference for dem-contact's half-step rows.

The realised restitution coefficient of LIGGGHTS' own scheme (fix nve/sphere, Hertz with
tangential history, damping on the half-step velocity) for every normal impact that the
dem-contact benchmark runs with `[dem] damping_velocity = "half-step"`: wall and sphere-sphere
(pp), requested e in RESTITUTIONS (without 1), impact speed in SPEEDS, at the automatic time step
of the library's guard and at T_contact/k for the quick and full tiers' divisors.

Three parts:
  generator  cases(): the impacts, with every number read from the benchmark's source
             (validation/benchmarks/dem_contact/mod.rs: sphere, e, u, divisors, the initial gap;
             src/dem/parameters.rs and src/dem/timestep.rs: the guard's fractions and interval,
             the Hertz constant); no number is taken from proppant's output.
  runner     run_case(): one LIGGGHTS run of in.half_step_impact per impact, a dump of z, vz, fz
             of every step at 17 digits.
  parser     parse_dump() / parse_log(): start and end of the contact, the rebound velocity
             (checked constant to the last bit from the step after separation to the end of
             the run), the time steps LIGGGHTS ran.

Usage (from the repository root; installs nothing, needs `liggghts` on PATH, Debian package):
  python3 validation/benchmarks/dem_contact/liggghts/half_step_restitution.py
      writes reference-data/dem_contact_liggghts_half_step_restitution_computed.csv
  ... --check      also runs the checks quoted in the CSV header (segment re-start, hand
                   integration at two dt) and prints them
  ... --only N     runs only the first N impacts (for a try), prints, writes nothing
"""

import argparse
import datetime
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
INPUT = os.path.join(HERE, "in.half_step_impact")
OUT = os.path.join(ROOT, "reference-data", "dem_contact_liggghts_half_step_restitution_computed.csv")
NICE = ["nice", "-n", "19"]


# ----------------------------------------------------------------------------- generator

def _read(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return f.read()


def _const(text, name):
    m = re.search(r"pub const %s: f64 = ([0-9.eE+-]+);" % name, text)
    if not m:
        sys.exit("no constant %s in the benchmark source" % name)
    return float(m.group(1))


def _array(text, pattern):
    m = re.search(pattern, text)
    if not m:
        sys.exit("no match for %r in the benchmark source" % pattern)
    return [float(x) for x in m.group(1).split(",") if x.strip()]


def _default(text, field):
    m = re.search(r"\n\s*%s: ([0-9.eE+-]+),\n" % field, text)
    if not m:
        sys.exit("no default %s in src/dem/parameters.rs" % field)
    return float(m.group(1))


def setup():
    """Every number of the set-up, read from the benchmark's and the library's source."""
    bench = _read("validation/benchmarks/dem_contact/mod.rs")
    params = _read("src/dem/parameters.rs")
    timestep = _read("src/dem/timestep.rs")
    # the initial gap of single_impact(): a gap crossed in 0.1 contact times
    if "let gap = 0.1 * estimate * normal_speed;" not in bench:
        sys.exit("single_impact() no longer starts at gap = 0.1 T_contact u: update cases()")
    if "let estimate = analytic_hertz_duration(partner, normal_speed.max(1e-6));" not in bench:
        sys.exit("single_impact()'s contact time estimate changed: update cases()")
    if ".with_impact_speed(characteristic_impact_speed(scene))" not in _read("src/scene/build.rs"):
        sys.exit("the scene's guard no longer takes the characteristic impact speed: update guard_dt()")
    hertz_constant = float(re.search(r"\n\s*([0-9.]+)\n\s*\* \(effective_mass", timestep).group(1))
    s = {
        "radius": _const(bench, "RADIUS"),
        "density": _const(bench, "DENSITY"),
        "youngs": _const(bench, "YOUNGS_MODULUS"),
        "poisson": _const(bench, "POISSON_RATIO"),
        "restitutions": [e for e in _array(bench, r"pub const RESTITUTIONS: \[f64; \d+\] = \[([^\]]*)\]") if e < 1.0],
        "speeds": _array(bench, r"pub const SPEEDS: \[f64; \d+\] = \[([^\]]*)\]"),
        "divisors_quick": _array(bench, r"pub const DT_DIVISORS: \[f64; \d+\] = \[([^\]]*)\]"),
        "divisors_full": _array(bench, r"Tier::Full => &\[([^\]]*)\]"),
        "rayleigh_fraction": _default(params, "rayleigh_fraction"),
        "hertz_fraction": _default(params, "hertz_fraction"),
        "guard_interval": int(_default(params, "guard_interval")),
        "hertz_constant": hertz_constant,
    }
    # the diameter and material of the scenes must be the benchmark's constants
    for scene in ("wall.toml", "pair.toml"):
        t = _read("validation/benchmarks/dem_contact/" + scene)
        for key, want in (("density", s["density"]), ("youngs_modulus", s["youngs"]),
                          ("poisson_ratio", s["poisson"]), ("diameter", 2 * s["radius"])):
            got = float(re.search(r"\n%s = ([0-9.eE+-]+)" % key, t).group(1))
            if got != want:
                sys.exit("%s: %s = %r, the benchmark's constant is %r" % (scene, key, got, want))
        if "gravity = [0.0, 0.0, 0.0]" not in t:
            sys.exit("%s: gravity is not off" % scene)
    return s


def mass(s):
    # m = rho 4/3 pi r^3 (mod.rs sphere_mass)
    return s["density"] * 4.0 / 3.0 * math.pi * s["radius"] ** 3


def youngs_effective(s):
    # Y* = 1/((1-nu^2)/E + (1-nu^2)/E) for two bodies of the same material (LIGGGHTS Yeff)
    return s["youngs"] / (2.0 * (1.0 - s["poisson"] ** 2))


def hertz_time(s, m_eff, r_eff, u):
    # T = 2.8683 (m*^2 / (r* u Y*^2))^(1/5), seed eq 3.5 (src/dem/timestep.rs hertz_time)
    y = youngs_effective(s)
    return s["hertz_constant"] * (m_eff * m_eff / (r_eff * u * y * y)) ** 0.2


def effective(s, partner):
    # wall: R* = r, m* = m; two equal spheres: R* = r/2, m* = m/2
    m, r = mass(s), s["radius"]
    return (m, r) if partner == "wall" else (m / 2.0, r / 2.0)


def rayleigh_time(s):
    # T_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu)), seed eq 3.6
    g = s["youngs"] / (2.0 * (1.0 + s["poisson"]))
    return math.pi * s["radius"] * math.sqrt(s["density"] / g) / (0.1631 * s["poisson"] + 0.8766)


def impact_speed_floor(c):
    """The scene's characteristic impact speed (src/scene/derived.rs
    characteristic_impact_speed): without gravity, fluid or moving walls, the largest initial
    particle speed: u for the wall impact, u/2 for the pair."""
    return c["u"] if c["partner"] == "wall" else 0.5 * c["u"]


def guard_dt(s, partner, vmax, floor):
    """The library's automatic step (src/dem/step/time_step.rs): min(rayleigh_fraction T_R,
    hertz_fraction T_H(max(floor, 2 max|v|))), T_H the smallest over the pair of two equal
    spheres and, when the scene has the plane, sphere-wall."""
    u = max(floor, 2.0 * vmax)
    m, r = mass(s), s["radius"]
    t = hertz_time(s, m / 2.0, r / 2.0, u)
    if partner == "wall":
        t = min(t, hertz_time(s, m, r, u))
    return min(s["rayleigh_fraction"] * rayleigh_time(s), s["hertz_fraction"] * t)


def cases(s):
    """Every half-step impact of the benchmark (quick and full tier)."""
    out = []
    divisors = sorted(set(s["divisors_quick"]) | set(s["divisors_full"]))
    for partner in ("wall", "pp"):
        for u in s["speeds"]:
            m_eff, r_eff = effective(s, partner)
            t_contact = hertz_time(s, m_eff, r_eff, u)
            gap = 0.1 * t_contact * u
            z0 = s["radius"] + gap if partner == "wall" else s["radius"] + 0.5 * gap
            vmax = u if partner == "wall" else 0.5 * u
            rules = [("auto", 0.0, guard_dt(s, partner, vmax, vmax))]
            rules += [("T/%g" % k, k, t_contact / k) for k in divisors]
            for rule, k, dt in rules:
                for e in s["restitutions"]:
                    out.append({
                        "partner": partner, "e": e, "u": u, "rule": rule, "divisor": k,
                        "dt0": dt, "z0": z0, "t_contact": t_contact,
                        "quick": k == 0.0 or k in s["divisors_quick"],
                    })
    return out


# ----------------------------------------------------------------------------- runner

def liggghts_version():
    p = subprocess.run(["liggghts", "-in", "/dev/null", "-echo", "none", "-log", "none"],
                       capture_output=True, text=True)
    m = re.search(r"LIGGGHTS \(Version[^)]*\)", p.stdout + p.stderr)
    deb = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "liggghts"], capture_output=True, text=True)
    return (m.group(0) if m else "LIGGGHTS (version unknown)"), deb.stdout.strip() or "?"


def run_case(s, c, work, auto_mode=None):
    """One LIGGGHTS run. auto_mode: None = the case's own (1 for the automatic step, 0 for a
    fixed one); checks: 2 = the automatic step's segment re-start with the step kept, 3 = the
    guard's step with plain re-starts (a set-up force evaluation at v(n))."""
    interval = s["guard_interval"]
    # long enough for the approach (0.1 T) and the longest contact (about 1.8 T at e = 0.051)
    # at the first step, which is the smallest one (the guard's step grows as the speed drops)
    steps = math.ceil(3.5 * c["t_contact"] / c["dt0"])
    nseg = max(2, math.ceil(steps / interval))
    auto = (1 if c["rule"] == "auto" else 0) if auto_mode is None else auto_mode
    m, r = mass(s), s["radius"]
    hc = s["hertz_fraction"] * hertz_time(s, m / 2.0, r / 2.0, 1.0)
    hcw = s["hertz_fraction"] * hertz_time(s, m, r, 1.0)
    dump = os.path.join(work, "trace.dump")
    log = os.path.join(work, "log.liggghts")
    variables = {
        "WALL": "1" if c["partner"] == "wall" else "0", "E": repr(c["e"]), "U": repr(c["u"]), "Z0": repr(c["z0"]),
        "DT0": repr(c["dt0"]), "NSEG": str(nseg), "NEVERY": str(interval),
        "AUTO": str(auto), "UFLOOR": repr(impact_speed_floor(c)), "VHALF": repr(0.5 * c["u"]), "RAYLEIGH_DT": repr(s["rayleigh_fraction"] * rayleigh_time(s)),
        "HERTZ_C": repr(hc), "HERTZ_C_WALL": repr(hcw), "DUMP": dump,
    }
    cmd = NICE + ["liggghts", "-in", INPUT, "-echo", "none", "-screen", "none", "-log", log]
    for k, v in variables.items():
        cmd += ["-var", k, v]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=work)
    wall = time.time() - t0
    if p.returncode != 0 or "DONE" not in open(log).read():
        sys.exit("LIGGGHTS failed on %s:\n%s\n%s" % (c, p.stdout[-2000:], open(log).read()[-3000:]))
    res = parse_dump(s, c, dump)
    res["dts"] = parse_log(log)
    res["wall_s"] = wall
    res["cmd"] = " ".join(cmd[len(NICE):])
    return res


# ----------------------------------------------------------------------------- parser

def parse_dump(s, c, path):
    """Per step (first record of a step kept: a `run 0` set-up repeats the step): the gap,
    the contact's first and last step, and the rebound relative normal velocity."""
    records = {}
    order = []
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    natoms = 1 if c["partner"] == "wall" else 2
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            atoms = {}
            j = i + 2
            while not lines[j].startswith("ITEM: ATOMS"):
                j += 1
            for k in range(natoms):
                f_ = lines[j + 1 + k].split()
                atoms[int(f_[0])] = (float(f_[1]), float(f_[2]), float(f_[3]))
            if step not in records:
                records[step] = atoms
                order.append(step)
            i = j + 1 + natoms
        else:
            i += 1
    r = s["radius"]
    start = end = None
    gaps, vrel = [], []
    for step in order:
        a = records[step]
        if c["partner"] == "wall":
            g, v = a[1][0] - r, a[1][1]
        else:
            g, v = a[1][0] - a[2][0] - 2.0 * r, a[1][1] - a[2][1]
        gaps.append(g)
        vrel.append(v)
    for k in range(1, len(order)):
        if start is None and gaps[k] < 0.0 <= gaps[k - 1]:
            start = k
        elif start is not None and end is None and gaps[k] >= 0.0 > gaps[k - 1]:
            end = k
        elif end is not None and gaps[k] < 0.0:
            sys.exit("second contact in %s" % c)
    if start is None or end is None or end + 2 >= len(order):
        sys.exit("no complete contact within the run in %s (start %s, end %s, %d steps)"
                 % (c, start, end, len(order)))
    # no force acts from the separation step on: the velocity is the same to the last bit
    tail = set(vrel[end:])
    if len(tail) != 1:
        sys.exit("velocity not constant after the contact in %s: %s" % (c, sorted(tail)[:4]))
    return {
        "restitution": vrel[-1] / c["u"],
        "first_contact_step": order[start],
        "last_contact_step": order[end - 1],
        "steps_run": order[-1],
    }


def parse_log(path):
    """The time steps LIGGGHTS ran: (step, dt) of every thermo line of a run."""
    dts = []
    for line in open(path):
        f_ = line.split()
        if len(f_) == 4 and f_[0].isdigit():
            try:
                dts.append((int(f_[0]), float(f_[1])))
            except ValueError:
                pass
    return dts


def dt_changes_in_contact(res):
    """How many times the step changed between the first and the last contact step."""
    seen = sorted(set(res["dts"]))
    n = 0
    for (s0, d0), (s1, d1) in zip(seen, seen[1:]):
        if d1 != d0 and res["first_contact_step"] <= s0 < res["last_contact_step"]:
            n += 1
    return n


# ----------------------------------------------------------------------------- checks

def hand_integration(s, c):
    """An independent integration of the same scheme, by hand (no LIGGGHTS): velocity Verlet
    (fix nve/sphere's order: half kick, drift x += dt v, force, half kick) of the sphere(s)
    along z, the overlap from the positions as LIGGGHTS forms it (wall: r - z; pair: 2 r - |z1
    - z2|), the force F = k_n delta - gamma_n v_n from the half-step velocity with the formulas
    of LIGGGHTS' normal_model_hertz.h; the automatic step re-evaluated every guard_interval
    steps from the full-step velocities."""
    r = s["radius"]
    m = mass(s)
    m_eff, r_eff = effective(s, c["partner"])
    y = youngs_effective(s)
    le = math.log(c["e"])
    beta = le / math.sqrt(le * le + math.pi * math.pi)
    dt = c["dt0"]
    wall = c["partner"] == "wall"
    # sphere 1 (upper) and, for a pair, sphere 2 at -z0
    z = [c["z0"], -c["z0"]]
    v = [-c["u"], 0.0] if wall else [-0.5 * c["u"], 0.5 * c["u"]]
    f = 0.0  # force on sphere 1 (sphere 2 gets -f)
    touched = False
    for n in range(1, 10 ** 7):
        v[0] += 0.5 * dt / m * f
        v[1] -= 0.5 * dt / m * f
        z[0] += dt * v[0]
        z[1] += dt * v[1]
        delta = r - z[0] if wall else 2.0 * r - abs(z[0] - z[1])
        vn = v[0] if wall else v[0] - v[1]
        if delta > 0.0:
            touched = True
            root = math.sqrt(r_eff * delta)
            kn = 4.0 / 3.0 * y * root
            gamma = -2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(2.0 * y * root * m_eff)
            f = kn * delta - gamma * vn
        else:
            f = 0.0
        v[0] += 0.5 * dt / m * f
        v[1] -= 0.5 * dt / m * f
        if touched and delta <= 0.0:
            return (v[0] if wall else v[0] - v[1]) / c["u"]
        if c["rule"] == "auto" and n % s["guard_interval"] == 0:
            vmax = abs(v[0]) if wall else max(abs(v[0]), abs(v[1]))
            dt = guard_dt(s, c["partner"], vmax, impact_speed_floor(c))
    return float("nan")


# ----------------------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--only", type=int, default=0)
    args = ap.parse_args()
    s = setup()
    all_cases = cases(s)
    if args.only:
        all_cases = all_cases[: args.only]
    version, deb = liggghts_version()
    rows = []
    t_all = time.time()
    with tempfile.TemporaryDirectory() as work:
        for n, c in enumerate(all_cases):
            res = run_case(s, c, work)
            res["dt_changes"] = dt_changes_in_contact(res)
            rows.append((c, res))
            print("%3d/%d %-4s e=%-5g u=%-4g %-6s dt0=%.6e e_lig=%.17g steps=%d contact %d-%d dt changes in contact %d (%.2f s)"
                  % (n + 1, len(all_cases), c["partner"], c["e"], c["u"], c["rule"], c["dt0"],
                     res["restitution"], res["steps_run"], res["first_contact_step"],
                     res["last_contact_step"], res["dt_changes"], res["wall_s"]), flush=True)
        checks = run_checks(s, rows, work) if args.check else []
    elapsed = time.time() - t_all
    for line in checks:
        print(line)
    if args.only:
        return
    write_csv(s, rows, checks, version, deb, elapsed, args.check)


def run_checks(s, rows, work):
    lines = []
    # 1. convergence: at the finest dt LIGGGHTS' e approaches the requested e, first order
    finest = max(c["divisor"] for c, _ in rows)
    devs = [abs(r["restitution"] - c["e"]) / c["e"] for c, r in rows if c["divisor"] == finest]
    lines.append("convergence: at T/%g LIGGGHTS' e is within %.3g %% of the requested e (max over %d impacts)"
                 % (finest, 100 * max(devs), len(devs)))
    by = {(c["partner"], c["e"], c["u"], c["divisor"]): r["restitution"] for c, r in rows}
    ratios = []
    for (p, e, u, k), v in by.items():
        if k and (p, e, u, 10 * k) in by:
            d1, d2 = abs(v - e), abs(by[(p, e, u, 10 * k)] - e)
            if d2 > 0:
                ratios.append(d1 / d2)
    if ratios:
        ratios.sort()
        lines.append("order: |e_lig - e| at T/k over that at T/10k: median %.1f, %.1f-%.1f over %d pairs (first order: 10)"
                     % (ratios[len(ratios) // 2], ratios[0], ratios[-1], len(ratios)))
    # 2. by hand: an independent integration of the half-step scheme at two steps
    for p, e, u, k in (("wall", 0.5, 0.1, 20.0), ("pp", 0.051, 1.0, 200.0), ("wall", 0.051, 0.01, 0.0), ("pp", 0.3, 0.1, 0.0)):
        c = next(c for c, _ in rows if (c["partner"], c["e"], c["u"], c["divisor"]) == (p, e, u, k))
        lig = by[(p, e, u, k)]
        hand = hand_integration(s, c)
        lines.append("by hand: %s e=%g u=%g dt %s: LIGGGHTS %.15g, hand integration %.15g, relative difference %.2e"
                     % (p, e, u, c["rule"], lig, hand, abs(lig - hand) / lig))
    #    and over every impact at T/k <= 500 and at the automatic step
    worst = 0.0
    for c, r in rows:
        if c["divisor"] <= 500.0:
            worst = max(worst, abs(hand_integration(s, c) - r["restitution"]) / r["restitution"])
    lines.append("by hand, every impact but T/2000 (%d): largest relative difference %.2e"
                 % (sum(1 for c, _ in rows if c["divisor"] <= 500.0), worst))
    # 3. the segment re-start of the automatic step (velocities set back by dt/2 f/m for the
    #    set-up's force evaluation, then restored) changes nothing when the step is kept
    for p, e, u, k in (("wall", 0.051, 0.1, 200.0), ("pp", 0.5, 1.0, 20.0)):
        c = next(c for c, _ in rows if (c["partner"], c["e"], c["u"], c["divisor"]) == (p, e, u, k))
        seg = run_case(s, c, work, auto_mode=2)
        lig = by[(p, e, u, k)]
        lines.append("segment re-start: %s e=%g u=%g T/%g: one run %.17g, re-started every %d steps %.17g, relative difference %.2e"
                     % (p, e, u, k, lig, s["guard_interval"], seg["restitution"], abs(lig - seg["restitution"]) / lig))
    # 4. the set-up's conditioning: at T/k the contact starts on a step boundary (the gap is
    #    0.1 T u = (k/10) u dt), so a few ulps of the initial position decide whether the first
    #    contact step has a round-off overlap (whose damping, gamma_n ~ delta^(1/4), is not
    #    negligible) or none
    for p, e, u, k, ulps in (("wall", 0.051, 0.1, 20.0, 1), ("pp", 0.051, 0.01, 20.0, 2), ("wall", 0.5, 0.1, 200.0, 2)):
        c = next(c for c, _ in rows if (c["partner"], c["e"], c["u"], c["divisor"]) == (p, e, u, k))
        lig = by[(p, e, u, k)]
        moved = []
        for direction in (-1.0, 1.0):
            c2 = dict(c)
            for _ in range(ulps):
                c2["z0"] = math.nextafter(c2["z0"], direction)
            moved.append(run_case(s, c2, work)["restitution"])
        lines.append("%d ulp: %s e=%g u=%g T/%g: %.17g; initial position(s) %d ulp nearer / farther: %.17g / %.17g (relative change %.2e / %.2e)"
                     % (ulps, p, e, u, k, lig, ulps, moved[0], moved[1], abs(moved[0] - lig) / lig, abs(moved[1] - lig) / lig))
    # 5. what the segment re-start guards against: a plain `run` re-start (its set-up evaluates
    #    the force once at v(n) instead of v(n-1/2)) at the guard's step
    for c, r in rows:
        if c["rule"] == "auto" and r["dt_changes"] > 0:
            plain = run_case(s, c, work, auto_mode=3)
            lines.append("plain re-start: %s e=%g u=%g dt auto: %.17g instead of %.17g, relative change %.2e"
                         % (c["partner"], c["e"], c["u"], plain["restitution"], r["restitution"],
                            abs(plain["restitution"] - r["restitution"]) / r["restitution"]))
    return lines


def write_csv(s, rows, checks, version, deb, elapsed, checked):
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ")
    n_auto_changed = sum(1 for c, r in rows if c["rule"] == "auto" and r["dt_changes"] > 0)
    head = [
        "# COMPUTED with LIGGGHTS (another code, not proppant): the realised restitution coefficient of LIGGGHTS' own integration scheme",
        "#   (fix nve/sphere velocity Verlet, contact damping on the half-step velocity), the reference of proppant's `damping_velocity = \"half-step\"` rows",
        "#   of the dem-contact benchmark. %s, Debian package liggghts %s; run %s."
        % (version, deb, now),
        "# Produced by validation/benchmarks/dem_contact/liggghts/half_step_restitution.py (generator, runner, parser) with the LIGGGHTS input",
        "#   validation/benchmarks/dem_contact/liggghts/in.half_step_impact, one LIGGGHTS run per row (%d runs%s: %.0f s on a 2-core machine under load, nice 19)."
        % (len(rows), " and the checks' runs" if checked else "", elapsed),
        "# Inputs, all read by the script from the benchmark's source (validation/benchmarks/dem_contact/mod.rs, wall.toml, pair.toml,",
        "#   src/dem/parameters.rs, src/dem/timestep.rs), none from proppant's output: sphere d = %g m, rho = %g kg/m3, E = %g Pa, nu = %g, friction 0,"
        % (2 * s["radius"], s["density"], s["youngs"], s["poisson"]),
        "#   no gravity; pair_style gran model hertz tangential history, fix wall/gran model hertz tangential history primitive type 1 zplane 0 (wall),",
        "#   the same material for the plane; initial surface gap 0.1 T_contact u (T_contact: seed eq 3.5 at the impact speed u), each sphere of a pp",
        "#   impact at u/2. dt_rule T/k: dt = T_contact/k fixed. dt_rule auto: the library's guard, dt = min(%g T_Rayleigh, %g T_Hertz(2 max|v|)),"
        % (s["rayleigh_fraction"], s["hertz_fraction"]),
        "#   T_Hertz the smallest of sphere-sphere and (wall scene) sphere-wall, impact speed max(2 max|v|, the largest initial speed) as the scene's",
        "#   guard (src/scene/derived.rs characteristic_impact_speed), evaluated before step 1 and, from LIGGGHTS' own velocities, after every",
        "#   %d-th step as the library does; LIGGGHTS runs in segments of %d steps, each re-start's force evaluation done at v(n-1/2) so that a step"
        % (s["guard_interval"], s["guard_interval"]),
        "#   change recomputes no force (as LIGGGHTS' fix dt/reset; see in.half_step_impact). %d of the %d auto rows change the step during the contact."
        % (n_auto_changed, sum(1 for c, _ in rows if c["rule"] == "auto")),
        "# restitution_liggghts = rebound relative normal velocity / u, read at 17 digits from a per-step dump; the velocity is checked to be the same to",
        "#   the last bit from the first step without overlap to the end of the run. dt_first_s = the first step; contact_steps = steps with overlap.",
    ]
    if checked:
        head.append("# Checks (run with --check). by hand: the same scheme integrated by the script's hand_integration() (no LIGGGHTS). segment re-start:")
        head.append("#   the automatic step's re-start with the step kept. ulp: the set-up's conditioning (at T/k the contact starts on a step boundary, gap =")
        head.append("#   (k/10) u dt: a few ulps of the initial position decide whether the first contact step has a round-off overlap). plain re-start: the")
        head.append("#   guard's step changes with LIGGGHTS' plain `run` set-up (a force evaluation at v(n)), which the segment re-start avoids.")
        head += ["#   " + line for line in checks]
    cols = "partner,restitution_requested,impact_speed,dt_rule,divisor,dt_first_s,contact_steps,dt_changes_in_contact,quick_tier,restitution_liggghts"
    with open(OUT + ".tmp", "w") as f:
        f.write("\n".join(head) + "\n" + cols + "\n")
        for c, r in rows:
            f.write("%s,%r,%r,%s,%g,%r,%d,%d,%s,%r\n" % (
                c["partner"], c["e"], c["u"], c["rule"], c["divisor"], c["dt0"],
                r["last_contact_step"] - r["first_contact_step"] + 1, r["dt_changes"],
                "yes" if c["quick"] else "no", r["restitution"]))
    os.replace(OUT + ".tmp", OUT)
    print("wrote", OUT)


if __name__ == "__main__":
    main()
