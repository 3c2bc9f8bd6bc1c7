#!/bin/bash
# The reproduction study: each model's packings at 32 x 32 (and the paper's model at
# 64 x 64 and 48 x 48), in the order they are wanted, each a `granacoustics paper --seeds` ensemble.
# Resumable: run it again after any stop and it goes on where it stopped (finished
# packings are skipped, an unfinished one resumes at its last stage). Each packing's results
# go to studies/results/reproduction in the checkout (or $RESULTS/reproduction) as it
# finishes; a packing found there is not run again, so the study survives the loss of RUNS.
#
#   studies/reproduction/run.sh [RUNS] [WHICH]  RUNS: where the runs go (../runs/reproduction
#                                               beside the checkout by default); WHICH: 1024
#                                               (the six models), 4096 (the paper's at
#                                               64 x 64), 2304 (the paper's at 48 x 48), all
#                                               (the default, in that order) or
#                                               one model, NAME_GRAINS (e.g. paper_1024)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-$(dirname "$root")/runs/reproduction}
results=${RESULTS:-$root/studies/results}/reproduction
which=${2:-all}
# NAME SCENE GRAINS SEEDS, in the order they are wanted; SCENE from the checkout's root
models="paper scenes/paper.toml 1024 1-4
defaults studies/reproduction/scenes/defaults.toml 1024 1-4
paper_rolling_0.01 studies/reproduction/scenes/paper_rolling_0.01.toml 1024 1-4
paper_rolling_0.05 studies/reproduction/scenes/paper_rolling_0.05.toml 1024 1-4
paper_dt_tc23 studies/reproduction/scenes/paper_dt_tc23.toml 1024 1-4
paper_walls_impedance studies/reproduction/scenes/paper_walls_impedance.toml 1024 1-4
paper scenes/paper.toml 4096 1-2
paper scenes/paper.toml 2304 1-2"
chosen=$(echo "$models" | while read -r name scene grains seeds; do
    case $which in all | "$grains" | "${name}_$grains") echo "$name $scene $grains $seeds" ;; esac
done)
if [ -z "$chosen" ]; then
    names=$(echo "$models" | while read -r name _ grains _; do printf '%s ' "${name}_$grains"; done)
    echo "WHICH = $which: must be 1024, 4096, 2304, all or one of ${names% }" >&2
    exit 2
fi
mkdir -p "$runs"

status=0
study() {    # NAME SCENE GRAINS SEEDS; a model with a refused packing does not stop the others
    echo "$(date -u +%FT%TZ) $1 at $3 grains, seeds $4" >&2
    "$root/.venv/bin/granacoustics" paper --scene "$2" --plan "$here/plan.toml" --grains "$3" --seeds "$4" \
        --out "$runs/$1_$3" --results "$results/$1_$3" --quiet > "$runs/$1_$3.json" < /dev/null || status=1
    "$root/studies/prune.sh" "$runs/$1_$3"
}

while read -r name scene grains seeds; do
    study "$name" "$root/$scene" "$grains" "$seeds"
done <<< "$chosen"
echo "$(date -u +%FT%TZ) done (status $status)" >&2
exit $status
