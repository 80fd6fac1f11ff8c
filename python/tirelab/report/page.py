"""The report page: HTML with plotly's script inside, and the PNG figures
beside it (`figures`)."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ParameterError
from . import figures
from .results import StudyResults

#: The layers a report plots against time (the paper's three of the tread).
LAYERS = ("T_tread_surface", "T_tread_core", "T_tread_base")
DASHES = {"T_tread_surface": "dot", "T_tread_core": "solid", "T_tread_base": "dash"}
COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf")


def write_report(folder: str | Path, runs: list[str] | None = None) -> Path:
    """Write `report.html` and `figures/*.png` into the study's results
    `folder`, each whole or not at all; the page's path."""
    from ..output import in_place

    r = StudyResults.load(folder)
    if r.ok().empty:
        raise ParameterError(f"{folder}: the study has no stored runs to report")
    chosen = r.chosen(runs)
    sections = [_header(r), _table(r), _temperatures(r, chosen), _effects(r), _sobol(r), _pareto(r),
                _table4(r), _parameters(r)]
    page = _page(r.name, [s for s in sections if s])

    def fill(tmp: Path) -> None:
        (tmp / "report.html").write_text(page, encoding="utf-8")

    written: list[str] = []
    in_place(r.folder / "figures", lambda tmp: written.extend(figures.write_all(r, chosen, tmp)))
    for old in (r.folder / "figures").glob("*.png"):  # a figure of an earlier report this one has not
        if old.name not in written:
            old.unlink()
    in_place(r.folder, fill)
    return r.folder / "report.html"


def _page(title: str, sections: list[str]) -> str:
    from plotly.offline import get_plotlyjs

    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}: tirelab study</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1200px; color: #222; }}
h1 {{ font-size: 1.5em; }} h2 {{ font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }}
table {{ border-collapse: collapse; font-size: 0.8em; }} th, td {{ border: 1px solid #ddd; padding: 2px 6px; }}
th {{ background: #f3f3f3; cursor: pointer; position: sticky; top: 0; }} td.n {{ text-align: right; }}
.scroll {{ overflow: auto; max-height: 32em; }} .plot {{ width: 100%; min-height: 420px; }}
.note {{ color: #555; font-size: 0.9em; }} details {{ margin: 0.2em 0; }}
</style>
<script>{get_plotlyjs()}</script>
<script>
// The study table sorts by the column clicked (numbers as numbers), again to reverse.
function sortBy(th) {{
  const table = th.closest("table"), body = table.tBodies[0], i = th.cellIndex;
  const up = th.dataset.order !== "up"; th.dataset.order = up ? "up" : "down";
  const value = td => {{ const x = td.dataset.v ?? td.textContent; const n = parseFloat(x);
                         return isNaN(n) ? x : n; }};
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {{ const x = value(a.cells[i]), y = value(b.cells[i]);
    const c = (typeof x === typeof y) ? (x < y ? -1 : x > y ? 1 : 0) : (typeof x === "number" ? -1 : 1);
    return up ? c : -c; }});
  rows.forEach(r => body.appendChild(r));
}}
</script>
</head><body>
{"".join(sections)}
</body></html>
"""


def _plot(fig, div_id: str) -> str:
    import plotly.io as pio

    fig.update_layout(template="plotly_white", margin=dict(l=60, r=20, t=50, b=50))
    return pio.to_html(fig, full_html=False, include_plotlyjs=False, div_id=div_id,
                       config={"displaylogo": False, "responsive": True}, default_width="100%")


def _header(r: StudyResults) -> str:
    t = r.table
    failed = int((t["error"] != "").sum()) if "error" in t else 0
    crashed = int(t["crashed"].fillna(False).astype(bool).sum()) if "crashed" in t else 0
    d = r.study.get("design", {})
    return (f"<h1>Study {html.escape(r.name)}</h1><p>{html.escape(r.study.get('description', ''))}</p>"
            f"<p class='note'>{len(t)} {'trials' if r.kind == 'optimize' else 'runs'} ({d.get('kind', '')} design"
            f"{', ' + html.escape(json.dumps(d.get('options'))) if d.get('options') else ''}); {crashed} crashed, "
            f"{failed} failed. Factors: {html.escape(', '.join(r.factors) or 'none')}. Study file "
            f"{html.escape(str(r.study.get('file', '')))}; tirelab {html.escape(str(r.study.get('tirelab', '')))}. "
            f"All columns: <a href='table.csv'>table.csv</a>; PNG figures in <a href='figures/'>figures/</a>.</p>")


def _cell(x) -> str:
    if isinstance(x, (bool, np.bool_)):
        return f"<td>{'yes' if x else ''}</td>"
    if isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool):
        if not np.isfinite(x):
            return "<td class='n' data-v=''></td>"
        return f"<td class='n' data-v='{x!r}'>{x:.4g}</td>"
    return f"<td>{html.escape('' if x is None or (isinstance(x, float) and np.isnan(x)) else str(x))}</td>"


def _table(r: StudyResults) -> str:
    cols = r.shown_columns()
    t = r.table[cols]
    head = "".join(f"<th onclick='sortBy(this)'>{html.escape(c)}</th>" for c in cols)
    body = "".join("<tr>" + "".join(_cell(x if c != "key" else str(x)[:10]) for c, x in zip(cols, row)) + "</tr>"
                   for row in t.itertuples(index=False))
    return (f"<h2>The study table</h2><p class='note'>Click a heading to sort. Keys shortened to 10 characters.</p>"
            f"<div class='scroll'><table id='study-table'><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>")


def _temperatures(r: StudyResults, chosen: list[str]) -> str:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    fig = make_subplots(rows=1, cols=2, subplot_titles=("front tire", "rear tire"), shared_yaxes=True)
    for col, end in enumerate(("front", "rear"), start=1):
        for lo, hi in r.windows(end, chosen):  # more than one where a factor changes the compound
            fig.add_hrect(y0=lo, y1=hi, fillcolor="green", opacity=0.12, line_width=0, row=1, col=col)
        for i, key in enumerate(chosen):
            ch = r.channels(key)
            t = ch.index.to_numpy()
            for layer in LAYERS:
                name = f"{end}.{layer}"
                if name not in ch:
                    continue
                fig.add_trace(go.Scatter(x=t, y=ch[name].to_numpy() - 273.15, mode="lines",
                                         name=f"{r.label(key)}: {layer.removeprefix('T_').replace('_', ' ')}",
                                         legendgroup=key, showlegend=col == 1,
                                         line=dict(color=COLOURS[i % len(COLOURS)], dash=DASHES[layer],
                                                   width=2 if layer == "T_tread_core" else 1)),
                              row=1, col=col)
    if not fig.data:
        return ""
    fig.update_xaxes(title_text="t [s]")
    fig.update_yaxes(title_text="temperature [degC]", col=1)
    fig.update_layout(height=520, title="Tread surface (dotted), core (solid) and base (dashed); the window of the "
                                        "tread core shaded", legend=dict(font=dict(size=9)))
    return "<h2>Layer temperatures</h2>" + _plot(fig, "plot-temperatures")


def _effects(r: StudyResults) -> str:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    from ..study.sensitivity import main_effects

    metrics, factors = r.headline()[:3], r.factors[:6]
    if not metrics or not factors:
        return ""
    fig = make_subplots(rows=len(metrics), cols=len(factors), shared_yaxes="rows",
                        row_titles=[m for m in metrics], column_titles=factors, vertical_spacing=0.12)
    ok = r.ok()
    for i, m in enumerate(metrics, start=1):
        effects = main_effects(ok, factors, m, sampled=r.sampled)
        for j, f in enumerate(factors, start=1):
            if f not in effects:
                continue
            e = effects[f]
            sampled = r.sampled
            fig.add_trace(go.Scatter(x=list(e.index), y=e.to_numpy(), mode="markers" if sampled else "lines+markers",
                                     marker=dict(size=5 if sampled else 9), showlegend=False, name=f"{m} / {f}"),
                          row=i, col=j)
    fig.update_layout(height=300 * len(metrics), title="Each factor's effect: the metric's mean at each of its values "
                                                       "(sampled designs: every run)")
    return "<h2>Factor effects</h2>" + _plot(fig, "plot-effects")


def _sobol(r: StudyResults) -> str:
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    indices = figures.sobol_table(r)
    if not indices:
        return ""
    fig = make_subplots(rows=1, cols=len(indices), subplot_titles=list(indices), shared_yaxes=True)
    for j, (metric, si) in enumerate(indices.items(), start=1):
        for name, colour in (("S1", "#1f77b4"), ("ST", "#ff7f0e")):
            fig.add_trace(go.Bar(x=list(si.index), y=si[name], name=name, marker_color=colour, showlegend=j == 1,
                                 error_y=dict(type="data", array=si[f"{name}_conf"])), row=1, col=j)
    fig.update_layout(barmode="group", height=420, title="Sobol indices: first order (S1) and total (ST), with "
                                                          "their 95 % bootstrap half-widths")
    rows = "".join(f"<tr><td>{html.escape(m)}</td><td>{html.escape(f)}</td>" + "".join(_cell(float(si.loc[f, c]))
                   for c in ("S1", "S1_conf", "ST", "ST_conf")) + "</tr>" for m, si in indices.items() for f in si.index)
    return ("<h2>Sobol indices</h2>" + _plot(fig, "plot-sobol") +
            f"<table><tr><th>metric</th><th>factor</th><th>S1</th><th>S1 conf</th><th>ST</th><th>ST conf</th></tr>{rows}</table>")


def _pareto(r: StudyResults) -> str:
    import plotly.graph_objects as go

    if r.kind != "optimize":
        return ""
    names = list(r.study["design"].get("objectives", {}))
    t = r.table
    if len(names) < 1 or not all(n in t for n in names):
        return ""
    x = names[0]
    y = names[1] if len(names) > 1 else "trial"
    fig = go.Figure()
    feasible = t["feasible"].astype(bool) if "feasible" in t else pd.Series(True, index=t.index)
    front = t["pareto"].astype(bool) if "pareto" in t else pd.Series(False, index=t.index)
    for mask, name, style in ((~feasible, "infeasible or failed", dict(color="#bbb", size=6)),
                              (feasible & ~front, "feasible", dict(color="#1f77b4", size=7)),
                              (front, "Pareto front" if len(names) > 1 else "best", dict(color="#d62728", size=10))):
        sub = t[mask]
        fig.add_trace(go.Scatter(x=sub[x], y=sub[y], mode="markers", name=name, marker=style,
                                 text=[f"trial {n}" for n in sub.get("trial", sub.index)]))
    directions = r.study["design"]["objectives"]
    fig.update_layout(height=480, title=f"Optimization: {', '.join(f'{n} ({d})' for n, d in directions.items())}",
                      xaxis_title=x, yaxis_title=y)
    return "<h2>Pareto front</h2>" + _plot(fig, "plot-pareto")


def _table4(r: StudyResults) -> str:
    """The source paper's Table 4 for every run: the rear tire's mean
    longitudinal and lateral force, and the mean speed."""
    cols = {"rear.mean_abs_Fx[N]": "mean |Fx| rear [N]", "rear.mean_abs_Fy[N]": "mean |Fy| rear [N]",
            "mean_speed[m/s]": "mean speed [m/s]"}
    ok = r.ok()
    if not all(c in ok for c in cols):
        return ""
    rows = "".join(f"<tr><td>{html.escape(r.label(k))}</td>" + "".join(_cell(float(v)) for v in vals) + "</tr>"
                   for k, *vals in ok[["key", *cols]].itertuples(index=False))
    return ("<h2>Rear forces and speed (the source paper's Table 4)</h2>"
            "<table><tr><th>run</th>" + "".join(f"<th>{html.escape(v)}</th>" for v in cols.values()) +
            f"</tr>{rows}</table>")


def _parameters(r: StudyResults) -> str:
    values = r.parameters()
    items = []
    for key in r.table["key"]:
        v = values.get(key)
        if v is None:
            continue
        body = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(str(x))}</td></tr>" for k, x in v.items())
        items.append(f"<details><summary>{html.escape(key)}: {html.escape(r.label(key))}</summary><table>{body}</table></details>")
    return "<h2>The parameters of every run</h2>" + "".join(items)
