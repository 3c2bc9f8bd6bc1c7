#!/bin/bash
# The slip-activation study (Eq. 13, Sec. 5.2): the paper's scene with slip activation over
# tau = 0.01 ... 10000 t_a, three packings each at 32 x 32, each a `granacoustics paper
# --seeds` ensemble with the reproduction's plan; tau = 0 is the reproduction's paper model
# (the same seeds). Resumable: run it again after any stop.
#
#   studies/slip_activation/run.sh [RUNS]   RUNS: ../runs/slip_activation beside the checkout
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-$(dirname "$root")/runs/slip_activation}
mkdir -p "$runs"

status=0
for tau in 0.01 0.1 1 10 100 1000 10000; do    # a refused packing does not stop the other taus
    echo "$(date -u +%FT%TZ) tau = $tau t_a, seeds 1-3" >&2
    "$root/.venv/bin/granacoustics" paper --scene "$here/scenes/tau_$tau.toml" --plan "$root/studies/reproduction/plan.toml" \
        --grains 1024 --seeds 1-3 --out "$runs/tau_${tau}_1024" --quiet > "$runs/tau_${tau}_1024.json" || status=1
    "$root/studies/prune.sh" "$runs/tau_${tau}_1024"
done
echo "$(date -u +%FT%TZ) done (status $status)" >&2
exit $status
