#!/bin/bash
# Runs isph under Slurm's srun on a Slurm of one node made on this machine, and checks that it is the run
# that mpirun makes: the same short case (C100 at d/dx = 8, 4 time units) started by `srun -n 2` and by
# `mpiexec -np 2` must write the same history.csv, byte for byte, and summary.json must say 2 ranks.
#
#   usage: tools/slurm_check.sh [OUT_DIR]        (default results/slurm; as root, on Debian)
#
# It installs Debian's slurm-wlm and munge where missing, starts munged, slurmctld and slurmd for this host
# alone (its CPUs, a configuration in OUT_DIR/etc), and stops them at the end. For a machine or a container
# of one's own: on a cluster, Slurm is already there (README.md, "Particles over MPI ranks", a batch script).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=$(realpath -m "${1:-$ROOT/results/slurm}")
ISPH=$ROOT/build/isph
CASE=(cases/paper/C100.toml --set numerics.resolution=8 --set numerics.end_time=4
      --set output.snapshot_interval=0 --set output.plots=false --threads 1)

[ -x "$ISPH" ] || { echo "slurm_check: build isph first (make build)" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "slurm_check: run as root (it starts Slurm's daemons)" >&2; exit 2; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge >/dev/null
fi

rm -rf "$OUT"
mkdir -p "$OUT"/etc "$OUT"/spool/ctld "$OUT"/spool/d "$OUT"/log
HOST=$(hostname -s)
CPUS=$(nproc)
cat >"$OUT/etc/slurm.conf" <<EOF
ClusterName=isph-check
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=pmix
ReturnToService=2
StateSaveLocation=$OUT/spool/ctld
SlurmdSpoolDir=$OUT/spool/d
SlurmctldPidFile=$OUT/spool/slurmctld.pid
SlurmdPidFile=$OUT/spool/slurmd.pid
SlurmctldLogFile=$OUT/log/slurmctld.log
SlurmdLogFile=$OUT/log/slurmd.log
NodeName=$HOST CPUs=$CPUS State=UNKNOWN
PartitionName=check Nodes=$HOST Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
export SLURM_CONF=$OUT/etc/slurm.conf

stop() {
  for pidfile in "$OUT/spool/slurmd.pid" "$OUT/spool/slurmctld.pid"; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  [ -n "${MUNGED_STARTED:-}" ] && pkill -x munged || true
}
trap stop EXIT

if ! pgrep -x munged >/dev/null; then
  [ -f /etc/munge/munge.key ] || mungekey --create >/dev/null 2>&1 || /usr/sbin/create-munge-key -f
  mkdir -p /run/munge && chown munge:munge /run/munge 2>/dev/null || true
  munged --force
  MUNGED_STARTED=1
fi
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 30); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo

cd "$ROOT"
echo "srun --mpi=list:"; srun --mpi=list 2>&1 | sed 's/^/  /'
srun -n 2 --cpus-per-task=1 --export=ALL,OMP_NUM_THREADS=1 "$ISPH" run "${CASE[@]}" --out "$OUT/srun" \
  >"$OUT/srun.log" 2>&1
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 \
  mpiexec --oversubscribe -np 2 "$ISPH" run "${CASE[@]}" --out "$OUT/mpirun" >"$OUT/mpirun.log" 2>&1

ranks=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['ranks'])" "$OUT/srun/summary.json")
echo "srun's run: $ranks ranks"
[ "$ranks" = 2 ] || { echo "slurm_check: srun's run was not on 2 ranks" >&2; exit 1; }
if cmp "$OUT/srun/history.csv" "$OUT/mpirun/history.csv"; then
  echo "slurm_check: srun -n 2 and mpiexec -np 2 wrote the same history.csv"
else
  echo "slurm_check: srun's history differs from mpiexec's" >&2
  exit 1
fi
