"""The panel's parts stay parts: no class over 250 lines, a thin facade, no reaching in.

Read from the source with ``ast`` (issue 26): the controller was one class of 557 lines
with seven concerns, and the replay wrote its private fields.
"""

from __future__ import annotations

import ast
from pathlib import Path

import yolo_robot

SRC = Path(yolo_robot.__file__).parent
MAX_CLASS_LINES = 250
#: Statements a method of the facade may have (its docstring aside): it delegates.
MAX_FACADE_STATEMENTS = 4


def _tree(rel: str) -> ast.Module:
    return ast.parse((SRC / rel).read_text(encoding="utf-8"), rel)


def _modules(*folders: str) -> list[str]:
    return sorted(p.relative_to(SRC).as_posix() for f in folders for p in (SRC / f).glob("*.py"))


def _body(fn: ast.FunctionDef) -> list[ast.stmt]:
    first = fn.body[0]
    docstring = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
    return fn.body[1:] if docstring else fn.body


def test_no_class_of_the_web_package_is_over_250_lines() -> None:
    sizes = {
        f"{rel}:{node.name}": (node.end_lineno or node.lineno) - node.lineno + 1
        for rel in _modules("web")
        for node in ast.walk(_tree(rel))
        if isinstance(node, ast.ClassDef)
    }
    assert "web/controller.py:PanelController" in sizes and "web/runner.py:SessionRunner" in sizes
    assert {k: n for k, n in sizes.items() if n > MAX_CLASS_LINES} == {}


def test_the_controller_is_a_thin_facade() -> None:
    (facade,) = (
        n
        for n in ast.walk(_tree("web/controller.py"))
        if isinstance(n, ast.ClassDef) and n.name == "PanelController"
    )
    methods = [m for m in facade.body if isinstance(m, ast.FunctionDef)]
    fat = {
        m.name: len(_body(m))
        for m in methods
        if m.name != "__init__" and len(_body(m)) > MAX_FACADE_STATEMENTS
    }
    assert len(methods) > 30 and fat == {}


def test_nothing_in_web_or_hub_touches_another_objects_private_fields() -> None:
    """The replay and the hub's agent go through the `Panel` protocol and the publisher."""
    reaching = [
        f"{rel}:{node.lineno}: {ast.unparse(node)}"
        for rel in _modules("web", "hub")
        for node in ast.walk(_tree(rel))
        if isinstance(node, ast.Attribute)
        and node.attr.startswith("_")
        and not node.attr.startswith("__")
        and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"))
    ]
    assert reaching == []


def test_the_replay_is_a_panel_of_its_own_not_a_controller() -> None:
    """It shares the watched half (`Published`) with the controller, nothing else."""
    (replay,) = (
        n
        for n in ast.walk(_tree("web/replay.py"))
        if isinstance(n, ast.ClassDef) and n.name == "ReplayController"
    )
    assert [ast.unparse(b) for b in replay.bases] == ["Published"]


def test_only_the_hand_knows_whether_the_page_holds_the_robot() -> None:
    """Held by the page: web/hand.py. The page's app and the controller keep no copy
    (a state's ``held`` is the planner's, shown, not kept)."""
    writers = sorted(
        {
            rel
            for rel in _modules("web", "hub")
            for fn in ast.walk(_tree(rel))
            if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef)
            for node in ast.walk(fn)
            if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign)
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target])
            for leaf in ast.walk(target)
            if (isinstance(leaf, ast.Attribute) and leaf.attr in ("held", "holder"))
            or (isinstance(leaf, ast.Name) and leaf.id in ("held", "holding"))
        }
    )
    assert writers == ["web/hand.py"]
