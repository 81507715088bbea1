"""The project's edges, each rule kept in one place: every error class in errors.py, one
loopback check, one HTTP error shape, one skip policy for optional packages in the tests."""

from __future__ import annotations

import ast
import builtins
from pathlib import Path

import pytest

from yolo_robot import errors
from yolo_robot.extras import EXTRA_LIBRARIES
from yolo_robot.net import is_loopback

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "src" / "yolo_robot"
TESTS = REPO / "tests"
#: Libraries only the tests use, with the extra that brings them (scipy comes with
#: scikit-learn, markdown with mkdocs); every other optional one is in EXTRA_LIBRARIES.
TEST_LIBRARIES = {"playwright": "dev", "httpx": "dev", "markdown": "docs", "scipy": "train"}
EXTRA_OF = {module: extra for module, _, extra in EXTRA_LIBRARIES} | TEST_LIBRARIES


def _trees(root: Path) -> dict[Path, ast.Module]:
    return {p: ast.parse(p.read_text(encoding="utf-8"), str(p)) for p in sorted(root.rglob("*.py"))}


def _name(node: ast.expr) -> str:
    return (
        node.id
        if isinstance(node, ast.Name)
        else node.attr
        if isinstance(node, ast.Attribute)
        else ""
    )


def test_every_error_class_is_declared_in_errors_py_with_the_root_and_a_builtin() -> None:
    trees = _trees(SRC)
    known = {n for n in dir(builtins) if isinstance(getattr(builtins, n), type)}
    exceptions = {n for n in known if issubclass(getattr(builtins, n), BaseException)}
    classes = [
        (path, node)
        for path, tree in trees.items()
        for node in ast.walk(tree)
        if isinstance(node, ast.ClassDef)
    ]
    grew = True
    while grew:  # by name: a class is an exception if one of its bases is
        grew = False
        for _, node in classes:
            if node.name not in exceptions and any(_name(b) in exceptions for b in node.bases):
                exceptions.add(node.name)
                grew = True
    outside = [
        f"{path.relative_to(SRC)}:{node.lineno} {node.name}"
        for path, node in classes
        if node.name in exceptions and not node.name.startswith("_") and path != SRC / "errors.py"
    ]
    assert outside == []
    for name in errors.__all__:
        cls = getattr(errors, name)
        assert issubclass(cls, errors.YoloError), name
        if cls is not errors.YoloError:
            assert any(
                b.__module__ == "builtins" and b not in (Exception, BaseException, object)
                for b in cls.__mro__
            ), f"{name} derives from no builtin but Exception"


@pytest.mark.parametrize(
    ("host", "loop"),
    [
        ("127.0.0.1", True),
        ("127.0.0.2", True),
        ("127.8.9.10", True),
        ("::1", True),
        ("[::1]", True),
        ("LocalHost", True),
        (" localhost ", True),
        ("0.0.0.0", False),
        ("::", False),
        ("[::]", False),
        ("10.0.0.2", False),
        ("192.168.1.20", False),
        ("robot.local", False),
        ("localhost.example.org", False),
        ("", False),
    ],
)
def test_one_loopback_rule_for_the_panel_and_the_hub(host: str, loop: bool) -> None:
    assert is_loopback(host) is loop


def test_loopback_is_decided_in_one_place() -> None:
    """No second ``is_loopback`` and no other ``ipaddress...is_loopback`` in the package."""
    places = [
        f"{path.relative_to(SRC)}:{node.lineno}"
        for path, tree in _trees(SRC).items()
        for node in ast.walk(tree)
        if (isinstance(node, ast.FunctionDef) and node.name == "is_loopback")
        or (isinstance(node, ast.Attribute) and node.attr == "is_loopback")
    ]
    assert [p.split(":")[0] for p in places] == ["net.py", "net.py"], places


def test_http_errors_are_made_in_one_place() -> None:
    """The panel's, the designer's and the hub's routes answer a refusal only through
    ``web.http.error_response``: no plain-text error, no JSON error of another shape."""
    found = []
    for folder in ("web", "hub"):
        for path, tree in _trees(SRC / folder).items():
            if path == SRC / "web" / "http.py":
                continue
            for node in ast.walk(tree):
                if not isinstance(node, ast.Call):
                    continue
                name = _name(node.func)
                refusal = name == "PlainTextResponse" or (
                    name == "JSONResponse"
                    and (any(k.arg == "status_code" for k in node.keywords) or len(node.args) > 1)
                )
                if refusal:
                    found.append(f"{path.relative_to(SRC)}:{node.lineno} {name}")
    assert found == []


def _importorskips(tree: ast.Module) -> list[ast.Call]:
    return [
        node
        for node in ast.walk(tree)
        if isinstance(node, ast.Call) and _name(node.func) == "importorskip"
    ]


def _skipped_at_top(tree: ast.Module) -> set[str]:
    """Top modules a file skips without, at module level (for a conftest: its folder)."""
    out = set()
    for stmt in tree.body:
        value = stmt.value if isinstance(stmt, ast.Expr | ast.Assign) else None
        if isinstance(value, ast.Call) and _name(value.func) == "importorskip":
            first = value.args[0]
            assert isinstance(first, ast.Constant)
            out.add(str(first.value).split(".")[0])
    return out


def test_tests_skip_optional_packages_one_way_naming_the_extra() -> None:
    """``pytest.importorskip("pkg", reason="pip install 'yolo-robot[extra]'")``, with the
    extra of EXTRA_LIBRARIES; never ``find_spec`` or a try/except skip; and a test file
    imports an optional package only where it (or its folder's conftest) skipped first."""
    trees = {p: t for p, t in _trees(TESTS).items() if "tools" not in p.relative_to(TESTS).parts}
    problems = []
    for path, tree in trees.items():
        where = path.relative_to(REPO)
        for call in _importorskips(tree):
            first = call.args[0] if call.args else None
            module = str(first.value) if isinstance(first, ast.Constant) else "?"
            reason = {k.arg: k.value for k in call.keywords}.get("reason")
            extra = EXTRA_OF.get(module.split(".")[0])
            want = f"pip install 'yolo-robot[{extra}]'"
            if extra is None:
                problems.append(f"{where}:{call.lineno} {module}: an extra no table names")
            elif not (isinstance(reason, ast.Constant) and reason.value == want):
                problems.append(f"{where}:{call.lineno} {module}: reason must be {want!r}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute | ast.Name) and _name(node) == "find_spec":
                problems.append(f"{where}:{node.lineno} find_spec: use pytest.importorskip")
        skipped = {str(c.args[0].value).split(".")[0] for c in _importorskips(tree) if c.args}  # type: ignore[attr-defined]
        for folder in [path.parent, *path.parent.parents]:
            conftest = folder / "conftest.py"
            if conftest in trees:
                skipped |= _skipped_at_top(trees[conftest])
            if folder == TESTS:
                break
        guarded = {
            id(n)
            for t in ast.walk(tree)
            if isinstance(t, ast.Try)
            and any(
                _name(h.type) in ("ImportError", "ModuleNotFoundError")
                for h in t.handlers
                if h.type
            )
            for n in ast.walk(t)
        }
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top in EXTRA_OF and top not in skipped and id(node) not in guarded:
                    problems.append(f"{where}:{node.lineno} imports {name} without a skip")
    assert problems == [], "\n".join(problems)


BRITISH_NAMES_LEFT: dict[tuple[str, str], int] = {}


def test_python_names_spell_behavior_and_color_the_american_way() -> None:
    """The code's names say ``behavior``/``color``; words, file keys (``social.behaviours``),
    wire keys and export tier names keep theirs (they are strings, not names)."""
    found: dict[tuple[str, str], int] = {}
    for path, tree in _trees(SRC).items():
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                name = node.name
            elif isinstance(node, ast.Name):
                name = node.id
            elif isinstance(node, ast.Attribute):
                name = node.attr
            elif isinstance(node, ast.arg) or (isinstance(node, ast.keyword) and node.arg):
                name = node.arg
            elif isinstance(node, ast.alias):
                name = node.asname or node.name
            else:
                continue
            if "behaviour" in name.lower() or "colour" in name.lower():
                key = (path.relative_to(SRC).as_posix(), name)
                found[key] = found.get(key, 0) + 1
    grown = {k: n for k, n in found.items() if n > BRITISH_NAMES_LEFT.get(k, 0)}
    assert grown == {}
