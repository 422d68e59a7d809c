"""vsplot reads manifest.json with the vsbench package's one reader (vsbench.read_manifest): a
manifest vsrun's reader would refuse is a contract error (exit 2) naming the file; and the
outcome words vsplot draws with are the package's, generated from the C++ table."""

import json
import os

from conftest import run_vsplot
from vsplot_lib import style

from vsbench import _contract


def edit_manifest(folder, edit):
    path = os.path.join(folder, "manifest.json")
    with open(path) as f:
        m = json.load(f)
    edit(m)
    with open(path, "w") as f:
        json.dump(m, f)
    return path


def refused(folder, text):
    r = run_vsplot(folder)
    assert r.returncode == 2, r.stderr
    assert text in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(folder, "figures"))


def test_the_synthetic_manifest_is_one_vsrun_writes(synthetic_dir):
    from vsbench import read_manifest
    assert read_manifest(os.path.join(synthetic_dir, "manifest.json"))["manifest_version"] == \
        _contract.MANIFEST_VERSION


def test_another_manifest_version_is_refused(fresh_synthetic):
    path = edit_manifest(fresh_synthetic,
                         lambda m: m.update(manifest_version=_contract.MANIFEST_VERSION + 1))
    refused(fresh_synthetic, f"{path}: manifest_version {_contract.MANIFEST_VERSION + 1}, "
                             f"this vsbench reads {_contract.MANIFEST_VERSION}")
    edit_manifest(fresh_synthetic, lambda m: m.pop("manifest_version"))
    refused(fresh_synthetic, f"{path}: no manifest_version")


def test_a_missing_key_is_refused(fresh_synthetic):
    # files, iterations: keys vsrun's reader requires that vsplot did not ask for itself.
    for key in ("files", "iterations"):
        path = edit_manifest(fresh_synthetic, lambda m: m.pop(key))
        refused(fresh_synthetic, f"{path}: missing required key(s): {key} ")
        edit_manifest(fresh_synthetic, lambda m: m.update({key: {} if key == "files" else 0}))


def test_a_spec_stored_as_a_string_is_refused(fresh_synthetic):
    path = edit_manifest(fresh_synthetic, lambda m: m.update(spec=json.dumps(m["spec"])))
    refused(fresh_synthetic, f"{path}: 'spec' is not an object")


def test_outcome_words_are_the_generated_table():
    assert style.OUTCOMES == list(_contract.OUTCOMES)
    assert style.SUCCESS_OUTCOMES == tuple(_contract.SUCCESS_OUTCOMES)
