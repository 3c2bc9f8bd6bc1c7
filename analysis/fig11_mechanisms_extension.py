"""Fig. 11 for the extension test.

python analysis/fig11_mechanisms_extension.py --dir PAPER_DIR --out fig11_extension.png
"""

from _paper import main

main("fig11_extension", __doc__)
