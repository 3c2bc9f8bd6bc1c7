"""Fig. 7: perturbed v_x of grains near the right wall, the centre, the left wall.

python analysis/fig07_perturbed_velocity.py --dir PAPER_DIR --out fig7.png
"""

from _paper import main

main("fig7", __doc__)
