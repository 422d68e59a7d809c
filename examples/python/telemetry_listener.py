"""Prints a sweep live from its LCM telemetry (docs/TELEMETRY.md), with the vsbench package's
generated types:

    .venv/bin/python examples/python/telemetry_listener.py      # terminal 1
    build/cli/vsrun specs/examples/quickstart.yaml --force      # terminal 2

One line at the start and the end of the sweep, one per progress message, one per streamed
episode when it halts (its error from the first iteration to the last) and, at the end, what
arrived: episodes received against the publisher's count of rows sent. Exits when the sweep
ends (status 0), or after --timeout seconds (status 124).
"""

import argparse
import sys

from vsbench import telemetry


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", default=telemetry.DEFAULT_URL)
    ap.add_argument("--prefix", default="")
    ap.add_argument("--timeout", type=float, default=None, help="give up after S seconds")
    args = ap.parse_args()

    received = sent = 0
    first_error = {}
    ready = lambda: print(f"listening on {args.url}", flush=True)
    for channel, msg in telemetry.listen(args.url, args.prefix, timeout_s=args.timeout,
                                         ready=ready):
        if channel == "VS_SWEEP" and msg.event == msg.START:
            print(f"sweep {msg.name}: {msg.total} episodes on {msg.threads} threads", flush=True)
        elif channel == "VS_PROGRESS":
            eta = f"{msg.eta_s:.1f} s" if msg.eta_s >= 0 else "?"
            print(f"progress {msg.done}/{msg.total}  {msg.episodes_per_s:.0f} episodes/s  "
                  f"ETA {eta}  dropped {msg.messages_dropped}", flush=True)
        elif channel == "VS_EPISODES":
            received += msg.num_episodes
            sent = max(sent, msg.episodes_sent)
        elif channel == "VS_STATE":
            key = msg.episode_id
            first_error.setdefault(key, msg.mean_error_px)
            if msg.last:
                print(f"streamed #{key} {msg.controller} {msg.magnitude:g} {msg.depth}: error "
                      f"{first_error.pop(key):.3g} -> {msg.mean_error_px:.3g} px in "
                      f"{msg.iteration} iterations", flush=True)
        elif channel == "VS_SWEEP" and msg.event == msg.END:
            print(f"sweep end: done={msg.done} wall={msg.wall_s:.2f} s")
            print(f"episodes received={received} sent={sent} lost={sent - received}", flush=True)
            return 0
    print(f"timeout: episodes received={received} sent={sent}", flush=True)
    return 124


if __name__ == "__main__":
    sys.exit(main())
