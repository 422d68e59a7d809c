"""A law module whose import does not end by itself (tests/python/test_python_laws.py): it says
that it started, then sleeps, which an interrupt's KeyboardInterrupt does not break."""

import sys
import time

print("slow_import: importing", file=sys.stderr, flush=True)
time.sleep(600)


class Slow:
    def __init__(self, options):
        pass

    def command(self, obs, goal):
        return None
