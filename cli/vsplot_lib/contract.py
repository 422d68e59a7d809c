"""vsplot's name for vsbench.plotting.contract (the drawing code lives in the package, so that
vsplot and vsbench.Results.plot draw with the same functions)."""
import sys

from vsbench.plotting import contract as _module

sys.modules[__name__] = _module
