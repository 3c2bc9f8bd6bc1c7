#!/bin/bash
# The reproduction study: each model's packings at 32 x 32 (and the paper's model at
# 64 x 64), in the order they are wanted, each a `granacoustics paper --seeds` ensemble.
# Resumable: run it again after any stop and it goes on where it stopped (finished
# packings are skipped, an unfinished one resumes at its last stage). Each packing's results
# go to studies/results/reproduction in the checkout (or $RESULTS/reproduction) as it
# finishes; a packing found there is not run again, so the study survives the loss of RUNS.
#
#   studies/reproduction/run.sh [RUNS] [SIZE]   RUNS: where the runs go (../runs/reproduction
#                                               beside the checkout by default); SIZE: 1024
#                                               (the five models), 4096 (the paper's at
#                                               64 x 64) or all (the default, in that order)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-$(dirname "$root")/runs/reproduction}
results=${RESULTS:-$root/studies/results}/reproduction
size=${2:-all}
case $size in 1024 | 4096 | all) ;; *) echo "SIZE = $size: must be 1024, 4096 or all" >&2; exit 2 ;; esac
mkdir -p "$runs"

status=0
study() {    # NAME SCENE GRAINS SEEDS; a model with a refused packing does not stop the others
    echo "$(date -u +%FT%TZ) $1 at $3 grains, seeds $4" >&2
    "$root/.venv/bin/granacoustics" paper --scene "$2" --plan "$here/plan.toml" --grains "$3" --seeds "$4" \
        --out "$runs/$1_$3" --results "$results/$1_$3" --quiet > "$runs/$1_$3.json" || status=1
    "$root/studies/prune.sh" "$runs/$1_$3"
}

if [ "$size" != 4096 ]; then
    study paper "$root/scenes/paper.toml" 1024 1-4
    study defaults "$here/scenes/defaults.toml" 1024 1-4
    study paper_rolling_0.01 "$here/scenes/paper_rolling_0.01.toml" 1024 1-4
    study paper_rolling_0.05 "$here/scenes/paper_rolling_0.05.toml" 1024 1-4
    study paper_dt_tc23 "$here/scenes/paper_dt_tc23.toml" 1024 1-4
fi
if [ "$size" != 1024 ]; then
    study paper "$root/scenes/paper.toml" 4096 1-2
fi
echo "$(date -u +%FT%TZ) done (status $status)" >&2
exit $status
