"""Where a packing blows up against the validator's timestep limit.

    .venv/bin/python benchmarks/timestep_limit.py --run RUN [--factors 1.0,1.1,1.2,1.3,1.5]

RUN is a biaxial run. Its checkpoint ckpt_00002 is stepped at multiples of the scene's
stable_timestep (the validator bypassed) for 100 contact times; printed: the
largest kinetic energy over that time relative to the start.
"""

import argparse
from pathlib import Path

from granacoustics.errors import ParameterError
from granacoustics.model.scene import load_scene
from granacoustics.runs.verify import kinetic_energy_growth


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", type=Path, required=True)
    parser.add_argument("--factors", default="1.0,1.1,1.2,1.3,1.5")
    args = parser.parse_args()
    try:
        law = load_scene(args.run / "scene.toml").law
        factors = [float(f) for f in args.factors.split(",")]
    except (ParameterError, OSError) as error:
        parser.error(str(error))
    except ValueError:
        parser.error(f"--factors must be numbers separated by commas, got {args.factors!r}")
    if not all(0.0 < f < float("inf") for f in factors):
        parser.error(f"--factors must be finite and > 0, got {args.factors}")
    for factor in factors:
        growth = kinetic_energy_growth(args.run, factor * law.stable_timestep)
        print(f"dt = {factor:g} x limit: kinetic energy grows {growth:.3g} times")


if __name__ == "__main__":
    main()
