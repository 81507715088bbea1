"""The offline HTML report: per session a timeline and the figures, then by condition.

Images are PNGs drawn with matplotlib's Agg backend (no display needed) and embedded in the
page as data URIs, so ``report.html`` opens anywhere with no network: no CDN, no scripts.
``figures.json`` beside it holds the same numbers for scripts.
"""

from __future__ import annotations

import base64
import html
import io
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from yolo_robot.research.figures import (
    PHASES,
    ConditionFigures,
    SessionFigures,
    by_condition,
)
from yolo_robot.research.model import SessionData, load_session

__all__ = ["ROLE_COLOURS", "write_report"]

ROLE_COLOURS: dict[str, str] = {
    "hello": "#4daf4a",
    "goodbye": "#984ea3",
    "puppeteer": "#bbbbbb",
    "idle": "#e5e5e5",
    "attention": "#e41a1c",
    "social": "#ff7f00",
    "creativity": "#377eb8",
    "manual": "#a65628",
}
_PHASE_COLOURS = {"rising_action": "#fff5d6", "climax": "#ffd9d9", "falling_action": "#e0ecff"}
_RESPONSE_KEYS = ("social", "creativity/mirror", "creativity/contrast")


def _png(fig: Any) -> str:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def timeline_png(s: SessionData) -> str:
    """One row per tier: phases as bands, touches, behaviours by role, shapes, sync."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    fig = Figure(figsize=(12, 3.2))
    ax = fig.add_subplot()
    rows = ["sync", "shape", "touch", "behaviour", "phase"]
    for iv in s.tier("phase"):
        ax.axvspan(iv.onset, iv.end, color=_PHASE_COLOURS.get(iv.value, "#eee"), zorder=0)
        ax.text(iv.onset + 1, 4, iv.value.replace("_", " "), va="center", fontsize=8)
    y = {name: i for i, name in enumerate(rows)}
    beh = s.tier("behaviour")
    ax.broken_barh(
        [(iv.onset, max(iv.duration, 0.2)) for iv in beh],
        (y["behaviour"] - 0.35, 0.7),
        facecolors=[ROLE_COLOURS.get(iv.role, "#666") for iv in beh],
    )
    ax.broken_barh(
        [(iv.onset, iv.duration) for iv in s.tier("touch")],
        (y["touch"] - 0.35, 0.7),
        facecolors="#333333",
    )
    for iv in s.tier("shape"):
        ax.broken_barh([(iv.onset, iv.duration)], (y["shape"] - 0.35, 0.7), facecolors="#66c2a5")
        ax.text(iv.onset, y["shape"] + 0.45, iv.value, fontsize=6)
    for iv in s.tier("sync"):
        ax.vlines(iv.onset, y["sync"] - 0.35, y["sync"] + 0.35, colors="#000000")
    ax.set_yticks(range(len(rows)), rows)
    ax.set_xlabel("session time (s)")
    ax.set_xlim(0, max(s.end_time, 1.0))
    # Roles this version does not know (a newer log, a hand-edited one) get no legend entry.
    used = [r for r in ROLE_COLOURS if r in {iv.role for iv in beh}]
    ax.legend(
        handles=[Patch(color=ROLE_COLOURS[r], label=r) for r in used if r in ROLE_COLOURS],
        loc="upper center",
        bbox_to_anchor=(0.5, -0.25),
        ncol=8,
        fontsize=7,
        frameon=False,
    )
    fig.tight_layout()
    return _png(fig)


def responses_png(responses: dict[str, dict[str, int]], title: str) -> str:
    """Responses per phase, stacked by role and technique."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5, 2.8))
    ax = fig.add_subplot()
    bottom = [0.0] * len(PHASES)
    colours = {
        "social": "#ff7f00",
        "creativity/mirror": "#377eb8",
        "creativity/contrast": "#1b3b6f",
    }
    for key in _RESPONSE_KEYS:
        vals = [float(responses.get(p, {}).get(key, 0)) for p in PHASES]
        ax.bar(
            [p.replace("_", " ") for p in PHASES],
            vals,
            bottom=bottom,
            label=key,
            color=colours[key],
        )
        bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
    ax.set_ylabel("responses")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _png(fig)


def _table(rows: Sequence[tuple[str, Any]]) -> str:
    cells = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows
    )
    return f"<table>{cells}</table>"


def _responses_table(responses: dict[str, dict[str, int]]) -> str:
    head = "".join(f"<th>{k}</th>" for k in _RESPONSE_KEYS)
    body = ""
    for p in PHASES:
        row = responses.get(p, {})
        body += f"<tr><th>{p}</th>" + "".join(f"<td>{row.get(k, 0)}</td>" for k in _RESPONSE_KEYS)
        body += "</tr>"
    return f'<table class="grid"><tr><th>phase</th>{head}</tr>{body}</table>'


def _figures_rows(d: dict[str, Any]) -> list[tuple[str, Any]]:
    keys = [k for k in d if k not in ("responses", "behaviours_by_role")]
    return [(k.replace("_", " "), "—" if d[k] is None else d[k]) for k in keys]


_CSS = """body{font-family:sans-serif;margin:2em;max-width:80em}table{border-collapse:collapse;
margin:.5em 0}th,td{border:1px solid #ccc;padding:.2em .6em;text-align:left;font-size:90%}
img{max-width:100%}section{border-top:2px solid #444;margin-top:2em}"""


def write_report(logs: Sequence[Path], out: Path) -> Path:
    """Write ``out/report.html`` and ``out/figures.json``; returns the HTML path."""
    sessions = [load_session(p) for p in logs]
    figures = [SessionFigures.of(s) for s in sessions]
    conditions: list[ConditionFigures] = by_condition(figures)
    out.mkdir(parents=True, exist_ok=True)
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>YOLO sessions</title>",
        f"<style>{_CSS}</style></head><body><h1>YOLO sessions</h1>",
        f"<p>{len(sessions)} session(s); times in session seconds; latency: from the end "
        "of a touch to the response it earned.</p>",
    ]
    for s, f in zip(sessions, figures, strict=True):
        d = f.as_dict()
        h = s.header
        parts.append(f"<section><h2>Session {html.escape(s.session_id)}</h2>")
        parts.append(
            _table(
                [
                    ("participant", s.participant or "—"),
                    ("condition", s.condition or "—"),
                    ("character", h.get("character", "—")),
                    ("started", h.get("started_at", "—")),
                    ("seed", h.get("seed", "—")),
                    ("ended", s.end_reason),
                    ("log", s.path.name if s.path else "—"),
                ]
            )
        )
        parts.append(f"<img alt='timeline' src='{timeline_png(s)}'>")
        parts.append("<h3>Figures</h3>" + _table(_figures_rows(d)))
        parts.append("<h3>Responses by role and technique per phase</h3>")
        parts.append(_responses_table(f.responses))
        parts.append(f"<img alt='responses' src='{responses_png(f.responses, s.session_id)}'>")
        parts.append("</section>")
    parts.append("<section><h2>By condition</h2>")
    for c in conditions:
        d = c.as_dict()
        name = c.condition or "(no condition)"
        parts.append(f"<h3>{html.escape(name)}</h3>" + _table(_figures_rows(d)))
        parts.append(_responses_table(c.responses))
        parts.append(f"<img alt='responses' src='{responses_png(c.responses, name)}'>")
    parts.append("</section></body></html>")
    page = out / "report.html"
    page.write_text("\n".join(parts), encoding="utf-8")
    from yolo_robot.research.participants import record_export

    for log in logs:  # a report holds several children: deletion names it, never deletes it
        record_export(log, "report", page)
    (out / "figures.json").write_text(
        json.dumps(
            {
                "sessions": [f.as_dict() for f in figures],
                "conditions": [c.as_dict() for c in conditions],
            },
            indent=2,
        )
        + "\n",
        encoding="utf-8",
    )
    return page
