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
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from yolo_robot.errors import LogError
from yolo_robot.log import read_logs
from yolo_robot.research.figures import (
    MEASURES,
    PHASES,
    ConditionFigures,
    SessionFigures,
    by_condition,
    by_participant,
    condition_summaries,
    responses_table,
)
from yolo_robot.research.model import (
    RESPONSE_KEYS,
    SessionData,
    Tier,
    load_session,
    session_from_records,
)
from yolo_robot.vocab import Role, Technique

__all__ = ["ROLE_COLORS", "TECHNIQUE_COLORS", "behavior_color", "label_rows", "write_report"]

ROLE_COLORS: dict[str, str] = {
    Role.HELLO: "#4daf4a",
    Role.GOODBYE: "#984ea3",
    Role.PUPPETEER: "#bbbbbb",
    Role.IDLE: "#e5e5e5",
    Role.ATTENTION: "#e41a1c",
    Role.SOCIAL: "#ff7f00",
    Role.CREATIVITY: "#377eb8",
    Role.MANUAL: "#a65628",
}
#: Creativity responses by technique: mirror and contrast must never look alike.
TECHNIQUE_COLORS: dict[str, str] = {"mirror": "#377eb8", "contrast": "#e7298a"}
#: Robot faults: black, a colour no role or technique has.
FAULT_COLOR = "#000000"
_PHASE_COLORS = {"rising_action": "#fff5d6", "climax": "#ffd9d9", "falling_action": "#e0ecff"}


def behavior_color(role: str, technique: str = "") -> str:
    """A creativity response is coloured by its technique, anything else by its role."""
    if role == Role.CREATIVITY and technique in TECHNIQUE_COLORS:
        return TECHNIQUE_COLORS[technique]
    return ROLE_COLORS.get(role, "#666666")


def label_rows(
    spans: Sequence[tuple[float, str]], char_width: float, rows: int = 3
) -> list[int | None]:
    """For labels at ``x`` of ``len(text) * char_width`` data units: the row each goes
    in so that none overlaps another, or None where every row is taken (not drawn)."""
    ends = [float("-inf")] * rows
    out: list[int | None] = []
    for x, text in spans:
        free = next((i for i in range(rows) if ends[i] <= x), None)
        if free is not None:
            ends[free] = x + (len(text) + 1) * char_width
        out.append(free)
    return out


_RESPONSE_KEYS = RESPONSE_KEYS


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

    fig = Figure(figsize=(12, 3.5))
    ax = fig.add_subplot()
    rows: list[str] = [Tier.FAULT, Tier.SYNC, Tier.SHAPE, Tier.TOUCH, Tier.BEHAVIOR, Tier.PHASE]
    for iv in s.tier(Tier.PHASE):
        ax.axvspan(iv.onset, iv.end, color=_PHASE_COLORS.get(iv.value, "#eee"), zorder=0)
        ax.text(iv.onset + 1, len(rows) - 1, iv.value.replace("_", " "), va="center", fontsize=8)
    y = {name: i for i, name in enumerate(rows)}
    beh = s.tier(Tier.BEHAVIOR)
    ax.broken_barh(
        [(iv.onset, max(iv.duration, 0.2)) for iv in beh],
        (y["behaviour"] - 0.35, 0.7),
        facecolors=[behavior_color(iv.role, iv.technique) for iv in beh],
    )
    ax.broken_barh(
        [(iv.onset, iv.duration) for iv in s.tier(Tier.TOUCH)],
        (y["touch"] - 0.35, 0.7),
        facecolors="#333333",
    )
    shapes = s.tier(Tier.SHAPE)
    span = max(s.end_time, 1.0)
    # about 4.2 px per character at 6 pt, on an axis about 1150 px wide
    levels = label_rows([(iv.onset, iv.value) for iv in shapes], span * 4.2 / 1150)
    for iv, level in zip(shapes, levels, strict=True):
        ax.broken_barh([(iv.onset, iv.duration)], (y["shape"] - 0.35, 0.7), facecolors="#66c2a5")
        if level is not None:
            ax.text(iv.onset, y["shape"] - 0.3 + 0.22 * level, iv.value, fontsize=6)
    for iv in s.tier(Tier.SYNC):
        ax.vlines(iv.onset, y["sync"] - 0.35, y["sync"] + 0.35, colors="#000000")
    for iv in s.tier(Tier.FAULT):  # a lost sensor as a span, an instant as a tick
        if iv.duration > 0:
            ax.broken_barh(
                [(iv.onset, iv.duration)],
                (y["fault"] - 0.35, 0.7),
                facecolors=FAULT_COLOR,
                hatch="//",
            )
        else:
            ax.vlines(
                iv.onset, y["fault"] - 0.35, y["fault"] + 0.35, colors=FAULT_COLOR, linewidth=2
            )
    ax.set_yticks(range(len(rows)), rows)
    ax.set_xlabel("session time (s)")
    ax.set_xlim(0, max(s.end_time, 1.0))
    used = sorted({iv.role for iv in beh if iv.role in ROLE_COLORS}, key=list(ROLE_COLORS).index)
    handles = []
    for r in used:
        if r == Role.CREATIVITY:
            techniques = sorted({iv.technique for iv in beh if iv.role == r and iv.technique})
            handles += [
                Patch(color=TECHNIQUE_COLORS.get(t, ROLE_COLORS[r]), label=f"creativity/{t}")
                for t in techniques
            ]
        else:
            handles.append(Patch(color=ROLE_COLORS[r], label=r))
    if s.tier(Tier.FAULT):
        handles.append(Patch(color=FAULT_COLOR, label="robot fault"))
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.25),
        ncol=9,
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
    colors = {
        RESPONSE_KEYS[0]: ROLE_COLORS[Role.SOCIAL],
        RESPONSE_KEYS[1]: TECHNIQUE_COLORS[Technique.MIRROR],
        RESPONSE_KEYS[2]: TECHNIQUE_COLORS[Technique.CONTRAST],
    }
    for key in _RESPONSE_KEYS:
        vals = [float(responses.get(p, {}).get(key, 0)) for p in PHASES]
        ax.bar(
            [p.replace("_", " ") for p in PHASES],
            vals,
            bottom=bottom,
            label=key,
            color=colors[key],
        )
        bottom = [b + v for b, v in zip(bottom, vals, strict=True)]
    ax.set_ylabel("responses")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _png(fig)


def paths_png(s: SessionData, limit: int = 24) -> str | None:
    """The child's movement of each touch, re-read from the log's ``path`` events, with
    the shape(s) recognised in it (None for a log without paths)."""
    from matplotlib.figure import Figure

    from yolo_robot.research.paths import touch_paths

    paths = touch_paths(s.records)[:limit]
    if not paths:
        return None
    cols = min(8, len(paths))
    rows = (len(paths) + cols - 1) // cols
    fig = Figure(figsize=(1.5 * cols, 1.6 * rows))
    shapes = s.tier(Tier.SHAPE)
    for i, p in enumerate(paths):
        ax = fig.add_subplot(rows, cols, i + 1)
        xs, ys = [q[0] for q in p.points], [q[1] for q in p.points]
        ax.plot(xs, ys, color="#333333", linewidth=0.8)
        ax.plot(xs[:1], ys[:1], "o", color="#4daf4a", markersize=2)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xticks([])
        ax.set_yticks([])
        names = [iv.value for iv in shapes if p.start - 1e-6 <= iv.end <= p.end + 1e-6]
        ax.set_title(f"{p.start:.0f} s: {', '.join(names) or '—'}", fontsize=6)
    fig.tight_layout()
    return _png(fig)


def _summary_cell(d: dict[str, Any]) -> str:
    if d["mean"] is None:
        return "—"
    if d["sd"] is None:
        return f"{d['mean']:g} (n {d['n']})"
    lo, hi = d["ci95"]
    return f"{d['mean']:g} ± {d['sd']:g} [{lo:g}, {hi:g}] (n {d['n']})"


def _participants_table(rows: Sequence[dict[str, Any]]) -> str:
    head = "".join(f"<th>{html.escape(m.replace('_', ' '))}</th>" for m in MEASURES)
    body = ""
    for r in rows:
        cells = "".join(f"<td>{'—' if r[m] is None else r[m]}</td>" for m in MEASURES)
        body += (
            f"<tr><td>{html.escape(r['condition'] or '—')}</td>"
            f"<td>{html.escape(r['participant'] or '—')}</td><td>{r['sessions']}</td>{cells}</tr>"
        )
    return (
        f'<table class="grid"><tr><th>condition</th><th>participant</th><th>sessions</th>'
        f"{head}</tr>{body}</table>"
    )


def _conditions_table(summaries: dict[str, dict[str, Any]]) -> str:
    head = "".join(f"<th>{html.escape(m.replace('_', ' '))}</th>" for m in MEASURES)
    body = ""
    for cond, by_measure in summaries.items():
        cells = "".join(f"<td>{_summary_cell(by_measure[m])}</td>" for m in MEASURES)
        body += f"<tr><th>{html.escape(cond or '—')}</th>{cells}</tr>"
    return f'<table class="grid"><tr><th>condition</th>{head}</tr>{body}</table>'


def _phase_technique_table(rows: Sequence[tuple[str, str, dict[str, int], int]]) -> str:
    head = "".join(f"<th>{k}</th>" for k in _RESPONSE_KEYS)
    body = ""
    for cond, phase, counts, n in rows:
        cells = "".join(
            f"<td>{counts[k]} ({counts[k] / n:.1f} per session)</td>" for k in _RESPONSE_KEYS
        )
        body += f"<tr><th>{html.escape(cond or '—')}</th><th>{phase}</th>{cells}</tr>"
    return f'<table class="grid"><tr><th>condition</th><th>phase</th>{head}</tr>{body}</table>'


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


def write_report(
    logs: Sequence[Path], out: Path, skipped: Callable[[LogError], None] | None = None
) -> Path:
    """Write ``out/report.html`` and ``out/figures.json``; returns the HTML path. With
    ``skipped``, a log that cannot be read is left out and handed to it (else refused)."""
    if skipped is None:
        sessions = [load_session(p) for p in logs]
    else:
        read = read_logs(logs, skipped)
        sessions = [session_from_records(records, p) for p, records in read]
        logs = [p for p, _ in read]
    figures = [SessionFigures.of(s) for s in sessions]
    conditions: list[ConditionFigures] = by_condition(figures)
    participants = by_participant(figures)
    summaries = condition_summaries(participants)
    summary_dicts = {c: {m: v.as_dict() for m, v in d.items()} for c, d in summaries.items()}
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
                    ("experimenter", h.get("experimenter") or "—"),
                    ("character", h.get("character", "—")),
                    ("character sha256", h.get("character_sha256") or "—"),
                    ("started", h.get("started_at", "—")),
                    ("seed", h.get("seed", "—")),
                    ("ended", s.end_reason),
                    ("log", s.path.name if s.path else "—"),
                ]
            )
        )
        parts.append(f"<img alt='timeline' src='{timeline_png(s)}'>")
        faults = s.tier(Tier.FAULT)
        if faults:  # a dead sensor must not read like a child who made no shapes
            parts.append(f"<h3 class='faults'>Robot faults ({len(faults)})</h3>")
            parts.append(
                _table(
                    [
                        (
                            f"{iv.onset:.2f} s" + (f" – {iv.end:.2f} s" if iv.duration else ""),
                            str(iv.detail.get("text") or iv.value),
                        )
                        for iv in faults
                    ]
                )
            )
        movement = paths_png(s)
        if movement is not None:
            parts.append("<h3>The child's movement, touch by touch (from the log)</h3>")
            parts.append(f"<img alt='touch paths' src='{movement}'>")
        parts.append("<h3>Figures</h3>" + _table(_figures_rows(d)))
        parts.append("<h3>Responses by role and technique per phase</h3>")
        parts.append(_responses_table(f.responses))
        parts.append(f"<img alt='responses' src='{responses_png(f.responses, s.session_id)}'>")
        parts.append("</section>")
    parts.append("<section><h2>Participants, then conditions</h2>")
    parts.append(
        "<p>Each participant's sessions in a condition are averaged first (sessions of one "
        "child are not independent); each condition then gives the mean ± SD of those "
        "participant means, a 95 % t interval and n (participants).</p>"
    )
    parts.append("<h3>Per participant and condition</h3>")
    parts.append(_participants_table([p.as_dict() for p in participants]))
    parts.append("<h3>Per condition (over participants)</h3>")
    parts.append(_conditions_table(summary_dicts))
    parts.append("<h3>Responses by phase and technique</h3>")
    parts.append(_phase_technique_table(responses_table(figures)))
    parts.append("</section><section><h2>By condition, sessions pooled</h2>")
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
                "participants": [p.as_dict() for p in participants],
                "condition_summaries": summary_dicts,
                "conditions": [c.as_dict() for c in conditions],
            },
            indent=2,
        )
        + "\n",
        encoding="utf-8",
    )
    return page
