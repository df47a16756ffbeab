#!/bin/bash
# One big Monte-Carlo study over the tasks of a Slurm job (`areabench run --distribute truths`,
# bench/mpi/README.md). Every task runs the same runs in lockstep and computes its share of each
# Monte-Carlo loop; task 0 writes the database. Submit from the repository checkout (on a
# filesystem every node sees at the same path):
#   sbatch bench/mpi/slurm_study.sbatch SUITE
# e.g. SUITE = bench/mpi/study-yoyo-mc.json. The problem specs of SUITE should say threads=1
# (mc_threads=1 for linear_tl_path): one task per core, and the tasks' cores are all Slurm gives.
#SBATCH --job-name=areabench-study
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=areabench-study-%j.log
set -euo pipefail
suite=${1:?usage: sbatch bench/mpi/slurm_study.sbatch SUITE}
areabench=${AREABENCH:-$SLURM_SUBMIT_DIR/build/cli/areabench}
# SQLite needs working POSIX locks: a node-local or lock-capable scratch, copied back at the end.
db=${DB:-/scratch/$USER/areabench-study-$SLURM_JOB_ID.sqlite}
mkdir -p "$(dirname "$db")"
# PMIx (or PMI-2: --mpi=pmi2) lets areabench see it was started by a launcher (PMIX_RANK / PMI_SIZE).
srun --mpi=pmix "$areabench" run "$suite" --db "$db" --distribute truths --no-progress-bar
cp "$db" "$SLURM_SUBMIT_DIR/results/"
