"""Fig. 6: the biased random walk with a fence (Sec. 3.3).

python analysis/fig06_random_walk.py --dir PAPER_DIR --out fig6.png
"""

from _paper import main

main("fig6", __doc__)
