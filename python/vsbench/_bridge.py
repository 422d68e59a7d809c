"""The Python half of vsrun's controller bridge (cli/python_bridge/): finds a spec entry's class
and builds the objects its methods get. Called from C++ with the GIL held; not a public API.
"""

import hashlib
import importlib
import importlib.util
import json
import os
import sys
import traceback

import numpy as np

from .law import Goal, Intrinsics, Numerical, Observation, Options

_modules = {}  # absolute file path -> module, so two entries of one file share it


class LawSourceError(Exception):
    """The entry's `python:` names no usable class (a spec error: exit 2)."""


def _import_file(path):
    path = os.path.realpath(path)
    if path in _modules:
        return _modules[path]
    if not os.path.isfile(path):
        raise LawSourceError(f"no such file '{path}'")
    name = "_vsbench_law_" + hashlib.sha256(path.encode()).hexdigest()[:16]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None:
        raise LawSourceError(f"'{path}' is not a Python source file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    folder = os.path.dirname(path)
    if folder not in sys.path:
        sys.path.insert(0, folder)  # the law's own helper modules next to it import as usual
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    _modules[path] = module
    return module


def load_class(target, base_dir):
    """The class named by `target`: "path/to/file.py:Class" (relative to base_dir, the spec's
    folder) or "package.module:Class" (imported with base_dir first on sys.path)."""
    where, sep, cls_name = target.rpartition(":")
    if not sep or not where or not cls_name:
        raise LawSourceError(f"'{target}' is not 'file.py:Class' or 'package.module:Class'")
    try:
        if where.endswith(".py") or "/" in where or os.sep in where:
            module = _import_file(os.path.join(base_dir, where))
        else:
            if base_dir not in sys.path:
                sys.path.insert(0, base_dir)
            module = importlib.import_module(where)
    except LawSourceError:
        raise
    except BaseException as e:
        text = "".join(traceback.format_exception(type(e), e, e.__traceback__))
        raise LawSourceError(f"importing '{where}' failed:\n{text.rstrip()}") from None
    cls = getattr(module, cls_name, None)
    if cls is None:
        public = sorted(n for n, v in vars(module).items()
                        if isinstance(v, type) and not n.startswith("_"))
        raise LawSourceError(f"'{where}' has no class '{cls_name}'"
                             + (f" (it has: {', '.join(public)})" if public else ""))
    if not callable(getattr(cls, "command", None)):
        raise LawSourceError(f"'{target}' has no method command(self, obs, goal)")
    return cls


def source_file(target, base_dir):
    """The file of the module that defines the class of `target` ("" if it has none): its bytes
    are part of the spec's hash (core/results/manifest.h)."""
    cls = load_class(target, base_dir)
    path = getattr(sys.modules.get(cls.__module__), "__file__", None)
    return os.path.realpath(path) if path else ""


def make_options(gains, focal_px, u0_px, v0_px, params_json):
    """What the class's __init__ gets (C++ calls the class itself, so that a traceback from
    __init__ starts in the law)."""
    return Options(np.array(gains, dtype=float), Intrinsics(focal_px, u0_px, v0_px),
                   json.loads(params_json))


def format_exception(etype, value, tb):
    """The traceback of an exception the law raised (its frames only: C++ called it)."""
    return "".join(traceback.format_exception(etype, value, tb)).rstrip()


# What the C++ side calls per episode and iteration.
GOAL = Goal
OBSERVATION = Observation
NUMERICAL = Numerical
