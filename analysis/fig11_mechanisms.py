"""Fig. 11: deforming, static, non-sliding and undeformed pulse speeds (compression).

python analysis/fig11_mechanisms.py --dir PAPER_DIR --out fig11.png
"""

from _paper import main

main("fig11", __doc__)
