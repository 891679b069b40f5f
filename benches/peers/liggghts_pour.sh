#!/usr/bin/env bash
# Side-by-side DEM timing on the user's path (issue 23): a poured polydisperse bed through
# `proppant run` (benches/peers/pour.toml, the library's default numerics; random-dense
# placement) and LIGGGHTS 3.8 (benches/peers/in.dem_pour; insert/pack), both five sizes
# 0.40-0.60 mm in equal numbers, run alternately in one script. Both: N grains at solid fraction 0.24 in a closed 15 x 15 x H mm
# box of six plane walls (H = 20.2 mm x N / 16 000), Hertz with history, e 0.5, mu 0.6,
# E 5e6 Pa, nu 0.3, rho 2600, dt 1e-6 s, NSTEPS steps (default 100 000: fall and settle).
#
# Usage: benches/peers/liggghts_pour.sh                 (N = 16 000 and 50 000)
#        NS=16000 NSTEPS=20000 REPEATS=2 benches/peers/liggghts_pour.sh
# Writes reports/peers/pour.md and ends with the lines
#   pour N=<n> liggghts_ns=<x> proppant_ns=<y> ratio=<liggghts/proppant> threads=1
#   pour N=<n> liggghts_ns=<x> proppant_ns=<y> speedup=<proppant 1 / 2 threads> threads=2
# (ns per particle-step: LIGGGHTS' `Loop time`, proppant's time loop as `proppant run`
# prints it, over N x NSTEPS). Installs LIGGGHTS (Debian package `liggghts`) if missing.
# Run by hand, not by CI.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
NS="${NS:-16000 50000}"
NSTEPS="${NSTEPS:-100000}"
REPEATS="${REPEATS:-1}"
# LIGGGHTS installed, LIGGGHTS_MPI set (2 ranks only on an idle machine)
source "$here/liggghts_setup.sh"
cd "$root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# build once and copy the executable, so later edits of the sources cannot change a run
cargo build --release --bin proppant >/dev/null 2>&1
cp "$root/target/release/proppant" "$work/proppant"

scene_for() { # n -> path of the scene with n grains (count and box height scaled)
    local n=$1 h
    h=$(awk -v n="$n" 'BEGIN{printf "%.6e", 20.2e-3 * n / 16000}')
    sed -e "s/^count = 3200/count = $((n / 5))/" -e "s/20\.2e-3/$h/g" -e "s/pour N=16000/pour N=$n/" \
        -e "s/^end = 0\.1$/end = $(awk -v s="$NSTEPS" 'BEGIN{printf "%.6e", s * 1e-6}')/" \
        "$here/pour.toml" > "$work/pour_$n.toml"
    echo "$work/pour_$n.toml"
}

run_liggghts() { # n procs -> "ns ke_trans contacts mean_z"
    local n=$1 procs=$2 log="$work/lig.log"
    if [ "$procs" = 1 ]; then
        (cd "$work" && liggghts -in "$here/in.dem_pour" -var N "$n" -var NSTEPS "$NSTEPS" \
            -echo none -log none > "$log" 2>&1)
    else
        (cd "$work" && mpirun -np "$procs" liggghts -in "$here/in.dem_pour" -var N "$n" \
            -var NSTEPS "$NSTEPS" -echo none -log none > "$log" 2>&1)
    fi
    awk -v n="$n" -v steps="$NSTEPS" '
        /^Loop time of/ { loop=$4 }
        /^FINAL KE_trans/ { ke=$4; gsub(",", "", $13); c=$13; z=$NF; if (z == "m") z=$(NF-1) }
        END { printf "%.3f %s %s %s\n", 1e9*loop/(n*steps), ke, c, z }' "$log"
}

run_proppant() { # n threads -> "ns ke_trans contacts mean_z"
    local n=$1 threads=$2 log="$work/prop.log" out="$work/prop_out"
    rm -rf "$out"
    RAYON_NUM_THREADS=$threads "$work/proppant" run "$(scene_for "$n")" --out "$out" > "$log" 2>/dev/null
    local wall
    wall=$(sed -n 's/.* steps to t = .* in \([0-9.]*\) s;.*/\1/p' "$log")
    awk -F, -v n="$n" -v steps="$NSTEPS" -v wall="$wall" '
        NR == 1 { for (i=1;i<=NF;i++) col[$i]=i; next }
        { ke=$col["kinetic_energy_J"]; c=$col["pair_contacts"]; z=$col["mean_position_z_m"] }
        END { printf "%.3f %s %s %s\n", 1e9*wall/(n*steps), ke, c, z }' "$out/series.csv"
    grep '^time per stage' "$log" | sed "s/^/    proppant N=$n threads=$threads: /" >&2
}

mkdir -p "$root/reports/peers"
report="$root/reports/peers/pour.md"
summary=()
{
    echo "# A poured polydisperse bed through \`proppant run\` and LIGGGHTS 3.8"
    echo
    echo "Produced by \`benches/peers/liggghts_pour.sh\` on $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load average at start $(cut -d' ' -f1-3 /proc/loadavg)."
    echo "$(liggghts -in /dev/null -echo none -log none 2>&1 | grep -m1 -o 'LIGGGHTS (Version[^)]*)' || echo 'LIGGGHTS version unknown'); proppant commit $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')."
    echo
    echo "Scene: \`benches/peers/pour.toml\` (random-dense placement) and \`benches/peers/in.dem_pour\` (insert/pack), five sizes 0.40-0.60 mm in equal numbers, solid fraction 0.24 in a closed 15 x 15 x H mm box of six plane walls, Hertz with history, e 0.5, mu 0.6, E 5e6 Pa, nu 0.3, rho 2600, dt 1e-6 s, $NSTEPS steps. Runs alternate the two codes ($REPEATS repeat(s)); ns per particle-step of the time loop. Compare ratios, not absolute times (the machine is shared). Coordination number = 2 x pair contacts / N; the bed statistic is the mean centre height."
    echo
    echo "| N | run | code | threads/ranks | ns per particle-step | final KE_trans [J] | pair contacts | mean centre height [m] |"
    echo "|---|---|---|---|---|---|---|---|"
} > "$report"
for n in $NS; do
    best_l1=""; best_p1=""; best_l2=""; best_p2=""; c_l=""; c_p=""; z_l=""; z_p=""
    for rep in $(seq 1 "$REPEATS"); do
        jobs=("liggghts 1" "proppant 1")
        [ "$LIGGGHTS_MPI" = 1 ] && jobs+=("liggghts 2")
        jobs+=("proppant 2")
        for job in "${jobs[@]}"; do
            code=${job% *}; t=${job#* }
            if [ "$code" = liggghts ]; then
                res=$(run_liggghts "$n" "$t")
            else
                res=$(run_proppant "$n" "$t")
            fi
            read -r ns ke c z <<< "$res"
            echo "| $n | $rep | $code | $t | $ns | $ke | $c | $z |" >> "$report"
            echo "pour N=$n run=$rep $code threads=$t ns_per_particle_step=$ns KE_trans=$ke contacts=$c mean_z=$z" >&2
            min() { awk -v a="$1" -v b="$2" 'BEGIN{print (a==""||b<a)?b:a}'; }
            case "${code:0:1}$t" in
                l1) best_l1=$(min "$best_l1" "$ns"); c_l=$c; z_l=$z ;;
                p1) best_p1=$(min "$best_p1" "$ns"); c_p=$c; z_p=$z ;;
                l2) best_l2=$(min "$best_l2" "$ns") ;;
                p2) best_p2=$(min "$best_p2" "$ns") ;;
            esac
        done
    done
    ratio=$(awk -v a="$best_l1" -v b="$best_p1" 'BEGIN{printf "%.3f", a/b}')
    speedup=$(awk -v a="$best_p1" -v b="$best_p2" 'BEGIN{printf "%.3f", a/b}')
    lspeedup="n/a"
    if [ -n "$best_l2" ]; then
        lspeedup=$(awk -v a="$best_l1" -v b="$best_l2" 'BEGIN{printf "%.3f", a/b}')
    else
        best_l2="not run (load average >= cores)"
    fi
    dz=$(awk -v a="$z_l" -v b="$z_p" 'BEGIN{printf "%.2f", 100*(b-a)/a}')
    dc=$(awk -v a="$c_l" -v b="$c_p" 'BEGIN{printf "%.2f", 100*(b-a)/a}')
    summary+=("pour N=$n liggghts_ns=$best_l1 proppant_ns=$best_p1 ratio=$ratio threads=1")
    summary+=("pour N=$n liggghts_ns=$best_l2 proppant_ns=$best_p2 speedup=$speedup threads=2")
    {
        echo
        echo "N = $n (best of $REPEATS): LIGGGHTS 1 rank $best_l1 ns, proppant 1 thread $best_p1 ns: ratio LIGGGHTS/proppant = **$ratio** (bar >= 2);"
        echo "proppant 2 threads $best_p2 ns: speed-up **$speedup** x (bar >= 1.8; LIGGGHTS 2 ranks $best_l2 ns, speed-up $lspeedup x);"
        echo "mean centre height proppant vs LIGGGHTS $dz % (bed height bar: within 1 %), pair contacts (mean coordination number) $dc % (bar: within 3 %)."
        echo
        echo "| N | run | code | threads/ranks | ns per particle-step | final KE_trans [J] | pair contacts | mean centre height [m] |"
        echo "|---|---|---|---|---|---|---|---|"
    } >> "$report"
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
