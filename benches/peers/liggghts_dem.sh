#!/usr/bin/env bash
# Side-by-side DEM timing: LIGGGHTS 3.8 and proppant on the same scene, run alternately.
#
# Scene (both codes): monodisperse spheres d = 0.5 mm, rho 2600, E 5e6 Pa, nu 0.3, e 0.5,
# mu 0.6, Hertz with tangential history, gravity, a closed box of 6 plane walls, N spheres on
# a simple-cubic lattice (a = 0.6 mm, solid fraction 0.303) settling, dt = 1e-6 s, skin
# 0.25 mm, LIGGGHTS' deterministic jitter velocity V0 = 0.05 m/s (in.dem_lattice header).
# LIGGGHTS input: benches/peers/in.dem_lattice (a copy of the shared peers input).
# proppant: the `dem` bench executable with `lattice NX NY NZ V0 NSTEPS half-step` (LIGGGHTS'
# half-step damping, i.e. the identical contact law and integrator).
#
# Usage: benches/peers/liggghts_dem.sh            (N = 5 000 and 50 000, 20 000 steps)
#        NSTEPS=2000 REPEATS=2 benches/peers/liggghts_dem.sh
# Writes reports/peers/dem.md and ends with one line per N:
#   N=<n> liggghts_ns=<x> proppant_ns=<y> ratio=<liggghts/proppant> threads=1
# Installs LIGGGHTS (Debian package `liggghts`) if missing. Run by hand, not by CI.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
NSTEPS="${NSTEPS:-20000}"
REPEATS="${REPEATS:-1}"
V0=0.05
# LIGGGHTS installed, LIGGGHTS_MPI set (2 ranks only on an idle machine)
source "$here/liggghts_setup.sh"
cd "$root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# build once and copy the executable, so later edits of the sources cannot change a run
exe="$(cargo bench --bench dem --no-run 2>&1 | sed -n 's/.*Executable .*(\(.*\)).*/\1/p' | tail -1)"
[ -x "$root/$exe" ] && exe="$root/$exe"
cp "$exe" "$work/proppant_dem"

run_liggghts() { # nx ny nz procs -> "ns ke_trans ke_rot contacts"
    local nx=$1 ny=$2 nz=$3 procs=$4 n=$(( $1 * $2 * $3 )) log
    log="$work/lig.log"
    if [ "$procs" = 1 ]; then
        (cd "$work" && liggghts -in "$here/in.dem_lattice" -var NX "$nx" -var NY "$ny" -var NZ "$nz" \
            -var V0 "$V0" -var NSTEPS "$NSTEPS" -echo none -log none > "$log" 2>&1)
    else
        (cd "$work" && mpirun -np "$procs" liggghts -in "$here/in.dem_lattice" -var NX "$nx" -var NY "$ny" \
            -var NZ "$nz" -var V0 "$V0" -var NSTEPS "$NSTEPS" -echo none -log none > "$log" 2>&1)
    fi
    awk -v n="$n" -v steps="$NSTEPS" '
        /^Loop time of/ { loop=$4 }
        /^FINAL KE_trans/ { ke=$4; kr=$8; c=$13 }
        END { printf "%.3f %s %s %s\n", 1e9*loop/(n*steps), ke, kr, c }' "$log"
}

run_proppant() { # nx ny nz threads -> "ns ke_trans ke_rot contacts"
    local log="$work/prop.log"
    RAYON_NUM_THREADS=$4 "$work/proppant_dem" lattice "$1" "$2" "$3" "$V0" "$NSTEPS" half-step > "$log" 2>/dev/null
    awk '
        /^PROPPANT/ { for (i=1;i<=NF;i++) if ($i ~ /^ns_per_particle_step=/) { split($i,a,"="); ns=a[2] } }
        /^FINAL KE_trans/ { ke=$4; kr=$8; c=$13 }
        END { printf "%.3f %s %s %s\n", ns, ke, kr, c }' "$log"
}

mkdir -p "$root/reports/peers"
report="$root/reports/peers/dem.md"
summary=()
{
    echo "# DEM side by side: LIGGGHTS 3.8 and proppant"
    echo
    echo "Produced by \`benches/peers/liggghts_dem.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load average at start $(cut -d' ' -f1-3 /proc/loadavg)."
    echo "$(liggghts -in /dev/null -echo none -log none 2>&1 | grep -m1 -o 'LIGGGHTS (Version[^)]*)' || echo 'LIGGGHTS version unknown'); proppant commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')."
    echo
    echo "Scene: spheres d = 0.5 mm on a simple-cubic lattice (a = 0.6 mm) settling in a box of 6 plane walls, rho 2600, E 5e6 Pa, nu 0.3, e 0.5, mu 0.6, Hertz with history, gravity, dt = 1e-6 s, $NSTEPS steps, V0 = $V0 m/s. Runs alternate LIGGGHTS and proppant ($REPEATS repeat(s)); times are wall time of the time loop per particle-step (LIGGGHTS' \`Loop time\`, proppant's loop after set-up). Compare ratios, not absolute times (the machine is shared)."
    echo
    echo "| N | run | code | threads/ranks | ns per particle-step | final KE_trans [J] | final KE_rot [J] | pair contacts |"
    echo "|---|---|---|---|---|---|---|---|"
} > "$report"
for dims in "25 20 10" "50 40 25"; do
    set -- $dims
    n=$(( $1 * $2 * $3 ))
    best_l1=""; best_p1=""; best_l2=""; best_p2=""; ke_l=""; ke_p=""
    for rep in $(seq 1 "$REPEATS"); do
        jobs=("liggghts 1" "proppant 1")
        [ "$LIGGGHTS_MPI" = 1 ] && jobs+=("liggghts 2")
        jobs+=("proppant 2")
        for job in "${jobs[@]}"; do
            set -- $dims
            code=${job% *}; t=${job#* }
            if [ "$code" = liggghts ]; then
                res=$(run_liggghts "$1" "$2" "$3" "$t")
            else
                res=$(run_proppant "$1" "$2" "$3" "$t")
            fi
            read -r ns ke kr c <<< "$res"
            echo "| $n | $rep | $code | $t | $ns | $ke | $kr | $c |" >> "$report"
            echo "N=$n run=$rep $code threads=$t ns_per_particle_step=$ns KE_trans=$ke KE_rot=$kr contacts=$c" >&2
            key="${code:0:1}$t"
            case $key in
                l1) best_l1=$(awk -v a="$best_l1" -v b="$ns" 'BEGIN{print (a==""||b<a)?b:a}'); ke_l=$ke ;;
                p1) best_p1=$(awk -v a="$best_p1" -v b="$ns" 'BEGIN{print (a==""||b<a)?b:a}'); ke_p=$ke ;;
                l2) best_l2=$(awk -v a="$best_l2" -v b="$ns" 'BEGIN{print (a==""||b<a)?b:a}') ;;
                p2) best_p2=$(awk -v a="$best_p2" -v b="$ns" 'BEGIN{print (a==""||b<a)?b:a}') ;;
            esac
        done
    done
    ratio=$(awk -v a="$best_l1" -v b="$best_p1" 'BEGIN{printf "%.3f", a/b}')
    speedup=$(awk -v a="$best_p1" -v b="$best_p2" 'BEGIN{printf "%.3f", a/b}')
    if [ -n "$best_l2" ]; then
        lspeedup=$(awk -v a="$best_l1" -v b="$best_l2" 'BEGIN{printf "%.3f", a/b}')
    else
        best_l2="not run (load average >= cores)"; lspeedup="n/a"
    fi
    ke_diff=$(awk -v a="$ke_l" -v b="$ke_p" 'BEGIN{printf "%.2f", 100*(b-a)/a}')
    summary+=("N=$n liggghts_ns=$best_l1 proppant_ns=$best_p1 ratio=$ratio threads=1")
    {
        echo
        echo "N = $n (best of $REPEATS): LIGGGHTS 1 rank $best_l1 ns, proppant 1 thread $best_p1 ns: ratio LIGGGHTS/proppant = **$ratio** (bar >= 2, i.e. proppant <= 0.5x LIGGGHTS);"
        echo "proppant 2 threads $best_p2 ns: speed-up **$speedup** x (bar >= 1.3; LIGGGHTS 2 ranks $best_l2 ns, speed-up $lspeedup x);"
        echo "final translational KE proppant vs LIGGGHTS: $ke_diff % (bar: within 5 %)."
        echo
        echo "| N | run | code | threads/ranks | ns per particle-step | final KE_trans [J] | final KE_rot [J] | pair contacts |"
        echo "|---|---|---|---|---|---|---|---|"
    } >> "$report"
    echo "N=$n proppant 2-thread speed-up=$speedup liggghts 2-rank speed-up=$lspeedup KE_trans difference=$ke_diff%"
done
sed -i '$d' "$report"; sed -i '$d' "$report"
{
    echo
    echo "Summary lines:"
    echo
    echo '```'
    printf '%s\n' "${summary[@]}"
    echo '```'
} >> "$report"
printf '%s\n' "${summary[@]}"
