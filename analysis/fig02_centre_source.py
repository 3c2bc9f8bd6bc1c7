"""Fig. 2: arrival of a perturbation from the centre grain (grey levels, Eq. 2).

python analysis/fig02_centre_source.py --dir PAPER_DIR --out fig2.png
"""

from _paper import main

main("fig2", __doc__)
