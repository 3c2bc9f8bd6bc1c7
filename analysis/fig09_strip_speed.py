"""Fig. 9: arrival times against x and the strip method's fit.

python analysis/fig09_strip_speed.py --dir PAPER_DIR --out fig9.png
"""

from _paper import main

main("fig9", __doc__)
