# Sourced by the LIGGGHTS side-by-side scripts (liggghts_dem.sh, liggghts_pour.sh): installs
# LIGGGHTS (Debian package `liggghts`) if missing, lets Open MPI run as root, and sets
# LIGGGHTS_MPI: LIGGGHTS with 2 MPI ranks (context for the 2-thread speed-up) runs only when
# the load average is below the core count, since on an oversubscribed machine busy-polling
# ranks take 8x longer; LIGGGHTS_MPI=1 forces them, LIGGGHTS_MPI=0 skips them.
LIGGGHTS_MPI="${LIGGGHTS_MPI:-auto}"
if [ "$LIGGGHTS_MPI" = auto ]; then
    LIGGGHTS_MPI=$(awk -v n="$(nproc)" '{print ($1 < n) ? 1 : 0}' /proc/loadavg)
fi
if ! command -v liggghts >/dev/null 2>&1; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y liggghts
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
