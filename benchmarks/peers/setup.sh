#!/bin/sh
# The peers of benchmarks/peers/peers.py: LIGGGHTS 3.8 and YADE 2023.02a from
# Debian (bookworm). The benchmark's own set-up, not part of granacoustics'
# install; also needs coreutils' stdbuf, which Debian always has.
#
#   benchmarks/peers/setup.sh
set -eu

if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
$sudo apt-get update
$sudo apt-get install -y --no-install-recommends liggghts yade

# what peers.py calls, and the versions it was written for
liggghts -log none -h | head -n 1
yade --version | head -n 1
command -v stdbuf
