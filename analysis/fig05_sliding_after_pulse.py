"""Fig. 5: sliding contacts M_s after delta pulses of several p_a.

python analysis/fig05_sliding_after_pulse.py --dir PAPER_DIR --out fig5.png
"""

from _paper import main

main("fig5", __doc__)
