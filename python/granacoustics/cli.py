"""The `granacoustics` command: a thin layer over the package."""

import argparse
import json
import sys
import time

from .params import ParameterError


def _info(args):
    from importlib import metadata

    from mpi4py import MPI

    from . import __version__
    from ._plugin import plugin_path
    from .session import Session

    with Session() as session:
        styles = session.lmp.available_plugins()
        lammps_version = f"{session.version} (wheel lammps {metadata.version('lammps')})"
    info = {
        "granacoustics": __version__,
        "lammps": lammps_version,
        "mpi": MPI.Get_library_version().strip().splitlines()[0],
        "plugin": str(plugin_path()),
        "styles": [f"{kind} {name}" for kind, name in styles],
    }
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        for key, value in info.items():
            print(f"{key:14s} {', '.join(value) if isinstance(value, list) else value}")
    return 0


def _verify(args):
    from .verify import format_table, run_all

    start = time.perf_counter()
    checks = run_all(args.restitution, args.kt_over_kn, args.mu)
    elapsed = time.perf_counter() - start
    if args.json:
        print(json.dumps({"seconds": elapsed, "checks": [c.as_dict() for c in checks]}, indent=2))
    else:
        print(format_table(checks))
        failed = sum(not c.passed for c in checks)
        print(f"\n{len(checks) - failed}/{len(checks)} checks passed in {elapsed:.1f} s")
    return 0 if all(c.passed for c in checks) else 1


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granacoustics", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    info = commands.add_parser("info", help="LAMMPS version, MPI library, plugin path and styles")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(run=_info)

    verify = commands.add_parser("verify", help="check the contact law against analytic results")
    verify.add_argument("--restitution", type=float, default=0.92, help="binary restitution, in (0, 1]")
    verify.add_argument("--kt-over-kn", type=float, default=0.5, help="Kt/Kn of the lattice check, >= 0")
    verify.add_argument("--mu", type=float, default=0.2, help="friction ratio of the sliding checks, > 0")
    verify.add_argument("--json", action="store_true", help="print JSON")
    verify.set_defaults(run=_verify)

    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ParameterError as err:
        parser.exit(2, f"granacoustics {args.command}: error: {err}\n")


if __name__ == "__main__":
    sys.exit(main())
