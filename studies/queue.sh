#!/bin/bash
# Every study in the order its results are wanted, each stage resuming where it stopped; start
# this again after any interruption: the paper's model at 32 x 32 (the reproduction's baseline
# and the slip-activation sweep's tau = 0); the sweep's five decades from 0.01 to 1000 t_a; the
# other 32 x 32 models, so that the reproduction's report can be made from kept results alone
# (short packings, like the sweep's, that add up over any number of sessions); 64 x 64, whose
# long packings span sessions (carried between machines, carry.py), then 48 x 48 between the
# two sizes, so that a row's trend with size has three points; the sweep's 100 and
# 10000 t_a, between and beyond decades where the stress curve has departed already.
#
# It first restores into RUNS the unfinished packings carried from another machine
# (carry.py; CARRY: studies/carry in the checkout by default) that RUNS does not hold.
#
#   studies/queue.sh [RUNS]    RUNS: ../runs beside the checkout by default
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
runs=${1:-$(dirname "$(dirname "$here")")/runs}
carry=${CARRY:-$here/carry}
if [ -d "$carry" ]; then "$(dirname "$here")/.venv/bin/python" "$here/carry.py" restore "$carry" "$runs"; fi
# each stage goes on past a refused packing of the one before (it says so in the log)
"$here/reproduction/run.sh" "$runs/reproduction" paper_1024 || echo "the paper's model at 32 x 32: a packing was refused" >&2
"$here/slip_activation/run.sh" "$runs/slip_activation" 1024 10 1000 0.1 1 0.01 || echo "slip activation: a packing was refused" >&2
"$here/reproduction/run.sh" "$runs/reproduction" 1024 || echo "reproduction at 32 x 32: a packing was refused" >&2
"$here/reproduction/run.sh" "$runs/reproduction" 4096 || echo "reproduction at 64 x 64: a packing was refused" >&2
"$here/reproduction/run.sh" "$runs/reproduction" 2304 || echo "reproduction at 48 x 48: a packing was refused" >&2
"$here/slip_activation/run.sh" "$runs/slip_activation" 1024 100 10000
