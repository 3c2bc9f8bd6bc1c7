"""Fig. 14: pulse speeds of stopped states along the compression.

python analysis/fig14_load.py --dir PAPER_DIR --out fig14.png
"""

from _paper import main

main("fig14", __doc__)
