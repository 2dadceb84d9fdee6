"""The lecture's video (``video_auv``): E with its body axes following the reference.

One figure is made and drawn once; its static part (axes, grid, reference) is
kept as a background, and every frame only restores it and draws the moving
artists on top (blitting: the travelled path, the hull from the CG to E, the
body-axis triad, the time) before the Agg buffer goes to the encoder. MP4 is H.264 through imageio-ffmpeg (whose
wheel ships ffmpeg); GIF is written by Pillow.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure

from auvtrack.attitude.quaternion import rotation_matrix
from auvtrack.kinematics.rotations import j1
from auvtrack.results.result import Result
from auvtrack.signals import QUATERNION_NAMES
from auvtrack.views.panel_types import literal
from auvtrack.views.panels import PATH_COLORS, path_labels
from auvtrack.views.plotting import set_ned_axes, view_box

__all__ = ["Animation", "animation_for", "write_video"]

#: Colours of the body axes: x (the heading) orange, longest and drawn last; y black and z green as in the
#: lecture's video.
TRIAD_COLORS = ("#ff7f0e", "black", "#2ca02c")
#: Lengths of the body axes, as fractions of the largest half-width of the view.
TRIAD_LENGTHS = (0.32, 0.16, 0.16)
CURRENT_COLOR = "#17becf"
#: Frames are laid out at this size in inches and scaled to the pixel size, so a small GIF frame is the
#: MP4 frame shrunk, not a crowded one.
LAYOUT_WIDTH = 9.6


class Animation:
    """Frames of a run, drawn on one reused figure.

    Parameters
    ----------
    result : Result
        A run; frames come from its dense output when it has one
        (:meth:`Result.at`), else from its samples.
    duration : float
        Length of the video, s (whatever the simulated duration).
    fps : int
        Frames per second.
    size : (int, int)
        Width and height in pixels (even numbers, for H.264).

    Attributes
    ----------
    times : ndarray, shape (n_frames,)
        Simulated time of each frame, s.
    signals : dict of str to ndarray, shape (n_frames,)
        The run's columns at those times.
    speed : float
        Playback speed: simulated seconds per second of video.
    current : ndarray, shape (n_frames, 3)
        Inertial current at each frame, m/s (drawn as an arrow when not zero).
    """

    def __init__(self, result: Result, *, duration: float = 20.0, fps: int = 30, size: tuple[int, int] = (960, 720)):
        if result.t.size < 1:
            raise ValueError("the run has no samples to animate")
        self.result = result
        self.fps = int(fps)
        n = max(2, int(round(duration * fps)))
        self.times = np.linspace(result.t[0], result.t[-1], n)
        self.speed = float(result.t[-1] - result.t[0]) / (n / self.fps)
        self.signals = result.at(self.times)
        self.size = size
        self._head = np.column_stack([self.signals[c] for c in ("xe", "ye", "ze")])
        self._cg = np.column_stack([self.signals[c] for c in ("x", "y", "z")])
        if "q0" in self.signals:  # a quaternion run: the body axes from the rotation R(q) itself (issue 21)
            q = np.column_stack([self.signals[c] for c in QUATERNION_NAMES])  # unit (a saved run's: interpolated)
            self._rot = rotation_matrix(q / np.linalg.norm(q, axis=1, keepdims=True))
        else:
            self._rot = j1(np.column_stack([self.signals[c] for c in ("phi", "theta", "psi")]))
        body_current = np.column_stack([self.signals[c] for c in ("u_c", "v_c", "w_c")])
        self.current = np.einsum("nij,nj->ni", self._rot.reshape(-1, 3, 3), body_current)
        self._build()

    def __len__(self) -> int:
        return self.times.size

    def _build(self) -> None:
        w, h = self.size
        dpi = w / LAYOUT_WIDTH
        self.figure = Figure(figsize=(w / dpi, h / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        ax = self.figure.add_subplot(projection="3d")
        self.axes = ax
        ref = self.result.columns(["xe_ref", "ye_ref", "ze_ref"])
        centre, half = view_box(ref, self._head, self._cg)
        scale = float(half.max())
        self.axis_lengths = tuple(f * scale for f in TRIAD_LENGTHS)
        self.axis_length = self.axis_lengths[0]
        set_ned_axes(ax, centre, half + self.axis_lengths[1], zoom=1.05)
        labels = path_labels(self.result)
        ax.plot(*ref.T, "--", color=PATH_COLORS["reference"], lw=1.2, dashes=(4, 3), label=labels["reference"])
        (self.path_line,) = ax.plot([], [], [], color=PATH_COLORS["head"], lw=1.6, label=labels["path"])
        (self.hull_line,) = ax.plot([], [], [], color="0.55", lw=6, solid_capstyle="round", alpha=0.8,
                                    label=labels["hull"])
        (self.head_marker,) = ax.plot([], [], [], "o", color="#d62728", ms=5, label=labels["marker"])
        self.triad = [ax.plot([], [], [], color=c, lw=lw)[0] for c, lw in zip(TRIAD_COLORS, (3.2, 2.0, 2.0))]
        for line, name in zip(self.triad, ("body x (heading)", "body y", "body z")):
            line.set_label(name)
        self.current_lines = []
        peak = float(np.linalg.norm(self.current, axis=1).max())
        if peak > 0:
            self._current_anchor = np.array([centre[0] - half[0], centre[1] - half[1], centre[2] - half[2]])
            self._current_scale = 0.35 * scale / peak
            varying = np.ptp(self.current, axis=0).max() > 1e-3 * peak
            label = f"current ({'max ' if varying else ''}{peak:.2g} m/s)"
            self.current_lines = [ax.plot([], [], [], color=CURRENT_COLOR, lw=2.6, label=label)[0],
                                  ax.plot([], [], [], color=CURRENT_COLOR, lw=2.6)[0]]
        self.figure.text(0.5, 0.965, f"{literal(self.result.scenario)}: {labels['head']} and its body axes",
                         ha="center", fontsize=12)
        # "t =  12.34 s  (x1.5)": only the number changes, so only it is drawn each frame (text is most of a frame's
        # cost: 5.5 of 9 ms for the whole line here); the words are part of the background, each placed once the
        # one to its right is drawn (monospace: no number of the run is wider than the widest)
        clock: dict[str, Any] = {"ha": "right", "fontsize": 12, "family": "monospace"}
        unit = self.figure.text(0.98, 0.915, f" s  (x{self.speed:.3g})", **clock)
        widest = self.figure.text(0.98, 0.915, max(map(self._clock, range(len(self))), key=len), alpha=0.0, **clock)
        prefix = self.figure.text(0.98, 0.915, "t = ", **clock)
        self.time_text = self.figure.text(0.98, 0.915, "", **clock)
        renderer = self.canvas.get_renderer()
        for text, right_of in ((widest, unit), (prefix, widest), (self.time_text, unit)):
            left = right_of.get_window_extent(renderer).x0
            text.set_x(float(self.figure.transFigure.inverted().transform((left, 0.0))[0]))
        widest.remove()
        self.figure.legend(loc="upper left", fontsize=9, bbox_to_anchor=(0.01, 0.93), frameon=False)
        self.figure.subplots_adjust(left=0.06, right=0.98, bottom=0.06, top=0.93)
        self._moving = [self.path_line, self.hull_line, *self.current_lines, *self.triad[:0:-1], self.triad[0],
                        self.head_marker]
        for artist in (*self._moving, self.time_text):
            artist.set_animated(True)
        self.canvas.draw()  # the static scene, once; it also fixes the 3D projection
        self._background = self.canvas.copy_from_bbox(self.figure.bbox)

    def update(self, i: int) -> None:
        """Move the artists to frame ``i``."""
        head, cg = self._head[i], self._cg[i]
        self.path_line.set_data_3d(*self._head[: i + 1].T)
        self.hull_line.set_data_3d(*np.column_stack([cg, head]))
        self.head_marker.set_data_3d([head[0]], [head[1]], [head[2]])
        for k, line in enumerate(self.triad):
            tip = head + self.axis_lengths[k] * self._rot[i][:, k]
            line.set_data_3d(*np.column_stack([head, tip]))
        if self.current_lines:
            self._update_current(self.current[i])
        self.time_text.set_text(self._clock(i))

    def _clock(self, i: int) -> str:
        """The time of frame ``i`` as the video shows it, s."""
        return f"{self.times[i]:7.2f}"

    def _update_current(self, velocity: np.ndarray) -> None:
        """The current as an arrow from the corner of the view: shaft and head, length proportional to speed."""
        start = self._current_anchor
        vec = self._current_scale * velocity
        tip = start + vec
        norm = float(np.linalg.norm(vec))
        if norm == 0:
            for line in self.current_lines:
                line.set_data_3d([], [], [])
            return
        side = np.cross(vec, [0.0, 0.0, 1.0])
        if np.linalg.norm(side) < 1e-9 * norm:
            side = np.cross(vec, [1.0, 0.0, 0.0])
        side *= 0.12 * norm / np.linalg.norm(side)
        back = tip - 0.25 * vec
        self.current_lines[0].set_data_3d(*np.column_stack([start, tip]))
        self.current_lines[1].set_data_3d(*np.column_stack([back + side, tip, back - side]))

    def frame(self, i: int) -> np.ndarray:
        """Frame ``i`` as an RGB image, shape (height, width, 3), uint8."""
        return self._drawn(i)[..., :3].copy()

    def _drawn(self, i: int) -> np.ndarray:
        """Frame ``i`` drawn: the canvas's own RGBA buffer, shape (height, width, 4), uint8, until the next frame.

        The video encoder takes it as it is, and a GIF frame is converted by Pillow: copying out the RGB channels
        of a 960 x 720 frame with NumPy costs about as much as drawing it (6 ms against 10 ms here).
        """
        self.update(i)
        self.canvas.restore_region(self._background)
        for artist in self._moving:
            self.axes.draw_artist(artist)
        self.figure.draw_artist(self.time_text)
        return np.asarray(self.canvas.buffer_rgba())

    def write(self, path: str | Path, progress: Callable[[int], None] | None = None) -> Path:
        """Encode every frame to ``path``: ``.mp4`` (H.264) or ``.gif``; return the path."""
        path = Path(path)
        if path.suffix == ".gif":
            self._write_gif(path, progress)
        else:
            self._write_mp4(path, progress)
        return path

    def _write_mp4(self, path: Path, progress) -> None:
        import imageio_ffmpeg

        w, h = self.size
        writer = imageio_ffmpeg.write_frames(str(path), (w, h), fps=self.fps, codec="libx264", quality=7,
                                             pix_fmt_in="rgba", pix_fmt_out="yuv420p", macro_block_size=2,
                                             output_params=["-preset", "veryfast"])
        writer.send(None)
        try:
            for i in range(len(self)):
                writer.send(self._drawn(i))
                if progress is not None:
                    progress(i + 1)
        finally:
            writer.close()

    def gif_palette(self):
        """The one palette of every GIF frame (a PIL image in mode "P").

        Made from the first and the middle frame side by side, with a swatch
        of every colour the moving artists use, so that no two of them merge
        (the path of E and the heading axis, for instance).
        """
        from PIL import Image

        sample = np.hstack([self.frame(0), self.frame(len(self) // 2)])
        swatch = np.zeros((8, sample.shape[1], 3), dtype=np.uint8)
        colours = [to_rgb(a.get_color()) for a in self._moving]
        width = sample.shape[1] // len(colours)
        for k, c in enumerate(colours):
            swatch[:, k * width:(k + 1) * width] = np.round(np.array(c) * 255)
        return Image.fromarray(np.vstack([sample, swatch])).quantize(colors=128, method=Image.Quantize.MEDIANCUT)

    def _write_gif(self, path: Path, progress) -> None:
        from PIL import Image

        palette = self.gif_palette()
        images = []
        for i in range(len(self)):
            img = Image.fromarray(self._drawn(i)).convert("RGB")  # RGBA, its own shape
            images.append(img.quantize(palette=palette, dither=Image.Dither.NONE))
            if progress is not None:
                progress(i + 1)
        images[0].save(path, save_all=True, append_images=images[1:], duration=gif_durations(len(images), self.fps),
                       loop=0, optimize=False)


def gif_durations(n: int, fps: float) -> list[int]:
    """How long each of ``n`` GIF frames shows, ms: whole centiseconds (GIF's unit) that add up to ``n / fps`` s.

    A GIF cannot hold 33.3 ms: every frame at 30 ms played 30 frames a second 11 % fast. Frame k ends at
    k / fps rounded to the centisecond, so at 30 fps the frames take 30, 40, 30, 30, 40, 30, ... ms.
    """
    ends = [10 * round(100 * (k + 1) / fps) for k in range(n)]
    return [ends[0], *(b - a for a, b in zip(ends, ends[1:]))]


def animation_for(result: Result, fmt: str = "mp4", **options) -> Animation:
    """The animation with the defaults of each format: 960 x 720 for MP4, 640 x 480 for GIF."""
    options.setdefault("size", (960, 720) if fmt == "mp4" else (640, 480))
    return Animation(result, **options)


def write_video(result: Result, path: str | Path, *, progress: Callable[[float], None] | None = None,
                **options) -> Path:
    """Render the run's animation to ``path`` (``.mp4`` or ``.gif``); return the path.

    ``options`` go to :class:`Animation` (duration, fps, size).
    """
    path = Path(path)
    return animation_for(result, path.suffix.lstrip("."), **options).write(path, progress)
