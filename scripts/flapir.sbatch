#!/bin/bash
# FlapIR on a Slurm cluster: one optimisation run spread over the MPI ranks of a job, stopped
# cleanly before the time limit and resubmitted until it finishes.
#
#   sbatch scripts/flapir.sbatch RUN_FILE [RUN_DIR]      (RUN_DIR default: results/<run file name>)
#
# Each job launches the run, or resumes it when RUN_DIR already holds it, on every task of the
# allocation: one MPI rank per task, --cpus-per-task evaluation threads per rank. Rank 0 writes
# the run directory, which must be on a filesystem every node sees. Five minutes before the time
# limit Slurm sends USR1 to this script, which forwards it to mpirun, which forwards it to every
# rank: the run stops after the generation in flight, checkpointed (exit 138), and this script
# requeues its job (same resources, same log file, appended), which then resumes the run. A run
# that stops for any other reason is not requeued.
#
# Settings (environment, e.g. sbatch --export=ALL,FLAPIR=/opt/flapir/bin/flapir ...):
#   FLAPIR                     the executable (default: flapir on PATH)
#   FLAPIR_MPIRUN_ARGS         extra mpirun options (e.g. --allow-run-as-root, --mca ...)
#   FLAPIR_MAX_REQUEUES        requeues at most (default 20)
#   FLAPIR_RANK0_THREADS       rank 0's own evaluation threads (default: --cpus-per-task like the
#                              others); --cpus-per-task - 1 leaves its dispatching thread a core,
#                              0 makes it dispatch only (for one CPU per task; README "Cluster runs")
#   FLAPIR_NODE_LEADERS        auto (default: on beyond 512 workers), on or off: the workers of a
#                              node grouped under a leader (README "Cluster runs")
# The resource lines below are an example; sbatch's own options override them.
#SBATCH --job-name=flapir
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=4
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --output=flapir-%j.out
#SBATCH --open-mode=append
#SBATCH --requeue
set -u

run_file=${1:?usage: sbatch flapir.sbatch RUN_FILE [RUN_DIR]}
run_dir=${2:-results/$(basename "${run_file%.*}")}
flapir=${FLAPIR:-flapir}
read -r -a mpirun_args <<< "${FLAPIR_MPIRUN_ARGS:-}"
requeues=${SLURM_RESTART_COUNT:-0}
max_requeues=${FLAPIR_MAX_REQUEUES:-20}
threads=${SLURM_CPUS_PER_TASK:-1}
placement=()
[ -n "${FLAPIR_RANK0_THREADS:-}" ] && placement=(--rank0-threads "$FLAPIR_RANK0_THREADS")
[ -n "${FLAPIR_NODE_LEADERS:-}" ] && placement+=(--node-leaders "$FLAPIR_NODE_LEADERS")

if [ -e "$run_dir/run.yaml" ]; then
  command=(resume "$run_dir" --threads "$threads" "${placement[@]}")
else
  command=(optimize "$run_file" -o "$run_dir" --threads "$threads" "${placement[@]}")
fi
echo "flapir job $SLURM_JOB_ID (requeued $requeues times): ${command[*]} on $SLURM_NTASKS ranks x $threads threads"

# One rank per task, each bound to its --cpus-per-task cores.
mpirun --map-by "slot:PE=$threads" --bind-to core "${mpirun_args[@]}" "$flapir" "${command[@]}" &
mpirun_pid=$!
trap 'echo "time limit near: stopping after the generation in flight"; kill -USR1 "$mpirun_pid"' USR1
while :; do  # a trapped signal ends `wait` early; wait again until mpirun has exited
  wait "$mpirun_pid"
  code=$?
  kill -0 "$mpirun_pid" 2> /dev/null || break
done

case $code in
  0) echo "flapir: the run finished: $run_dir" ;;
  138)
    if [ "$requeues" -lt "$max_requeues" ]; then
      echo "flapir: stopped before the time limit; requeueing job $SLURM_JOB_ID to resume $run_dir"
      scontrol requeue "$SLURM_JOB_ID"
    else
      echo "flapir: stopped; requeued $max_requeues times, not again (resume: sbatch flapir.sbatch $run_file $run_dir)"
    fi ;;
  *) echo "flapir: exit $code, not requeued; after reading this log, resume with: sbatch flapir.sbatch $run_file $run_dir" ;;
esac
exit "$code"
