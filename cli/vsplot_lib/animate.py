"""vsplot animate RESULTS --episode STEM: one recorded episode as an animation (the drawing is
vsbench.plotting.animate's, shared with vsbench.Results.animate)."""

import argparse
import os
import sys

from vsbench.plotting.animate import (DEFAULT_DPI, DEFAULT_FPS, DEFAULT_FRAMES, build,  # noqa: F401
                                      frame_iterations, write)

from . import contract, style


def _parser():
    p = argparse.ArgumentParser(
        prog="vsplot animate",
        description="Animate one recorded episode of a results folder: a GIF (Pillow), and an "
                    "MP4 when ffmpeg is present.")
    p.add_argument("results", help="a results folder (results/<name>)")
    p.add_argument("--episode", help="the recorded episode: its trajectory file name without "
                                     ".csv (<controller>_<task>_<mag>_<depth>_<sigma>_<trial>); "
                                     "may be left out when only one was recorded")
    p.add_argument("--out", help="folder (default RESULTS/figures)")
    p.add_argument("--frames", type=int, default=DEFAULT_FRAMES,
                   help=f"at most this many frames (default {DEFAULT_FRAMES})")
    p.add_argument("--fps", type=int, default=DEFAULT_FPS,
                   help=f"frames per second (default {DEFAULT_FPS})")
    p.add_argument("--dpi", type=int, default=DEFAULT_DPI,
                   help=f"resolution (default {DEFAULT_DPI})")
    p.add_argument("--no-mp4", action="store_true", help="the GIF only, even with ffmpeg")
    p.add_argument("-q", "--quiet", action="store_true")
    return p


def main(argv):
    args = _parser().parse_args(argv)
    import matplotlib
    style.apply_rcparams(matplotlib)
    try:
        if args.frames < 1 or args.fps < 1 or args.dpi < 10:
            raise contract.ContractError("--frames and --fps must be >= 1, --dpi >= 10")
        results = contract.load_results(args.results)
        refs = {r.stem: r for r in results.trajectories}
        if not refs:
            raise contract.ContractError(f"{args.results}: no recorded episodes "
                                         "(trajectories/*.csv; see `record:` in docs/SPEC.md)")
        if args.episode is None:
            if len(refs) > 1:
                raise contract.ContractError(
                    "--episode is needed (recorded: " + ", ".join(sorted(refs)) + ")")
            ref = next(iter(refs.values()))
        else:
            stem = os.path.splitext(os.path.basename(args.episode))[0]
            if stem not in refs:
                raise contract.ContractError(f"{args.results}: no recorded episode {stem} "
                                             "(recorded: " + ", ".join(sorted(refs)) + ")")
            ref = refs[stem]
        out = args.out or os.path.join(args.results, "figures")
        paths = write(ref, out, f"animation_{ref.stem}", contract.scene(results),
                      max_frames=args.frames, fps=args.fps, dpi=args.dpi,
                      row=contract.episode_row(results, ref),
                      mp4=False if args.no_mp4 else None)
    except contract.ContractError as e:
        print(f"vsplot animate: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"vsplot animate: error: {e}", file=sys.stderr)
        return 1
    if not args.quiet:
        print("vsplot animate: wrote " + ", ".join(paths))
    return 0
