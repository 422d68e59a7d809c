"""vsplot: figures of the paper's kinds (Gans, Hutchinson & Corke, IJRR 2003, section 4) and a
one-page README.md for a vsbench results folder.

It reads only the results contract of docs/ARCHITECTURE.md ("Results"): episodes.csv, summary.csv,
trajectories/*.csv and manifest.json. Modules:

- contract, style, grids, figures, metrics: vsbench.plotting's modules under vsplot's names (the
  drawing code is the package's, shared with vsbench.Results.plot)
- animate:  `vsplot animate` (the drawing: vsbench.plotting.animate)
- summary:  the results/<name>/README.md writer
- main:     the command line
"""

import os
import sys

# The vsbench package of this checkout (python/vsbench: the drawing code, the manifest's reader,
# the outcome words the build generates from the C++ table), also when the package is not
# installed in the interpreter running vsplot.
_PACKAGE_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                             os.pardir, os.pardir, "python"))
if _PACKAGE_DIR not in sys.path:
    sys.path.insert(0, _PACKAGE_DIR)

__version__ = "0.1.0"
