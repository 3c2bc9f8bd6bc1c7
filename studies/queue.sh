#!/bin/bash
# Every study in the order its results are wanted: the reproduction at 32 x 32 and then at
# 64 x 64 (what the reproduction's verdicts need), then the slip-activation sweep. Each stage
# resumes where it stopped; start this again after any interruption.
#
#   studies/queue.sh [RUNS]    RUNS: ../runs beside the checkout by default
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
runs=${1:-$(dirname "$(dirname "$here")")/runs}
# each stage goes on past a refused packing of the one before (it says so in the log)
"$here/reproduction/run.sh" "$runs/reproduction" 1024 || echo "reproduction at 32 x 32: a packing was refused" >&2
"$here/reproduction/run.sh" "$runs/reproduction" 4096 || echo "reproduction at 64 x 64: a packing was refused" >&2
"$here/slip_activation/run.sh" "$runs/slip_activation"
