"""A study's results as its folder holds them, read for a report."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ParameterError
from ..study.store import Store

#: The metrics a report leads with (when the table has them).
HEADLINE = ("rear.window.time_in[s]", "rear.T_tread_core.peak[degC]", "front.window.time_in[s]",
            "front.T_tread_core.peak[degC]", "lap_time[s]")
#: The table's columns a report shows beside the factors (table.csv has them all).
SHOWN = ("crashed", "duration[s]", "mean_speed[m/s]", "lap_time[s]", "max_abs_roll[deg]",
         "rear.window.warm_up_time[s]", "rear.window.time_in[s]", "rear.T_tread_core.peak[degC]",
         "rear.T_tread_core.final[degC]", "rear.pressure_gain[bar]", "rear.mean_grip[-]",
         "front.window.warm_up_time[s]", "front.window.time_in[s]", "front.T_tread_core.peak[degC]",
         "front.T_tread_core.final[degC]", "front.pressure_gain[bar]", "front.mean_grip[-]", "energy_residual[-]")


@dataclass
class StudyResults:
    folder: Path
    study: dict
    table: pd.DataFrame

    @classmethod
    def load(cls, folder: str | Path) -> "StudyResults":
        folder = Path(folder)
        for name in ("study.json", "table.csv"):
            if not (folder / name).is_file():
                raise ParameterError(f"{folder}: not a study's results folder (no {name}; run `tirelab study run` first)")
        try:
            study = json.loads((folder / "study.json").read_text())
        except json.JSONDecodeError as e:
            raise ParameterError(f"{folder / 'study.json'}: not JSON ({e.msg}, line {e.lineno})") from None
        try:
            table = pd.read_csv(folder / "table.csv", keep_default_na=False, na_values=[""], dtype={"error": str})
        except (pd.errors.ParserError, pd.errors.EmptyDataError) as e:
            raise ParameterError(f"{folder / 'table.csv'}: not a study table ({str(e).splitlines()[0]})") from None
        if "error" in table:
            table["error"] = table["error"].fillna("").astype(str)
        if "key" not in table:
            raise ParameterError(f"{folder / 'table.csv'}: key 'key': no such column")
        return cls(folder, study, table)

    @property
    def name(self) -> str:
        return self.study.get("name", self.folder.name)

    @property
    def kind(self) -> str:
        return self.study.get("design", {}).get("kind", "factorial")

    @property
    def sampled(self) -> bool:
        """Whether the factors' values are sampled points, not levels."""
        return self.kind in ("latin_hypercube", "sobol", "optimize")

    @property
    def factors(self) -> list[str]:
        return [f for f in self.study.get("factors", []) if f in self.table]

    def ok(self) -> pd.DataFrame:
        """The rows of runs that were stored (not failed)."""
        t = self.table
        return t[t["error"] == ""] if "error" in t else t

    def headline(self) -> list[str]:
        """The metrics to lead with: those of HEADLINE the table has values
        of, or (a study of other metrics, such as a stand-in ride's) its
        first three numeric columns."""
        found = [m for m in HEADLINE if m in self.table and pd.to_numeric(self.table[m], errors="coerce").notna().any()]
        return found or [c for c in self._numeric_columns() if c != "trial" and self.table[c].dtype != bool][:3]

    def _numeric_columns(self) -> list[str]:
        """The table's numeric columns beside its key, error, factors and their SI values."""
        return [c for c in self.table.columns if c not in ("key", "error", *self.factors)
                and not c.endswith("[SI]") and pd.api.types.is_numeric_dtype(self.table[c])]

    def shown_columns(self) -> list[str]:
        extra = [c for c in ("trial", "feasible", "pareto") if c in self.table]
        metrics = [c for c in SHOWN if c in self.table]
        if not metrics:  # a study of other metrics (a stand-in ride): all its numeric columns
            metrics = self._numeric_columns()
        return ["key", *extra, *self.factors, *metrics, *(["error"] if "error" in self.table else [])]

    def chosen(self, runs: list[str] | None = None, most: int = 6) -> list[str]:
        """The runs to plot: those named (keys or their first characters),
        or up to `most` spread evenly over the stored ones."""
        keys = list(dict.fromkeys(self.ok()["key"]))
        if runs:
            out = []
            for r in runs:
                match = [k for k in keys if k.startswith(r.strip())]
                if len(match) != 1:
                    raise ParameterError(f"--runs: {r!r} names {len(match)} of the study's stored runs (give more of its key)")
                out.append(match[0])
            return out
        if self.kind == "optimize" and "pareto" in self.table:
            front = list(self.table[self.table["pareto"].astype(bool)]["key"])
            keys = list(dict.fromkeys(front + keys))
        if len(keys) <= most:
            return keys
        return [keys[i] for i in np.linspace(0, len(keys) - 1, most).round().astype(int)]

    def runs(self) -> pd.DataFrame:
        """One row per run, by key (an optimization's table may ask a case twice)."""
        return self.table.drop_duplicates("key").set_index("key")

    def windows(self, end: str, keys: list[str]) -> list[tuple[float, float]]:
        """The compound windows (degC) of the tire at `end` over the runs
        `keys`: one, unless a factor changes the compound."""
        runs = self.runs()
        lo, hi = f"{end}.window.lower[degC]", f"{end}.window.upper[degC]"
        if lo not in runs or hi not in runs:
            return []
        bands = runs.loc[[k for k in keys if k in runs.index], [lo, hi]].dropna().drop_duplicates()
        return [(float(a), float(b)) for a, b in bands.itertuples(index=False)]

    def label(self, key: str) -> str:
        """A run's factor values, short."""
        row = self.runs().loc[key]
        parts = [f"{f.split('.')[-1]}={row[f]}" for f in self.factors]
        return ", ".join(parts) or key[:8]

    def channels(self, key: str) -> pd.DataFrame:
        return Store(self.folder).channels(key)

    def parameters(self) -> dict[str, dict]:
        """Every stored run's resolved values (bike, maneuver, weather,
        start and its factor values), by key."""
        return Store(self.folder).values()
