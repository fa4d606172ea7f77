#!/bin/bash
# ReCoLab on a Slurm cluster: one experiment, evaluated by MPI ranks (rank 0 runs evolution and the run database).
#
#   sbatch --export=ALL,EXPERIMENT=my-experiment.json,RUN_DB=runs/my-run.db recolab.sbatch
#
# The job is requeueable: if Slurm preempts or requeues it (or a node fails), the next start finds RUN_DB and
# resumes from the last committed generation, giving exactly the results of an uninterrupted run.
#
# Sizing: evaluations are the cost, so use many tasks; each task is one MPI rank evaluating one robot at a time
# (RECOLAB_THREADS > 1 lets each rank use several cores with --cpus-per-task). Rank 0 is light (selection, SQLite).
#SBATCH --job-name=recolab
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=20
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=recolab-%j.log

set -euo pipefail

# Environment hints: load your site's OpenMPI module if recolab is not the system package (Debian: openmpi-bin).
#   module load openmpi/4.1
EXPERIMENT="${EXPERIMENT:?set EXPERIMENT=path/to/experiment.json (or a preset name: ch3, ch4, ch5)}"
RUN_DB="${RUN_DB:?set RUN_DB=path/to/run.db}"
THREADS="${RECOLAB_THREADS:-${SLURM_CPUS_PER_TASK:-1}}"
TIMEOUT="${RECOLAB_EVAL_TIMEOUT:-1800}"   # seconds one evaluation may take before its rank is declared lost
GENERATIONS="${GENERATIONS:-}"             # optional: override the experiment's generation count

gen_args=()
[ -n "$GENERATIONS" ] && gen_args=(--generations "$GENERATIONS")

# srun starts the ranks under Slurm (use "mpirun --enable-recovery" instead to let the job survive a dead rank).
if [ -f "$RUN_DB" ]; then
  echo "$(date): resuming $RUN_DB"
  srun recolab-cli resume "$RUN_DB" --executor mpi --threads "$THREADS" --eval-timeout "$TIMEOUT" "${gen_args[@]}"
else
  echo "$(date): starting $EXPERIMENT -> $RUN_DB"
  if [ -f "$EXPERIMENT" ]; then src=("$EXPERIMENT"); else src=(--preset "$EXPERIMENT"); fi
  srun recolab-cli evolve "${src[@]}" --executor mpi --threads "$THREADS" --eval-timeout "$TIMEOUT" \
    "${gen_args[@]}" -o "$RUN_DB"
fi
echo "$(date): done"; recolab-cli stats "$RUN_DB" | tail -n 3
