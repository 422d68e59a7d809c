"""A law whose import leaves a mark: the file named by $VSBENCH_TEST_MARK is created, and a line
goes to stderr (tests/python/test_python_laws.py checks what vsrun says before it)."""

import os
import sys

print("marks_import: imported", file=sys.stderr, flush=True)
if os.environ.get("VSBENCH_TEST_MARK"):
    open(os.environ["VSBENCH_TEST_MARK"], "w").close()


class Marks:
    def __init__(self, options):
        pass

    def command(self, obs, goal):
        return None
