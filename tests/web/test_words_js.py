"""The page's word tables (web/static/words.js) are keyed by the declared values: a role,
an end reason or a shape the engine does not have is a typo the page would never show."""

from __future__ import annotations

import re
from importlib import resources

from yolo_robot.events import EndReason
from yolo_robot.vocab import Phase, Role, Shape
from yolo_robot.wording import END_WORDS


def _table(name: str) -> dict[str, str]:
    js = (resources.files("yolo_robot.web") / "static" / "words.js").read_text("utf-8")
    start = js.index(f"const {name} = {{")
    block = js[start : js.index("};", start)]
    return dict(re.findall(r'(\w+): "([^"]*)"', block))


def test_ended_words_are_keyed_by_end_reasons_as_the_terminal_words_are() -> None:
    ended = _table("ENDED")
    assert set(ended) <= {r.value for r in EndReason}
    assert set(ended) == {str(r) for r in END_WORDS}


def test_role_words_are_keyed_by_roles_the_rest_worded_in_code() -> None:
    role = _table("ROLE")
    assert set(role) <= {r.value for r in Role}
    # doingWords() words these three from the behaviour's details, not from the table
    assert {r.value for r in Role} - set(role) == {"social", "creativity", "manual"}


def test_shape_and_phase_words_are_keyed_by_the_vocabulary() -> None:
    assert set(_table("SHAPE")) == {s.value for s in Shape}
    assert set(_table("A_SHAPE")) == {s.value for s in Shape.drawable()}
    assert set(_table("PHASE")) == {p.value for p in Phase}
