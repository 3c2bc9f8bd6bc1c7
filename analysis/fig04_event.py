"""Fig. 4 of the paper: M_s and kinetic energy around the largest event of a run.

python analysis/fig04_event.py --run compression=RUN/biaxial_compression --out fig4.png [--rows 200]
"""

from _runs import load_runs, parser
from granacoustics.paper.plots import event_figure

if __name__ == "__main__":
    p = parser(__doc__)
    p.add_argument("--rows", type=int, default=200, help="rows of the time series in the zoom")
    args = p.parse_args()
    (series,) = load_runs(args.run[:1]).values()
    event_figure(series, args.rows).savefig(args.out, dpi=150)
