"""Fig. 12: contacts and sliding contacts per radian per grain against angle.

python analysis/fig12_contact_orientation.py --dir PAPER_DIR --out fig12.png
"""

from _paper import main

main("fig12", __doc__)
