"""Fig. 3 of the paper: sliding contacts M_s against strain.

python analysis/fig03_sliding_contacts.py --run compression=RUN/biaxial_compression --out fig3.png
"""

from _runs import load_runs, parser
from granacoustics.paper.plots import sliding_figure

if __name__ == "__main__":
    args = parser(__doc__).parse_args()
    sliding_figure(load_runs(args.run)).savefig(args.out, dpi=150)
