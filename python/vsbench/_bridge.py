"""The Python half of vsrun's controller bridge (cli/python_bridge/): finds a spec entry's class
and builds the objects its methods get. Called from C++ with the GIL held; not a public API.
"""

import hashlib
import importlib
import importlib.machinery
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


_did_you_mean = None  # vsrun's (core/spec/did_you_mean.h), given by configure()


def configure(did_you_mean, current_law, refuse_process_calls):
    """Called once by vsrun when it starts the interpreter: its did-you-mean, a function
    naming the law the calling thread is in, and whether this interpreter is vsrun's own
    (whose process calls are refused, below)."""
    global _did_you_mean
    _did_you_mean = did_you_mean
    if refuse_process_calls:
        _refuse_process_calls(current_law)


# What a law must not do to the process that runs it: end it (os._exit skips vsrun's exit
# codes and cleanup: exit 0 with no results), copy it (a forked child runs on with vsrun's
# sweep and may commit results beside the parent), or replace it (exec*). Each raises instead,
# naming the law. os.system, subprocess and os.posix_spawn start other programs and stay.
_REFUSED = ("_exit", "fork", "forkpty", "execv", "execve", "execl", "execle", "execlp",
            "execlpe", "execvp", "execvpe")


def _refuse_process_calls(current_law):
    import posix
    import pty

    def refusal(name):
        def refused(*args, **kwargs):
            raise RuntimeError(
                f"{current_law()}: os.{name}() is refused in a law run by vsrun: it would "
                f"{'end' if name == '_exit' else 'copy' if 'fork' in name else 'replace'} vsrun "
                "itself, its results half made (docs/EXTENDING.md, 'What a law may not do')")
        refused.__name__ = name
        return refused

    for name in _REFUSED:
        for module in (os, posix):
            if hasattr(module, name):
                setattr(module, name, refusal(name))
    pty.fork = refusal("fork")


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
        near = _did_you_mean(cls_name, public) if _did_you_mean and public else ""
        raise LawSourceError(f"'{where}' has no class '{cls_name}'"
                             + (f", did you mean '{near}'?" if near else "")
                             + (f" (it has: {', '.join(public)})" if public else ""))
    if not callable(getattr(cls, "command", None)):
        raise LawSourceError(f"'{target}' has no method command(self, obs, goal)")
    return cls


def locate(target, base_dir):
    """The file that defines the module of `target`, found as import would find it but without
    running anything (no package __init__ either): what vsrun names and hashes before it
    imports the class. "" if it is not found (the import then says why)."""
    where, sep, cls_name = target.rpartition(":")
    if not sep or not where or not cls_name:
        return ""
    if where.endswith(".py") or "/" in where or os.sep in where:
        return os.path.realpath(os.path.join(base_dir, where))
    if where in sys.modules:
        return os.path.realpath(getattr(sys.modules[where], "__file__", None) or "")
    search = [base_dir] + [p for p in sys.path if p != base_dir]
    spec = None
    for part in where.split("."):
        spec = importlib.machinery.PathFinder.find_spec(part, search)
        if spec is None:
            return ""
        search = list(spec.submodule_search_locations or [])
    return os.path.realpath(spec.origin) if spec and spec.origin and spec.has_location else ""


def source_file(target, base_dir):
    """The file of the module that defines the class of `target` ("" if it has none): its bytes
    are part of the spec's hash (core/results/manifest.h)."""
    cls = load_class(target, base_dir)
    path = getattr(sys.modules.get(cls.__module__), "__file__", None)
    if not path or cls.__module__ == "__main__":
        # A class of no module file of its own (a notebook's, pickled by value into the file
        # vsbench.run wrote): the file it was loaded from.
        path = locate(target, base_dir)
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
