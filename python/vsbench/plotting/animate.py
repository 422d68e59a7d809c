"""One recorded episode as an animation (vsplot animate, Results.animate).

Three panels grow frame by frame: the image plane (the features moving to the goal), the
camera in 3-D (its path and its frame, the target and the goal pose as in the episode figure),
and the feature error. Written with matplotlib's animation writers: a GIF with Pillow (always;
Pillow comes with matplotlib), and an MP4 with ffmpeg when ffmpeg is on the PATH.

Frames: the iterations 0..n-1 of the trajectory, evenly thinned to at most --frames of them
(the first and the last always included), one frame each.
"""

import os

import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine
from matplotlib.ticker import FixedLocator

from . import figures, style

DEFAULT_FRAMES = 24
DEFAULT_FPS = 8
DEFAULT_DPI = 100


def frame_iterations(n_rows, max_frames):
    """The trajectory rows shown, one per frame: all of them, or max_frames evenly spread
    (first and last included)."""
    if n_rows <= max_frames:
        return list(range(n_rows))
    return sorted(set(np.linspace(0, n_rows - 1, max_frames).round().astype(int).tolist()))


def _panels():
    """The figure and its image, camera and error axes, titled and labelled for the tests."""
    # No layout engine on the figure: it is laid out once, in build. (With any engine set, even
    # "none", savefig draws every frame twice, the first time for the layout.)
    fig = Figure(figsize=(10.5, 3.6))
    # An empty column after the 3-D panel: the layout engine does not see the 3-D axes' labels
    # (their vertical axis label would run into the error panel's).
    gs = fig.add_gridspec(1, 4, width_ratios=[1, 1.15, 0.12, 1])
    ax_img = fig.add_subplot(gs[0, 0])
    ax_cam = fig.add_subplot(gs[0, 1], projection="3d")
    ax_err = fig.add_subplot(gs[0, 3])
    for a, lab, t in ((ax_img, "image", "Image plane"), (ax_cam, "path", "Camera (goal frame)"),
                      (ax_err, "error", "Feature error")):
        a.set_title(t)
        a.set_label(f"panel:{lab}")
    return fig, ax_img, ax_cam, ax_err


def _image_panel(ax, traj, scene):
    """The whole episode faintly, and a function showing the features' paths up to row k."""
    figures._image_plane(ax, traj, scene)
    n = figures.point_count(traj)
    colors = figures.point_colors(n)
    for line in ax.get_lines():
        if line.get_marker() in ("None", None, "") and line.get_linestyle() == "-" \
                and line.get_color() in colors:
            line.set_alpha(0.15)
    u = [traj[f"u{i}"].to_numpy(float) for i in range(n)]
    v = [traj[f"v{i}"].to_numpy(float) for i in range(n)]
    img_paths = [ax.plot([], [], color=colors[i], linewidth=1.4)[0] for i in range(n)]
    img_now = ax.plot([], [], linestyle="none", marker="o", color="#000000",
                      markersize=4)[0]

    def show(k):
        for i in range(n):
            img_paths[i].set_data(u[i][:k + 1], v[i][:k + 1])
        img_now.set_data([u[i][k] for i in range(n)], [v[i][k] for i in range(n)])
    return show


def _camera_panel(ax, traj, scene):
    """The scene at the episode's final extent, and a function showing the camera's path up to
    row k and its frame at row k."""
    view = figures.camera_path_extent(traj, scene)
    figures._camera_path(ax, traj.iloc[:1], scene, view=view)
    P = traj[["tx", "ty", "tz"]].to_numpy(float)
    TU = traj[["rx", "ry", "rz"]].to_numpy(float)
    L = 0.15 * view.half
    cam_path = ax.plot([], [], [], color="#202020", linewidth=1.8)[0]
    cam_axes = [ax.plot([], [], [], color=c, linewidth=1.6)[0] for c in figures.FRAME_COLORS]

    def show(k):
        cam_path.set_data_3d(*figures._view(P[:k + 1]))
        R = figures.rotation_matrix(TU[k])
        for line, seg in zip(cam_axes, figures._frame_segments(P[k], R, L)):
            line.set_data_3d(*figures._view(seg))
    return show


def _error_panel(ax, traj):
    """Axes spanning the whole episode's error, and a function showing the error up to row k."""
    it = traj["iteration"].to_numpy(float)
    e = traj["mean_error_px"].to_numpy(float)
    ax.axhline(1.0, color="#808080", linestyle="--", linewidth=0.8)
    if figures._error_is_wide(e):
        ax.set_yscale("log")
        ax.set_ylim(e.min() / 1.5, e.max() * 1.5)
    else:
        ax.set_ylim(0, max(float(e.max()), 1.0) * 1.05)
    ax.set_xlim(it[0], max(it[-1], it[0] + 1))
    ax.set_xlabel("Iteration")
    ax.set_ylabel("Mean feature error (px)")
    ax.grid(True)
    err_line = ax.plot([], [], color="#000000")[0]
    err_now = ax.plot([], [], marker="o", color="#000000", markersize=4)[0]
    text = ax.text(0.98, 0.95, "", transform=ax.transAxes, ha="right", va="top",
                   fontsize=8)

    def show(k):
        err_line.set_data(it[:k + 1], e[:k + 1])
        err_now.set_data([it[k]], [e[k]])
        text.set_text(f"iteration {int(it[k])}: {e[k]:.3g} px")
    return show


def build(ref, scene=None, max_frames=DEFAULT_FRAMES, row=None):
    """The figure and a FuncAnimation over it (not yet written)."""
    traj = ref.data
    scene = scene or figures.Scene()
    rows = frame_iterations(len(traj), max_frames)
    fig, ax_img, ax_cam, ax_err = _panels()
    # Static parts first: the whole episode drawn faintly, so the frame has its final extent.
    shows = (_image_panel(ax_img, traj, scene), _camera_panel(ax_cam, traj, scene),
             _error_panel(ax_err, traj))
    outcome = "" if row is None else f" \u2014 {row['outcome']} after {int(row['iterations'])} it."
    figures._suptitle(fig, f"{style.controller_name(ref.controller)}: "
                           f"{figures._episode_caption(ref, row)}{outcome}",
                      color=style.controller_color(ref.controller))

    def update(frame):
        for show in shows:
            show(rows[frame])
        return []

    # Lay the figure out once, on the last frame (the widest tick labels), then keep it: the
    # layout engine would otherwise run again for every frame, a third of the drawing time.
    update(len(rows) - 1)
    ConstrainedLayoutEngine(wspace=0.08).execute(fig)
    for a in (ax_img, ax_err):
        for axis in (a.xaxis, a.yaxis):
            axis.set_major_locator(FixedLocator(axis.get_majorticklocs()))
    anim = animation.FuncAnimation(fig, update, frames=len(rows), blit=False, repeat=False)
    return fig, anim, rows


def write(ref, out, stem, scene=None, max_frames=DEFAULT_FRAMES, fps=DEFAULT_FPS,
          dpi=DEFAULT_DPI, row=None, mp4=None):
    """Write <out>/<stem>.gif (and .mp4 when ffmpeg is there, or mp4=True); the paths."""
    os.makedirs(out, exist_ok=True)
    fig, anim, _ = build(ref, scene, max_frames, row)
    paths = []
    gif = os.path.join(out, f"{stem}.gif")
    tmp = os.path.join(out, f".{stem}.tmp.gif")
    anim.save(tmp, writer=animation.PillowWriter(fps=fps), dpi=dpi)
    os.replace(tmp, gif)
    paths.append(gif)
    if mp4 is None:
        mp4 = animation.FFMpegWriter.isAvailable()
    if mp4:
        path = os.path.join(out, f"{stem}.mp4")
        tmp = os.path.join(out, f".{stem}.tmp.mp4")
        anim.save(tmp, writer=animation.FFMpegWriter(fps=fps), dpi=max(dpi, 100))
        os.replace(tmp, path)
        paths.append(path)
    return paths
