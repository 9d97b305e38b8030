#!/usr/bin/env bash
# ctest slurm.example: submits scripts/flapir.sbatch through a one-node Slurm started here
# (slurmctld and slurmd with a private configuration, ports and state under WORK_DIR; munge for
# authentication). The job launches a run of the default design on two MPI ranks; it is sent
# USR1 as Slurm sends it before the time limit (--signal=B:USR1@300 and scancel --batch
# --signal=USR1 both signal the batch shell); the run stops checkpointed, the job requeues
# itself and resumes the run to its end. The results must equal one process's without MPI.
# Needs root (the daemons), slurm-wlm and munge; exits 77 (skipped) without them.
#
# Usage: check_slurm_example.sh FLAPIR_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
flapir=$1 source_dir=$2 work=$3

if [ "$(id -u)" -ne 0 ]; then echo "skipped: starting Slurm's daemons needs root"; exit 77; fi
for tool in slurmctld slurmd sbatch squeue scancel scontrol munge munged; do
  command -v "$tool" > /dev/null || { echo "skipped: $tool not installed (slurm-wlm, munge)"; exit 77; }
done

rm -rf "$work"
mkdir -p "$work/state" "$work/spool"
cd "$work"
fail() { echo "FAILED: $*"; for f in job-*.out slurmctld.log slurmd.log; do [ -e "$f" ] && { echo "== $f"; tail -40 "$f"; }; done; exit 1; }
# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1; shift
  for _ in $(seq $((seconds * 10))); do "$@" && return 0; sleep 0.1; done
  return 1
}

# munge: started unless one runs already (its key is made at installation; made here if not).
if ! munge -n > /dev/null 2>&1; then
  [ -e /etc/munge/munge.key ] || mungekey --create
  mkdir -p /run/munge
  chown munge:munge /run/munge /etc/munge/munge.key
  runuser -u munge -- /usr/sbin/munged
  wait_for 10 sh -c 'munge -n > /dev/null 2>&1' || fail "munged did not start"
fi

host=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" << EOF
ClusterName=flapirtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
SlurmctldPort=16917
SlurmdPort=16918
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
stop_slurm() {
  scancel --quiet --full --signal=KILL --partition=test 2> /dev/null || true
  scontrol shutdown 2> /dev/null || true
  for pid_file in slurmctld.pid slurmd.pid; do
    [ -e "$pid_file" ] && wait_for 10 sh -c "! kill -0 $(cat "$pid_file") 2> /dev/null" || true
  done
}
trap stop_slurm EXIT
slurmctld -i
slurmd
wait_for 30 sh -c '[ "$(sinfo -h -o %t)" = idle ]' || fail "the Slurm node did not become idle"

# The shipped default study, its budget cut (and the refinement's) so that it runs seconds.
sed -e "s|^design: default_design.yaml|design: $source_dir/configs/default_design.yaml|" \
    -e "s/max_evaluations: 10050 /max_evaluations: 1500 /" -e "s/max_evaluations: 300$/max_evaluations: 30/" \
    "$source_dir/configs/default.yaml" > run.yaml
[ "$(grep -c -e "design: $source_dir" -e "max_evaluations: 1500 " -e "max_evaluations: 30$" run.yaml)" = 3 ] ||
  fail "configs/default.yaml no longer has the lines this test cuts"
"$flapir" optimize run.yaml -o whole --threads 1 > whole.log 2>&1 || fail "the run without MPI failed"

job=$(FLAPIR=$flapir FLAPIR_MPIRUN_ARGS="--allow-run-as-root --oversubscribe" \
      sbatch --parsable --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --time=10 \
             --output="$work/job-%j.out" "$source_dir/scripts/flapir.sbatch" run.yaml run)
echo "submitted job $job"
wait_for 60 sh -c '[ "$(wc -l < run/fitness.csv 2> /dev/null || echo 0)" -ge 6 ]' || fail "the job did not start the run"
scancel --batch --signal=USR1 "$job"
# A requeued job becomes eligible two minutes later (Slurm's requeue delay).
wait_for 400 sh -c 'grep -q "state: finished" run/status.yaml 2> /dev/null' || fail "the run did not finish"
wait_for 30 sh -c '[ -z "$(squeue -h)" ]' || fail "the job did not end"

log=job-$job.out
grep -q "requeueing job $job to resume run" "$log" || fail "the job did not requeue itself after USR1"
grep -q "(requeued 1 times): resume run" "$log" || fail "the requeued job did not resume the run"
grep -q "the run finished: run" "$log" || fail "the requeued job did not finish the run"
grep -q "sessions: 2" run/status.yaml || fail "the run was not resumed once"
for f in pareto.csv best.yaml; do cmp "whole/$f" "run/$f" || fail "$f differs from the run without MPI"; done
without_time() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "time_s") c = i } { $c = ""; print }' "$1"; }
[ "$(without_time whole/evaluations.csv)" = "$(without_time run/evaluations.csv)" ] || fail "evaluations.csv differs"
echo "passed: job $job stopped at generation $(grep -o 'stopped at generation [0-9]*' "$log" | grep -o '[0-9]*$'), requeued, resumed and finished with the results of one process"
