"""vsplot's name for vsbench.plotting.metrics (the drawing code lives in the package, so that
vsplot and vsbench.Results.plot draw with the same functions)."""
import sys

from vsbench.plotting import metrics as _module

sys.modules[__name__] = _module
