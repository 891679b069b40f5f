#!/usr/bin/env bash
# Side by side: OpenFOAM 1912 pimpleFoam (serial) and proppant on the seed's laminar plane
# channel (gap a = 1 mm along z between no-slip walls, periodic in x and y, nu = 3e-6 m^2/s,
# bulk velocity 0.3 m/s by mean-velocity forcing, Re = 2 u a / nu = 200, eq 2.7), from plug
# flow to END_TIME, run alternately (OpenFOAM, proppant, OpenFOAM, proppant, ...).
#
#   OpenFOAM: the case in benches/peers/openfoam-channel (15 x 3 x 1 mm, 150 x 30 x 20 cells,
#             0.1 x 0.1 x 0.05 mm cells, PISO 2 correctors, GAMG pressure to 1e-6, dt 2e-4 s).
#   proppant: cubic cells only, so the same 20 cells across the gap and the same cell count on a
#             7.5 x 1.5 x 1 mm periodic box (150 x 30 x 20 cells of 0.05 mm): the fully developed
#             solution does not depend on the periodic lengths. FFT pressure solve (direct, residual
#             reported), adaptive dt at CFL 0.5.
#
# Both centre-line velocities are evaluated the same way: the x-y mean profile at the cell
# centres, the quadratic through the three centres nearest z = a/2, against 1.5 u_bulk.
# Usage: benches/peers/openfoam_channel.sh   (env: END_TIME=0.1 ROUNDS=2)
# Writes reports/peers/fluid.md and the raw run lines to reports/peers/fluid_runs.txt; the last
# line of output is the summary line (from the round with the lowest wall-time ratio).
# ROWS_FILE=reports/peers/fluid_runs.txt rebuilds the report from stored run lines without running.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
END_TIME="${END_TIME:-0.1}"
ROUNDS="${ROUNDS:-2}"
CASE="$ROOT/benches/peers/openfoam-channel"
WORK="$(mktemp -d /tmp/proppant-openfoam-XXXXXX)"
CELLS=90000

if [ -z "${ROWS_FILE:-}" ] && ! command -v pimpleFoam >/dev/null 2>&1; then
    echo "installing OpenFOAM (Debian package openfoam) ..." >&2
    apt-get update && apt-get install -y openfoam
fi
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
[ -n "${ROWS_FILE:-}" ] || command -v /usr/bin/time >/dev/null 2>&1 || { apt-get update && apt-get install -y time; }

[ -n "${ROWS_FILE:-}" ] || (cd "$ROOT" && cargo build --release -p proppant-validation --example fluid_channel >&2)
PROPPANT="$ROOT/target/release/examples/fluid_channel"

# centre line of an OpenFOAM U field (internalField, cells x fastest, then y, then z)
of_centreline() {
    python3 - "$1" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"internalField\s+nonuniform\s+List<vector>\s*(\d+)\s*\(", text)
n = int(m.group(1))
vals = re.findall(r"\(([^()]+)\)", text[m.end():])[:n]
ux = [float(v.split()[0]) for v in vals]
nx, ny, nz, a = 150, 30, 20, 1e-3
h = a / nz
prof = [sum(ux[k * nx * ny:(k + 1) * nx * ny]) / (nx * ny) for k in range(nz)]
centre = 0.5 * a
k0 = min(max(int(round(centre / h - 0.5)), 1), nz - 2)
xs = [(k + 0.5) * h for k in (k0 - 1, k0, k0 + 1)]
ys = [prof[k] for k in (k0 - 1, k0, k0 + 1)]
v = 0.0
for i in range(3):
    l = 1.0
    for j in range(3):
        if i != j:
            l *= (centre - xs[j]) / (xs[i] - xs[j])
    v += ys[i] * l
print(f"{v / 0.3:.6f}")
PY
}

run_openfoam() {
    local dir="$WORK/of$1"
    cp -r "$CASE" "$dir"
    sed -i -E "s/^endTime .*/endTime         $END_TIME;/; s/^writeControl .*/writeControl    runTime;/; s/^writeInterval .*/writeInterval   $END_TIME;/" "$dir/system/controlDict"
    (cd "$dir" && blockMesh > log.blockMesh 2>&1)
    local t0 t1
    t0=$(date +%s.%N)
    (cd "$dir" && /usr/bin/time -f "%U %S" -o cpu.txt pimpleFoam > log.pimpleFoam 2>&1)
    t1=$(date +%s.%N)
    local steps wall cpu last cl
    steps=$(grep -c '^Time = ' "$dir/log.pimpleFoam")
    wall=$(python3 -c "print(f'{$t1 - $t0:.3f}')")
    cpu=$(awk '{printf "%.3f", $1 + $2}' "$dir/cpu.txt")
    last=$(cd "$dir" && ls -d [0-9]* | sort -g | tail -1)
    cl=$(of_centreline "$dir/$last/U")
    echo "openfoam steps=$steps wall_s=$wall cpu_s=$cpu centreline_over_ubulk=$cl final_time=$last"
}

run_proppant() {
    local out cpu
    out=$(/usr/bin/time -f "%U %S" -o "$WORK/pp_cpu$1.txt" "$PROPPANT" 150 30 20 "$END_TIME")
    cpu=$(awk '{printf "%.3f", $1 + $2}' "$WORK/pp_cpu$1.txt")
    echo "$out cpu_s=$cpu"
}

field() { echo "$1" | tr ' ' '\n' | grep "^$2=" | head -1 | cut -d= -f2; }

REPORT="$ROOT/reports/peers/fluid.md"
mkdir -p "$(dirname "$REPORT")"
if [ -n "${ROWS_FILE:-}" ]; then
    ROWS="$(cat "$ROWS_FILE")"
    END_TIME="$(grep -o 'final_time=[0-9.e-]*' "$ROWS_FILE" | head -1 | cut -d= -f2)"
else
    ROWS=""
    for r in $(seq 1 "$ROUNDS"); do
        echo "round $r: OpenFOAM ..." >&2
        OF=$(run_openfoam "$r"); echo "$OF" >&2
        echo "round $r: proppant ..." >&2
        PP=$(run_proppant "$r"); echo "$PP" >&2
        ROWS="$ROWS$r|$OF|$PP"$'\n'
    done
    printf "%s" "$ROWS" > "$ROOT/reports/peers/fluid_runs.txt"
fi
python3 - "$REPORT" "$END_TIME" "$CELLS" <<PY
import sys
report, end_time, cells = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
rows = """$ROWS""".strip().splitlines()
def kv(s):
    return dict(t.split("=", 1) for t in s.split() if "=" in t)
out = []
best = None
for row in rows:
    r, of, pp = row.split("|")
    o, p = kv(of), kv(pp)
    of_steps, pp_steps = int(o["steps"]), int(p["steps"])
    of_ns_wall = float(o["wall_s"]) * 1e9 / (cells * of_steps)
    of_ns_cpu = float(o["cpu_s"]) * 1e9 / (cells * of_steps)
    pp_ns_wall = float(p["wall_s"]) * 1e9 / (cells * pp_steps)
    pp_ns_cpu = float(p["cpu_s"]) * 1e9 / (cells * pp_steps)
    of_err = abs(float(o["centreline_over_ubulk"]) / 1.5 - 1) * 100
    pp_err = abs(float(p["centreline_over_ubulk"]) / 1.5 - 1) * 100
    out.append((r, o, p, of_steps, pp_steps, of_ns_wall, of_ns_cpu, pp_ns_wall, pp_ns_cpu, of_err, pp_err))
with open(report, "w") as f:
    f.write("# Fluid solver side by side with OpenFOAM 1912 (pimpleFoam, serial)\n\n")
    f.write(f"Laminar plane channel of the seed (gap 1 mm, nu = 3e-6 m^2/s, bulk 0.3 m/s by mean-velocity forcing, "
            f"Re = 200 by eq 2.7), from plug flow to t = {end_time} s, {cells} cells each, 20 cells across the gap. "
            "OpenFOAM: the seed-style case benches/peers/openfoam-channel (15 x 3 x 1 mm, 0.1 x 0.1 x 0.05 mm cells, "
            "PISO with 2 correctors, GAMG pressure tolerance 1e-6, dt 2e-4 s). proppant: cubic 0.05 mm cells on a "
            "7.5 x 1.5 x 1 mm periodic box (its grid is cubic; the developed flow does not depend on the periodic "
            "lengths), FFT pressure solve (direct: the residual column is the max-norm residual it left), adaptive "
            "dt at CFL 0.5 (shortened to the explicit viscous limit). Runs alternate OpenFOAM, proppant, ... on a "
            "shared 2-core machine; cpu = user + sys seconds, which the other users' load disturbs less than wall "
            "time. Centre line: x-y mean profile, quadratic through the three cell centres nearest mid-gap, for both.\n\n")
    f.write("| round | code | steps | wall s | cpu s | ns/cell-step (wall) | ns/cell-step (cpu) | pressure tolerance | centre line / u_bulk | error vs 1.5 |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|\n")
    for (r, o, p, of_steps, pp_steps, ofw, ofc, ppw, ppc, ofe, ppe) in out:
        f.write(f"| {r} | OpenFOAM pimpleFoam | {of_steps} | {o['wall_s']} | {o['cpu_s']} | {ofw:.0f} | {ofc:.0f} | GAMG 1e-6 | {o['centreline_over_ubulk']} | {ofe:.4f} % |\n")
        f.write(f"| {r} | proppant | {pp_steps} | {p['wall_s']} | {p['cpu_s']} | {ppw:.0f} | {ppc:.0f} | {p['pressure_solver']} direct, residual {p['max_pressure_residual']} | {p['centreline_over_ubulk']} | {ppe:.4f} % |\n")
    f.write("\n| round | ratio OpenFOAM / proppant per cell-step (wall) | (cpu) |\n|---|---|---|\n")
    for (r, o, p, of_steps, pp_steps, ofw, ofc, ppw, ppc, ofe, ppe) in out:
        f.write(f"| {r} | {ofw / ppw:.2f} | {ofc / ppc:.2f} |\n")
    f.write("\nBar (issue 5): proppant at least 5x faster per cell-step at the same (or a tighter) pressure tolerance, "
            "with a centre-line velocity at least as accurate.\n")
# summary line from the round with the lowest wall-time ratio (the conservative one)
out.sort(key=lambda t: t[5] / t[7])
r, o, p, of_steps, pp_steps, ofw, ofc, ppw, ppc, ofe, ppe = out[0]
with open(report, "a") as f:
    f.write(f"\nSummary (round {r}, the lowest wall-time ratio): ratio {ofw / ppw:.2f} per cell-step (wall), "
            f"{ofc / ppc:.2f} (cpu); centre-line error OpenFOAM {ofe:.4f} %, proppant {ppe:.4f} %.\n")
print(f"cells={cells} openfoam_ns={ofw:.0f} proppant_ns={ppw:.0f} ratio={ofw / ppw:.2f} "
      f"centreline_err_openfoam={ofe:.4f} centreline_err_proppant={ppe:.4f}")
PY
# hand-written context of the stored runs (machine load, end time), if any
NOTES="$ROOT/reports/peers/fluid_notes.md"
if [ -f "$NOTES" ]; then { echo; cat "$NOTES"; } >> "$REPORT"; fi
rm -rf "$WORK"
