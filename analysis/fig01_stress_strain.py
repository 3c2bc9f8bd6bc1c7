"""Fig. 1 of the paper: stress-strain curves of the biaxial runs.

    python analysis/fig01_stress_strain.py --run compression=RUN/biaxial_compression \
        --run extension=RUN/biaxial_extension --out fig1.png
"""

from _runs import load_runs, parser
from granacoustics.paper.plots import stress_strain_figure

if __name__ == "__main__":
    args = parser(__doc__).parse_args()
    stress_strain_figure(load_runs(args.run)).savefig(args.out, dpi=150)
