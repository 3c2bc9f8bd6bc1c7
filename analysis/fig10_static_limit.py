"""Fig. 10: pulse speed against |p_a| for slower and stopped states.

python analysis/fig10_static_limit.py --dir PAPER_DIR --out fig10.png
"""

from _paper import main

main("fig10", __doc__)
