"""A movie of a pulse through the packing: every grain a disk of its own size at its
place, coloured by |v| / v_a of its perturbed velocity (the replay minus its
reference) on a logarithmic scale; one movie frame per recorded frame (or every k-th),
the time in t_a on each; several recordings side by side, each with its label."""

import io
import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..model.params import check_count, check_number
from ..storage.recording import RecordingFrames, find_reference

WRITERS = (".gif", ".mp4")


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


def _palette_gif_writer(fps):
    """A GIF writer (Pillow) that keeps each frame in 256 colours, a quarter of the RGBA
    frame matplotlib's PillowWriter keeps: a GIF is written at the end, from all frames."""
    from matplotlib import animation
    from PIL import Image

    class PaletteGifWriter(animation.AbstractMovieWriter):
        def setup(self, fig, outfile, dpi=None):
            super().setup(fig, outfile, dpi=dpi)
            self.images = []

        def grab_frame(self, **savefig_kwargs):
            buffer = io.BytesIO()
            self.fig.savefig(buffer, **{**savefig_kwargs, "format": "rgba", "dpi": self.dpi})
            image = Image.frombuffer("RGBA", self.frame_size, buffer.getbuffer(), "raw", "RGBA", 0, 1)
            self.images.append(image.convert("RGB").quantize(colors=256))

        def finish(self):
            first, *rest = self.images
            first.save(self.outfile, save_all=True, append_images=rest, duration=round(1000 / self.fps), loop=0)

    return PaletteGifWriter(fps=fps)


def movie_writer(out, fps):
    """A matplotlib movie writer for the file's extension: Pillow for .gif, ffmpeg for
    .mp4 (on the PATH, or imageio-ffmpeg's); refused with one line if ffmpeg is missing."""
    from matplotlib import animation, rcParams

    suffix = Path(out).suffix.lower()
    if suffix not in WRITERS:
        raise ParameterError(f"out = {out}: must end in {' or '.join(WRITERS)}")
    if suffix == ".gif":
        return _palette_gif_writer(fps)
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
    rcParams["animation.ffmpeg_path"] = ffmpeg
    return animation.FFMpegWriter(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])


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


def write_movie(panels, out, options=MovieOptions(), overwrite=False, progress=None):
    """The movie of `panels` (Panel, side by side) into `out` (.gif or .mp4); returns its
    path. An existing `out` is replaced only with `overwrite`. Frames are read and drawn
    one at a time (a GIF keeps its drawn frames, in 256 colours, until it is written; an
    MP4 streams them). progress: called with the frames drawn so far."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import LogNorm

    out = Path(out)
    if not panels:
        raise ParameterError("panels: at least one recording")
    if out.exists() and not overwrite:
        raise ParameterError(f"out = {out}: exists; give another name, or --overwrite to replace it")
    writer = movie_writer(out, options.fps)
    opened = [(RecordingFrames(p.recording), RecordingFrames(p.reference)) for p in panels]
    try:
        frames = opened[0][0].frames
        for (replay, base), panel in zip(opened, panels):
            for name, other in (("reference", base), ("recording", opened[0][0])):
                if other.frames != replay.frames or len(other.diameters) != len(replay.diameters):
                    raise ParameterError(
                        f"{name} of {panel.recording}: {other.frames} frames of {len(other.diameters)} grains, "
                        f"not {replay.frames} of {len(replay.diameters)}"
                    )
        largest = _largest_speed(panels)
        if not largest > 0.0:
            raise ParameterError(f"recording = {panels[0].recording}: the perturbation is zero in every frame")
        norm = LogNorm(vmin=largest * 10.0**-options.decades, vmax=largest, clip=True)
        figure, axes = plt.subplots(
            1,
            len(panels),
            figsize=(options.panel_size * len(panels) + 1.2, options.panel_size + 0.6),
            squeeze=False,
            layout="constrained",
        )
        collections = []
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
            )
            ax.add_collection(disks)
            low, high = replay.positions.min(axis=0), replay.positions.max(axis=0)
            pad = replay.diameters.max()
            ax.set(xlim=(low[0] - pad, high[0] + pad), ylim=(low[1] - pad, high[1] + pad), aspect="equal")
            ax.set_xticks([]), ax.set_yticks([])
            ax.set_title(panel.label, fontsize=9)
            collections.append(disks)
        figure.colorbar(collections[0], ax=axes[0].tolist(), label="|v - v_ref| / v_a", shrink=0.8)
        clock = figure.suptitle(" ", fontsize=10)  # the time, above the panels
        t_a = opened[0][0].attributes["t_a"]
        # drawn under another name and renamed when done: a stopped movie leaves no half file
        partial = out.with_name(f"{out.stem}.partial{out.suffix}")
        with writer.saving(figure, partial, options.dpi):
            for done, k in enumerate(range(0, frames, options.every)):
                for disks, (replay, base) in zip(collections, opened):
                    disks.set_array(perturbed_speed(replay.velocity(k), base.velocity(k), t_a))
                clock.set_text(f"t = {opened[0][0].time[k] / t_a:.3f} t_a")
                writer.grab_frame()
                if progress is not None:
                    progress(done + 1)
        plt.close(figure)
        os.replace(partial, out)
    finally:
        for replay, base in opened:
            replay.close()
            base.close()
    return out
