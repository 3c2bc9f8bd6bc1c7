"""A movie of a pulse through the packing: every grain a disk of its own size at its
place, coloured by |v| / v_a of its perturbed velocity (the replay minus its
reference) on a logarithmic scale; one movie frame per recorded frame (or every k-th),
the time in t_a on each; several recordings side by side, each with its label."""

import contextlib
import json
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_number
from ..storage.export import output_file
from ..storage.recording import RecordingFrames, find_reference

SUFFIXES = (".gif", ".mp4")


@dataclass(frozen=True)
class Panel:
    """One recording of the movie, its reference and the label over it."""

    recording: Path
    reference: Path
    label: str


@dataclass(frozen=True)
class MovieOptions:
    every: int = 1  # every k-th recorded frame
    fps: int = 20  # movie frames per second
    decades: float = 4.0  # the colour scale spans |v| from its largest value down this many decades
    dpi: int = 100
    panel_size: float = 4.0  # inches per panel

    def __post_init__(self):
        check_count("every", self.every, low=1)
        check_count("fps", self.fps, low=1)
        check_number("decades", self.decades, low=0.0, low_open=True, high=16.0)
        check_count("dpi", self.dpi, low=10)
        check_number("panel_size", self.panel_size, low=0.5, high=50.0)


def panel_of(recording, reference=None, label=None):
    """A Panel, the reference found beside the recording when not given (find_reference),
    the label from the recording's mode and start when not given."""
    recording = Path(recording)
    if not recording.is_file():
        raise ParameterError(f"recording = {recording}: no such file")
    if reference is None:
        reference = find_reference(recording)
        if reference is None:
            raise ParameterError(
                f"recording = {recording}: no reference beside it (a complete recording of the same replay "
                "with amplitude 0); give --reference"
            )
    if label is None:
        with RecordingFrames(recording) as frames:
            attributes = frames.attributes
        amplitude = json.loads(attributes["signal"])["amplitude"]
        label = f"{attributes['mode']} {attributes['checkpoint']}, p_a = {amplitude:g}"
    return Panel(recording, Path(reference), label)


def perturbed_speed(velocity, reference, t_a):
    """|v - v_ref| / v_a per grain, (N,), from (N, 2) velocities in L*/t* (v_a = L*/t_a)."""
    return np.hypot(*(velocity - reference).T) * t_a


class GifFrames:
    """Frames into a GIF (Pillow): each kept in 256 colours (a quarter of its RGBA bytes)
    until `close` writes them all, as a GIF is written."""

    def __init__(self, out, fps):
        self.out, self.fps, self.images = out, fps, []

    def add(self, rgba):
        from PIL import Image

        image = Image.fromarray(np.asarray(rgba)[..., :3])
        self.images.append(image.quantize(colors=256, method=Image.Quantize.FASTOCTREE))

    def close(self):
        first, *rest = self.images
        first.save(self.out, save_all=True, append_images=rest, duration=round(1000 / self.fps), loop=0)

    def abandon(self):
        self.images.clear()


class Mp4Frames:
    """Frames streamed to ffmpeg (H.264, yuv420p, sizes padded to even), one at a time."""

    def __init__(self, out, fps, size, ffmpeg):
        width, height = size
        command = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba", "-s", f"{width}x{height}"]
        command += ["-r", str(fps), "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264"]
        command += ["-pix_fmt", "yuv420p", "-f", "mp4", str(out)]
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stderr=subprocess.PIPE)

    def add(self, rgba):
        try:
            self.process.stdin.write(memoryview(rgba).cast("B"))
        except BrokenPipeError:
            # ffmpeg ended early: say why, rather than leave a broken pipe to the caller
            raise RuntimeError(f"ffmpeg stopped: {self.process.stderr.read().decode()[-2000:]}") from None

    def close(self):
        self.process.stdin.close()
        errors = self.process.stderr.read().decode()
        if self.process.wait() != 0:
            raise RuntimeError(f"ffmpeg failed: {errors[-2000:]}")

    def abandon(self):
        self.process.kill()
        self.process.wait()


def find_ffmpeg(out):
    """ffmpeg on the PATH, or imageio-ffmpeg's; refused with one line if there is neither."""
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        try:
            import imageio_ffmpeg

            ffmpeg = imageio_ffmpeg.get_ffmpeg_exe()
        except (ImportError, RuntimeError):
            raise ParameterError(
                f"out = {out}: an .mp4 needs ffmpeg, which is not installed (nor imageio-ffmpeg: pip install "
                "imageio-ffmpeg); or write a .gif"
            ) from None
    return ffmpeg


def _largest_speed(panels):
    """The largest |v - v_ref| / v_a of any grain in any frame of the panels (a pass over
    the frames, one at a time)."""
    largest = 0.0
    for panel in panels:
        with RecordingFrames(panel.recording) as replay, RecordingFrames(panel.reference) as base:
            for k in range(replay.frames):
                speed = perturbed_speed(replay.velocity(k), base.velocity(k), replay.attributes["t_a"])
                largest = max(largest, float(speed.max()))
    return largest


def _still_figure(opened, panels, norm, options):
    """The figure without what changes: one axes per panel with its disks (drawn at each
    frame, `animated`), the colour bar, the time as the title (also drawn at each frame).
    (figure, [(axes, disks)], title)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection

    figure, axes = plt.subplots(
        1,
        len(panels),
        figsize=(options.panel_size * len(panels) + 1.2, options.panel_size + 0.6),
        dpi=options.dpi,
        squeeze=False,
        layout="constrained",
    )
    drawn = []
    for ax, (replay, _), panel in zip(axes[0], opened, panels):
        disks = EllipseCollection(
            replay.diameters,
            replay.diameters,
            np.zeros(len(replay.diameters)),
            units="xy",
            offsets=replay.positions,
            offset_transform=ax.transData,
            cmap="inferno",
            norm=norm,
            animated=True,
        )
        ax.add_collection(disks)
        low, high = replay.positions.min(axis=0), replay.positions.max(axis=0)
        pad = replay.diameters.max()
        ax.set(xlim=(low[0] - pad, high[0] + pad), ylim=(low[1] - pad, high[1] + pad), aspect="equal")
        ax.set_xticks([]), ax.set_yticks([])
        ax.set_title(panel.label, fontsize=9)
        drawn.append((ax, disks))
    figure.colorbar(drawn[0][1], ax=axes[0].tolist(), label="|v - v_ref| / v_a", shrink=0.8)
    title = figure.suptitle("t = 0.000 t_a", fontsize=10, animated=True)
    return figure, drawn, title


def write_movie(panels, out, options=MovieOptions(), overwrite=False, progress=None):
    """The movie of `panels` (Panel, side by side) into `out` (.gif or .mp4); returns its
    path. An existing `out` is replaced only with `overwrite`. Frames are read and drawn
    one at a time (a GIF keeps its drawn frames, in 256 colours, until it is written; an
    MP4 streams them). progress: called with the frames drawn so far."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    out = Path(out)
    if not panels:
        raise ParameterError("panels: at least one recording")
    if out.suffix.lower() not in SUFFIXES:
        raise ParameterError(f"out = {out}: must end in {' or '.join(SUFFIXES)}")
    output_file(out, overwrite)
    ffmpeg = find_ffmpeg(out) if out.suffix.lower() == ".mp4" else None
    with contextlib.ExitStack() as files:
        opened = [
            (files.enter_context(RecordingFrames(p.recording)), files.enter_context(RecordingFrames(p.reference)))
            for p in panels
        ]
        first = opened[0][0]
        for (replay, base), panel in zip(opened, panels):
            if base.frames != replay.frames or len(base.diameters) != len(replay.diameters):
                raise ParameterError(
                    f"reference of {panel.recording}: {base.frames} frames of {len(base.diameters)} grains, "
                    f"not {replay.frames} of {len(replay.diameters)}"
                )
            # panels may be packings of other sizes; their frames must be as many (each
            # recording's interval is in its own t_a, so frame k is at one time in t_a)
            if replay.frames != first.frames:
                raise ParameterError(
                    f"recording = {panel.recording}: {replay.frames} frames, the first panel's {first.frames}"
                )
        largest = _largest_speed(panels)
        if not largest > 0.0:
            raise ParameterError(f"recording = {panels[0].recording}: the perturbation is zero in every frame")
        norm = LogNorm(vmin=largest * 10.0**-options.decades, vmax=largest, clip=True)
        figure, drawn, title = _still_figure(opened, panels, norm, options)
        # layout and background once; a frame draws only the disks and the time over them
        canvas = figure.canvas
        canvas.draw()
        figure.set_layout_engine("none")
        background = canvas.copy_from_bbox(figure.bbox)
        # drawn under another name and renamed when done: a stopped movie leaves no half file
        partial = out.with_name(f"{out.stem}.partial{out.suffix}")
        if ffmpeg is None:
            sink = GifFrames(partial, options.fps)
        else:
            sink = Mp4Frames(partial, options.fps, canvas.get_width_height(), ffmpeg)
        t_a = first.attributes["t_a"]
        try:
            for done, k in enumerate(range(0, first.frames, options.every)):
                canvas.restore_region(background)
                for (ax, disks), (replay, base) in zip(drawn, opened):
                    disks.set_array(perturbed_speed(replay.velocity(k), base.velocity(k), t_a))
                    ax.draw_artist(disks)
                title.set_text(f"t = {first.time[k] / t_a:.3f} t_a")
                figure.draw_artist(title)
                sink.add(canvas.buffer_rgba())
                if progress is not None:
                    progress(done + 1)
            sink.close()
        except BaseException:
            sink.abandon()
            partial.unlink(missing_ok=True)
            raise
        finally:
            plt.close(figure)
        os.replace(partial, out)
    return out
