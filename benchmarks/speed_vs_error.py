"""Speed against error, from a checkout: ``svgfacets bench`` writing into benchmarks/.

Run from anywhere: ``python benchmarks/speed_vs_error.py`` (``--quick`` drops
the 512 level, the 800 x 800 tori and takes 3 timing rounds; ``--levels`` and
``--runs`` as for ``svgfacets bench``). Writes ``benchmarks/speed_vs_error.md``
and, when matplotlib imports, ``benchmarks/speed_vs_error.png``. The code is
:mod:`svgfacets.measure.bench`; the method is in benchmarks/README.md.
"""

import sys
from pathlib import Path

from svgfacets.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "-o", str(Path(__file__).resolve().parent), *sys.argv[1:]]))
