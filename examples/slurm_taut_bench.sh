#!/bin/bash
# slurm_taut_bench.sh: the taut-bench sweep as a Slurm job array, one shard per array task.
#
#   mkdir -p sweep/logs   # Slurm opens the log file before the script runs
#   sbatch --array=1-64 examples/slurm_taut_bench.sh      # from the source tree, after a build
#   scripts/merge_runs.py --shards sweep/all sweep/shard-* && build/bench/taut-bench summarize sweep/all
#
# Each task runs shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT into its own directory
# with --resume, so a task that was requeued, preempted or stopped by its time limit carries on
# from its last finished (map, query) unit when it runs again (`scontrol requeue JOBID_TASK`, or
# the same sbatch line with --array set to the unfinished tasks). Edit ARGS for the sweep.
#SBATCH --job-name=taut-bench
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --output=sweep/logs/shard-%a.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=1-N}"
N="${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}"
# Every bundled map with a scenario file, all its problems (the paper's K and limits).
MAPS=$(cd data/scen && ls -- *.map.scen | sed 's/\.map\.scen$//' | paste -sd, -)
ARGS=(--maps "$MAPS" --scen data/scen --queries 0 --time-limit 10)
mkdir -p sweep/logs
exec build/bench/taut-bench "${ARGS[@]}" --shard "$SLURM_ARRAY_TASK_ID/$N" \
    --out "sweep/shard-$SLURM_ARRAY_TASK_ID" --resume --no-summary
