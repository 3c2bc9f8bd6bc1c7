"""What a movie of a recording costs: wall time and peak memory of `granacoustics movie`.

    .venv/bin/python benchmarks/movie_cost.py --recording REC [--reference REF] [--every 1]
        [--formats gif,mp4] [--repeats 3]

REC is a replay (e.g. of a sweep: its reference is found beside it). Each movie is
drawn by the command in a process of its own, the formats alternating in each round;
printed: the median seconds, the largest peak resident memory of the process, the
frames drawn and the grains, beside the goal (1024 grains, 600 frames: under a minute).
Run it on a quiet machine.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from granacoustics.storage.recording import RecordingFrames


def movie(recording, reference, out, every):
    """(seconds, peak resident MiB) of one `granacoustics movie` in a child process."""
    command = [sys.executable, "-m", "granacoustics.cli", "movie", str(recording), "--out", str(out), "--quiet"]
    command += ["--every", str(every)] + (["--reference", str(reference)] if reference else [])
    start = time.perf_counter()
    with tempfile.TemporaryFile() as errors:
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=errors)
        _, status, usage = os.wait4(child.pid, 0)  # this child's own resource usage
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode:
            errors.seek(0)
            sys.exit(f"granacoustics movie failed: {errors.read().decode()[-2000:]}")
    return time.perf_counter() - start, usage.ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--recording", type=Path, required=True)
    parser.add_argument("--reference", type=Path)
    parser.add_argument("--every", type=int, default=1)
    parser.add_argument("--formats", default="gif,mp4")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    formats = args.formats.split(",")
    if not set(formats) <= {"gif", "mp4"} or args.repeats < 1 or args.every < 1:
        parser.error("--formats among gif, mp4; --repeats and --every >= 1")
    if not args.recording.is_file():
        parser.error(f"--recording {args.recording}: no such file")
    with RecordingFrames(args.recording) as frames:
        drawn, grains = len(range(0, frames.frames, args.every)), len(frames.diameters)
    times, memory = {f: [] for f in formats}, {f: [] for f in formats}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeats):
            for fmt in formats:
                seconds, peak = movie(args.recording, args.reference, Path(tmp) / f"m{k}.{fmt}", args.every)
                times[fmt].append(seconds)
                memory[fmt].append(peak)
                print(f"  round {k + 1}: {fmt} {seconds:.1f} s", flush=True)
    print(f"{grains} grains, {drawn} frames, median of {args.repeats} (goal at 1024 grains, 600 frames: < 60 s)")
    for fmt in formats:
        print(f"  {fmt}: {statistics.median(times[fmt]):.1f} s, peak memory {max(memory[fmt]):.0f} MiB")


if __name__ == "__main__":
    main()
