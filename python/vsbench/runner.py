"""``vsbench.run`` and ``vsbench.validate``: the vsrun of this build, from Python.

Both run vsrun as a child process, so a spec runs exactly as on the command line (same files,
same bytes, the same errors word for word) and a law that crashes cannot take a Jupyter
kernel with it. Python laws named in the spec run in vsrun's embedded interpreter, from their
files (`python: "file.py:Class"`); a class given as ``laws={"name": SomeClass}`` (defined in a
notebook cell, say) is written to such a file first, pickled by value (``_law_file``).
"""

import hashlib
import json
import os
import pickle
import signal
import subprocess
import sys
import tempfile


_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
_REPO = os.path.dirname(os.path.dirname(_PACKAGE_DIR))


class SpecError(ValueError):
    """vsrun refused the spec (exit 2). The message is vsrun's: file:line:column: key: why."""


class RunError(RuntimeError):
    """The run failed (exit 1), e.g. a Python law raised: the message has its traceback."""


def vsrun_path():
    """The vsrun binary: $VSRUN, else <repository>/build/cli/vsrun ($VS_BUILD_DIR/cli/vsrun)."""
    for candidate in (os.environ.get("VSRUN"),
                      os.path.join(os.environ["VS_BUILD_DIR"], "cli", "vsrun")
                      if os.environ.get("VS_BUILD_DIR") else None,
                      os.path.join(_REPO, "build", "cli", "vsrun")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    raise FileNotFoundError("vsrun not found: build it (./vs setup) or set VSRUN to its path")


class _SpecFile:
    """A spec given as a path, or as a dict written to a temporary file for vsrun to read.

    A dict is written as JSON (YAML reads it as is) in the current folder, so that relative
    paths in it (python: "laws/my_law.py:MyLaw") mean what they mean to the caller."""

    def __init__(self, spec):
        self.temp = None
        if isinstance(spec, dict):
            fd, self.temp = tempfile.mkstemp(prefix=".vsbench-spec-", suffix=".yaml", dir=os.getcwd())
            with os.fdopen(fd, "w") as f:
                json.dump(spec, f, indent=2)
                f.write("\n")
            self.path = self.temp
        else:
            self.path = os.fspath(spec)

    def tidy(self, text):
        """vsrun's messages, naming "<dict>" instead of the temporary file."""
        return text.replace(self.temp, "<dict>") if self.temp else text

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.temp and os.path.exists(self.temp):
            os.remove(self.temp)


def _child_env():
    """vsrun's environment: its Python laws run with this interpreter's packages."""
    env = dict(os.environ)
    env.setdefault("VSBENCH_PYTHON", sys.executable)
    return env


LAW_FOLDER = ".vsbench_laws"


def _law_file(cls, folder):
    """The `python:` target of a module file in `folder` that defines `cls`: "path:Class".

    A class of a notebook cell lives in the kernel's memory, and vsrun's interpreter is another
    process. The class is pickled by value (cloudpickle: its methods' code and what they use
    of the notebook's globals; modules such as numpy by name, imported again in vsrun), and the
    file holds the pickle: a module like any other, whose bytes vsrun names and hashes. The
    file's name is the pickle's sha256, so the same class gives the same file and the same spec
    hash (for --resume and shards); an edited class, another file. The files stay in `folder`
    (`.vsbench_laws/` of the current folder): the resolved spec names them, and a rerun needs
    them."""
    if not isinstance(cls, type) or not callable(getattr(cls, "command", None)):
        raise TypeError(f"laws=: {cls!r} is not a class with command(self, obs, goal)")
    module = sys.modules.get(cls.__module__)
    source = getattr(module, "__file__", None)
    if cls.__module__ != "__main__" and source and getattr(module, cls.__name__, None) is cls:
        return f"{os.path.realpath(source)}:{cls.__name__}"  # a module's class: its own file
    try:
        import cloudpickle
    except ImportError as e:
        raise ImportError("vsbench.run(laws=...) pickles the classes with cloudpickle: "
                          "pip install cloudpickle (./vs setup installs it)") from e
    data = cloudpickle.dumps(cls, protocol=pickle.HIGHEST_PROTOCOL)
    digest = hashlib.sha256(data).hexdigest()[:16]
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(os.path.abspath(folder), f"{cls.__name__}_{digest}.py")
    if not os.path.exists(path):
        text = (f"# Written by vsbench.run: the class {cls.__qualname__} of {cls.__module__},\n"
                "# pickled by value with cloudpickle (python/vsbench/runner.py, _law_file).\n"
                "import pickle\n\n"
                f"{cls.__name__} = pickle.loads(bytes.fromhex(\n    \"{data.hex()}\"))\n")
        fd, temp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(temp, path)  # whole or not at all
    return f"{path}:{cls.__name__}"


def _law_entries(laws):
    """The controllers entries of laws={"name": Class or (Class, options)}."""
    entries = []
    for name, law in (laws or {}).items():
        cls, options = law if isinstance(law, tuple) else (law, None)
        entry = {"name": name, "python": _law_file(cls, LAW_FOLDER)}
        if options:
            entry["options"] = dict(options)
        entries.append(entry)
    return entries


def _with_laws(spec, laws):
    """`spec` with the entries of `laws` after its controllers: a dict spec gets them in its
    own list, a spec file as --set 'controllers+=[...]'. Returns (spec, extra --set args)."""
    entries = _law_entries(laws)
    if not entries:
        return spec, []
    if isinstance(spec, dict):
        spec = dict(spec)
        controllers = spec.get("controllers", [])
        spec["controllers"] = ([controllers] if isinstance(controllers, str) else list(controllers)) + entries
        return spec, []
    return spec, ["--set", "controllers+=" + json.dumps(entries)]


def _overrides(values):
    args = []
    for key, value in (values or {}).items():
        # The value is YAML; JSON is YAML, so numbers, strings, lists and dicts pass through.
        args += ["--set", f"{key}={json.dumps(value)}"]
    return args


def _fail(proc, spec_file):
    message = spec_file.tidy((proc.stderr or "").strip())
    if proc.returncode == 2:
        raise SpecError(message)
    if proc.returncode in (130, 143):
        raise KeyboardInterrupt(message)
    if proc.returncode < 0:
        # Killed by a signal: a law that crashed (vsrun's last line names it and the episode).
        try:
            name = signal.Signals(-proc.returncode).name
        except ValueError:
            name = f"signal {-proc.returncode}"
        raise RunError(f"vsrun died of {name}:\n{message}")
    raise RunError(f"vsrun failed (exit {proc.returncode}):\n{message}")


def validate(spec, set=None, laws=None):
    """Checks a spec (path or dict) as `vsrun validate` does; raises SpecError with vsrun's
    messages if it is wrong. Returns the number of episodes its grid has. laws: as run()'s."""
    spec, law_args = _with_laws(spec, laws)
    with _SpecFile(spec) as sf:
        proc = subprocess.run([vsrun_path(), "validate", sf.path, *law_args, *_overrides(set)],
                              capture_output=True, text=True, env=_child_env())
        if proc.returncode != 0:
            _fail(proc, sf)
        # "<path>: ok (N episodes)"
        return int(proc.stdout.rsplit("(", 1)[1].split()[0])


def run(spec, out="results", set=None, threads=None, force=False, plots=False,
        telemetry=False, resume=False, shard=None, laws=None):
    """Runs a spec (a path, or a dict with the same keys) and returns its Results (load()).

    out: the results root (results/<name>/ is written); set: {"key.path": value} overrides,
    as vsrun --set; threads: worker threads (default: all cores); force: replace an existing
    results folder; plots: draw the figures with vsplot; shard: "K/N" (the shard's folder is
    returned); laws: {"name": SomeClass} or {"name": (SomeClass, {options})}, classes of this
    interpreter (a notebook cell's too) run as controllers entries of that name after the
    spec's (written to .vsbench_laws/ first: _law_file). Raises SpecError (exit 2), RunError
    (exit 1, or vsrun killed by a signal: a law that crashed) or KeyboardInterrupt (130, 143).
    A run whose expectations fail (exit 3) still returns its Results; see results.expectations.
    """
    spec, law_args = _with_laws(spec, laws)
    args = [vsrun_path(), "--out", os.fspath(out), "--quiet"]
    if threads is not None:
        args += ["--threads", str(int(threads))]
    if force:
        args.append("--force")
    if not plots:
        args.append("--no-plots")
    if not telemetry:
        args.append("--no-telemetry")
    if resume:
        args.append("--resume")
    if shard is not None:
        args += ["--shard", str(shard)]
    with _SpecFile(spec) as sf:
        proc = subprocess.run(args + [sf.path] + law_args + _overrides(set), capture_output=True,
                              text=True, env=_child_env())
        if proc.returncode not in (0, 3):
            _fail(proc, sf)
    # vsrun's last word on a run: "<name>: N episodes, S successful, in T s -> <folder>"
    lines = [l for l in proc.stdout.splitlines() if " episodes, " in l and " -> " in l]
    if not lines:
        raise RunError(f"vsrun said nothing about where it wrote the results:\n{proc.stdout}")
    from .results import load
    results = load(lines[-1].rsplit(" -> ", 1)[1].strip())
    results.returncode = proc.returncode
    results.log = proc.stdout
    return results


