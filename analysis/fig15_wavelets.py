"""Fig. 15: speed of the wavelet of Eq. 14 against the delta pulse's.

python analysis/fig15_wavelets.py --dir PAPER_DIR --out fig15.png
"""

from _paper import main

main("fig15", __doc__)
