"""Watching a recording: movies of the perturbed velocity of every grain (movie), one
panel per recording, side by side. Reads recordings a frame at a time; no LAMMPS."""

from .movie import MovieOptions, Panel, panel_of, write_movie

__all__ = ["MovieOptions", "Panel", "panel_of", "write_movie"]
