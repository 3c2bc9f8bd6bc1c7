"""The paper as a pipeline: a plan of runs, its resumable stages and the tables
(pipeline), every figure (figures) and the drawing helpers (plots, acoustic_plots)."""

from .pipeline import Plan, load_plan, run_paper

__all__ = ["Plan", "load_plan", "run_paper"]
