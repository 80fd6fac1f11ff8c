"""A study's report: one self-contained HTML page (plotly, its script
inside: no network needed to open it) and PNG figures (matplotlib), from
what the study's folder holds (`study.json`, `table.csv`, `runs/`).

    tirelab study report STUDY_DIR        # or: tirelab report STUDY_DIR
    tirelab.report.write_report("fork-results")

The page: the study table (sortable), the layer temperatures of chosen
runs against time with the compound's window, each factor's effect, the
Sobol indices of a Sobol design, the Pareto front of an optimization, the
rear tire's mean forces and speed per run (the source paper's Table 4) and
the parameters of every run.
"""

from __future__ import annotations

from .results import StudyResults
from .page import write_report

__all__ = ["StudyResults", "write_report"]
