"""``vsbench.run`` and ``vsbench.validate``: the vsrun of this build, from Python.

Both run vsrun as a child process, so a spec runs exactly as on the command line (same files,
same bytes, the same errors word for word) and a law that crashes cannot take a Jupyter
kernel with it. Python laws named in the spec run in vsrun's embedded interpreter, from their
files (`python: "file.py:Class"`), not from the calling interpreter's memory.
"""

import json
import os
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
    if proc.returncode == 130:
        raise KeyboardInterrupt(message)
    raise RunError(f"vsrun failed (exit {proc.returncode}):\n{message}")


def validate(spec, set=None):
    """Checks a spec (path or dict) as `vsrun validate` does; raises SpecError with vsrun's
    messages if it is wrong. Returns the number of episodes its grid has."""
    with _SpecFile(spec) as sf:
        proc = subprocess.run([vsrun_path(), "validate", sf.path, *_overrides(set)],
                              capture_output=True, text=True, env=_child_env())
        if proc.returncode != 0:
            _fail(proc, sf)
        # "<path>: ok (N episodes)"
        return int(proc.stdout.rsplit("(", 1)[1].split()[0])


def run(spec, out="results", set=None, threads=None, force=False, plots=False,
        telemetry=False, resume=False, shard=None):
    """Runs a spec (a path, or a dict with the same keys) and returns its Results (load()).

    out: the results root (results/<name>/ is written); set: {"key.path": value} overrides,
    as vsrun --set; threads: worker threads (default: all cores); force: replace an existing
    results folder; plots: draw the figures with vsplot; shard: "K/N" (the shard's folder is
    returned). Raises SpecError (exit 2), RunError (exit 1) or KeyboardInterrupt (130). A run
    whose expectations fail (exit 3) still returns its Results; see results.expectations.
    """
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
        proc = subprocess.run(args + [sf.path] + _overrides(set), capture_output=True, text=True,
                              env=_child_env())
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


