"""Fig. 13: pulse speed of the stopped state (Kn = 2000 p*).

python analysis/fig13_stiffness.py --dir PAPER_DIR --out fig13.png
"""

from _paper import main

main("fig13", __doc__)
