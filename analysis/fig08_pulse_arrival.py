"""Fig. 8: pulse arrival (time of max |v_x|) at every grain, grey levels.

python analysis/fig08_pulse_arrival.py --dir PAPER_DIR --out fig8.png
"""

from _paper import main

main("fig8", __doc__)
