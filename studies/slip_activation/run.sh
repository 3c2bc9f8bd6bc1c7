#!/bin/bash
# The slip-activation study (Eq. 13, Sec. 5.2): the paper's scene with slip activation over
# tau = 0.01 ... 10000 t_a, three packings each at 32 x 32, each a `granacoustics paper
# --seeds` ensemble with the reproduction's plan; tau = 0 is the reproduction's paper model
# (the same seeds). Resumable: run it again after any stop. Each packing's results go to
# studies/results/slip_activation in the checkout (or $RESULTS/slip_activation) as it finishes;
# a packing found there is not run again.
#
#   studies/slip_activation/run.sh [RUNS] [GRAINS] [TAU...]
#       RUNS: ../runs/slip_activation beside the checkout; GRAINS: 1024 (32 x 32) by default;
#       TAU: the taus (t_a) to run, in that order, each one of scenes/tau_TAU.toml; all by default
# At another size, tau = 0 is the paper model at that size (studies/reproduction/run.sh 4096
# makes it for 64 x 64 with seeds 1-2; give it seeds 1-3 for this sweep's packings).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-$(dirname "$root")/runs/slip_activation}
results=${RESULTS:-$root/studies/results}/slip_activation
grains=${2:-1024}
case $grains in '' | *[!0-9]*) echo "GRAINS = $grains: must be a number of grains" >&2; exit 2 ;; esac
# the decades in an order that spans them early: a sweep cut short already brackets the
# window the paper argues for (10 and 1000 first, then the small taus, where the curve can
# be kept: the largest, where it departs further, last)
taus=(10 1000 0.1 1 0.01 100 10000)
if [ $# -gt 2 ]; then taus=("${@:3}"); fi
for tau in "${taus[@]}"; do
    if [ ! -f "$here/scenes/tau_$tau.toml" ]; then
        echo "TAU = $tau: no scenes/tau_$tau.toml; one of: $(cd "$here/scenes" && ls tau_*.toml | sed 's/tau_//; s/\.toml//' | sort -g | xargs)" >&2
        exit 2
    fi
done
mkdir -p "$runs"

status=0
# a refused packing does not stop the other taus
for tau in "${taus[@]}"; do
    echo "$(date -u +%FT%TZ) tau = $tau t_a at $grains grains, seeds 1-3" >&2
    "$root/.venv/bin/granacoustics" paper --scene "$here/scenes/tau_$tau.toml" --plan "$root/studies/reproduction/plan.toml" \
        --grains "$grains" --seeds 1-3 --out "$runs/tau_${tau}_$grains" \
        --results "$results/tau_${tau}_$grains" --quiet > "$runs/tau_${tau}_$grains.json" || status=1
    "$root/studies/prune.sh" "$runs/tau_${tau}_$grains"
done
echo "$(date -u +%FT%TZ) done (status $status)" >&2
exit $status
