"""The shipped default model scores on the real traces exactly what docs/shapes.md says.

The documented figures are read from one place, the benchmark table in docs/shapes.md (the
``(d) default model ...`` rows that ``benchmarks/shapes_benchmark.py`` prints): a new model
comes with a new table, and this test follows it. The default model is fixed, so its
accuracy on dev.txt is one number, not a spread: a rebuild that scores worse (or better
without the docs saying so) fails here. Skipped when ../shared is absent.
"""

from __future__ import annotations

import re
from pathlib import Path

from yolo_robot.shapes import load_recognizer
from yolo_robot.shapes.datasets import Trace
from yolo_robot.shapes.evaluation import evaluate
from yolo_robot.vocab import Shape

DOC = Path(__file__).resolve().parents[2] / "docs" / "shapes.md"
FIVE = (Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT)
ROWS = {
    "7 shapes": "(d) default model (synthetic only), 7 shapes",
    "5 shapes": "(d) default model (synthetic only), 5 shapes",
    "5 shapes, always blend": "(d) default model, 5 shapes, always blend",
}


def documented() -> dict[str, str]:
    """The accuracy (as printed, e.g. "76.5") of each (d) row of the benchmark table."""
    text = DOC.read_text(encoding="utf-8")
    out: dict[str, str] = {}
    for key, label in ROWS.items():
        m = re.search(rf"^{re.escape(label)}\s+(\d+\.\d) % ± ", text, re.MULTILINE)
        assert m, f"docs/shapes.md: no benchmark row {label!r}"
        out[key] = m.group(1)
    return out


def test_the_documented_rows_are_there() -> None:
    assert set(documented()) == set(ROWS)


def test_default_model_accuracy_on_the_real_traces_is_the_documented_one(
    dev_traces: list[Trace],
) -> None:
    x = [t.points for t in dev_traces]
    y = [t.label for t in dev_traces]
    default = load_recognizer()
    models = {
        "7 shapes": default,
        "5 shapes": default.restricted(FIVE),
        "5 shapes, always blend": default.with_rocket_margin(None).restricted(FIVE),
    }
    want = documented()
    got = {k: f"{100 * evaluate(rec, x, y).accuracy:.1f}" for k, rec in models.items()}
    assert got == want, (
        f"default model on {len(y)} real traces: {got}, docs/shapes.md says {want} "
        "(rerun benchmarks/shapes_benchmark.py and update its table with the model)"
    )
