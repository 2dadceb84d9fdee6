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

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .kinematics import j1
from .plotting import _set_ned_axes, equal_box
from .result import Result

__all__ = ["Animation", "animation_for", "write_video"]

#: Colours of the body axes, as in the lecture's video: x blue, y black, z green.
TRIAD_COLORS = ("tab:blue", "black", "tab:green")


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
    """

    def __init__(self, result: Result, *, duration: float = 20.0, fps: int = 30, size: tuple[int, int] = (960, 720)):
        if result.t.size < 1:
            raise ValueError("the run has no samples to animate")
        self.result = result
        self.fps = int(fps)
        n = max(2, int(round(duration * fps)))
        self.times = np.linspace(result.t[0], result.t[-1], n)
        self.signals = result.at(self.times)
        self.size = size
        self._head = np.column_stack([self.signals[c] for c in ("xe", "ye", "ze")])
        self._cg = np.column_stack([self.signals[c] for c in ("x", "y", "z")])
        self._rot = j1(np.column_stack([self.signals[c] for c in ("phi", "theta", "psi")]))
        self._build()

    def __len__(self) -> int:
        return self.times.size

    def _build(self) -> None:
        w, h = self.size
        self.figure = Figure(figsize=(w / 100, h / 100), dpi=100)
        self.canvas = FigureCanvasAgg(self.figure)
        ax = self.figure.add_subplot(projection="3d")
        self.axes = ax
        ref = self.result.columns(["xe_ref", "ye_ref", "ze_ref"])
        centre, half = equal_box(ref, self._head, self._cg)
        self.axis_length = 0.25 * half
        _set_ned_axes(ax, centre, half + self.axis_length)
        ax.plot(*ref.T, "--", color="tab:red", lw=1.2, dashes=(4, 3), label="reference of E")
        (self.path_line,) = ax.plot([], [], [], color="tab:blue", lw=1.6, alpha=0.7, label="path of E")
        (self.hull_line,) = ax.plot([], [], [], color="0.45", lw=7, solid_capstyle="round", alpha=0.9,
                                    label="hull (CG to E)")
        (self.head_marker,) = ax.plot([], [], [], "o", color="tab:red", ms=5, label="E")
        self.triad = [ax.plot([], [], [], color=c, lw=2.2)[0] for c in TRIAD_COLORS]
        for line, name in zip(self.triad, ("body x", "body y", "body z")):
            line.set_label(name)
        self.time_text = self.figure.text(0.02, 0.96, "", fontsize=13, family="monospace")
        title = f"{self.result.scenario}: head E and its body axes"
        self.figure.text(0.5, 0.96, title, ha="center", fontsize=12)
        ax.set_box_aspect((1, 1, 1), zoom=1.08)
        self.figure.legend(loc="upper left", fontsize=9, bbox_to_anchor=(0.01, 0.93), frameon=False)
        self.figure.subplots_adjust(left=0.08, right=1.0, bottom=0.02, top=0.95)
        self._moving = [self.path_line, self.hull_line, *self.triad, self.head_marker]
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
            tip = head + self.axis_length * self._rot[i][:, k]
            line.set_data_3d(*np.column_stack([head, tip]))
        self.time_text.set_text(f"t = {self.times[i]:7.2f} s")

    def frame(self, i: int) -> np.ndarray:
        """Frame ``i`` as an RGB image, shape (height, width, 3), uint8."""
        self.update(i)
        self.canvas.restore_region(self._background)
        for artist in self._moving:
            self.axes.draw_artist(artist)
        self.figure.draw_artist(self.time_text)
        return np.asarray(self.canvas.buffer_rgba())[..., :3].copy()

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
                                             pix_fmt_out="yuv420p", macro_block_size=2,
                                             output_params=["-preset", "veryfast"])
        writer.send(None)
        try:
            for i in range(len(self)):
                writer.send(np.ascontiguousarray(self.frame(i)))
                if progress is not None:
                    progress(i + 1)
        finally:
            writer.close()

    def _write_gif(self, path: Path, progress) -> None:
        from PIL import Image

        images = []
        palette = None
        for i in range(len(self)):
            img = Image.fromarray(self.frame(i))
            if palette is None:
                palette = img.quantize(colors=128, method=Image.Quantize.MEDIANCUT)
            images.append(img.quantize(palette=palette, dither=Image.Dither.NONE))
            if progress is not None:
                progress(i + 1)
        images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / self.fps), loop=0,
                       optimize=False)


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
