#!/bin/bash
# Frees the disk of finished packings' replay recordings. A packing of 32 x 32 holds 1.4 GB
# of them (its 136 replays) beside 0.65 GB of checkpoints and states, and the studies' 45
# packings would not fit on the disk. Every number the studies report comes from what
# stays: a packing's measurements (summary.json, measurements.json) and sliding contacts
# (fabric.json); every replay is bitwise the same when made again from the checkpoints and
# states that stay (granacoustics replay; or remove the packing's summary.json and run its
# study again, which makes its sweeps again). The recordings of the paper model's first
# packing stay: docs/reproduction draws Fig. 8 and its movie from them.
#
#   studies/prune.sh OUT...    each OUT a `granacoustics paper --seeds` directory
set -euo pipefail
for out in "$@"; do
    for packing in "$out"/seed_*; do
        [ -f "$packing/summary.json" ] && [ -f "$packing/fabric.json" ] || continue
        case "$packing" in */reproduction/paper_1024/seed_1) continue ;; esac
        # a packing restored from its kept results has no sweeps
        if [ -d "$packing/sweeps" ]; then find "$packing/sweeps" -name '*.h5' -delete; fi
    done
done
