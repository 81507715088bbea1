"""The API reference documents every parameter of the public API.

The public API is what ``yolo_robot`` exports and the members docs/api.md renders; each
public function, method and class constructor names each of its parameters in an
``Args:`` (or, for a dataclass, ``Attributes:``) section of its docstring: the Google
style mkdocs.yml's renderer is configured for, which shows them as a table.
"""

from __future__ import annotations

import dataclasses
import enum
import importlib
import inspect
import re
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import yolo_robot

API_PAGE = Path(__file__).resolve().parents[2] / "docs" / "api.md"
_SECTION = re.compile(r"^(Args|Arguments|Parameters|Attributes|Keyword Args):\s*$")
_ENTRY = re.compile(r"^    \*{0,2}(\w+)\s*(\([^)]*\))?:")


def documented_names(doc: str | None) -> set[str]:
    """The parameter names of a Google-style docstring's Args/Attributes sections."""
    names: set[str] = set()
    inside = False
    for line in inspect.cleandoc(doc or "").splitlines():
        if _SECTION.match(line):
            inside = True
        elif inside and line and not line.startswith(" "):
            inside = False
        elif inside and (m := _ENTRY.match(line)):
            names.add(m.group(1))
    return names


def parameters(fn: Callable[..., Any]) -> list[str]:
    """The parameters a caller passes (not ``self``/``cls``, not private ones)."""
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):  # a builtin without a signature
        return []
    return [p for p in sig.parameters if p not in ("self", "cls") and not p.startswith("_")]


def public_members() -> Iterator[tuple[str, Any]]:
    """(dotted name, object) of the package's exports and docs/api.md's members."""
    page = API_PAGE.read_text(encoding="utf-8")
    blocks = re.findall(r"^::: (\S+)\n((?:    .*\n)*)", page, re.M)
    seen: set[int] = set()
    for module_name, options in blocks:
        module = importlib.import_module(module_name)
        listed = re.search(r"members: \[(.*?)\]", options)
        items = re.search(r"members:\n((?:\s+- .*\n)+)", options)
        if listed:
            names = [n.strip() for n in listed.group(1).split(",")]
        elif items:
            names = re.findall(r"- (\S+)", items.group(1))
        else:
            names = list(getattr(module, "__all__", None) or [])
        for name in names:
            obj = getattr(module, name)
            if id(obj) not in seen and (inspect.isclass(obj) or inspect.isfunction(obj)):
                seen.add(id(obj))
                yield f"{module_name}.{name}", obj


def undocumented(qual: str, obj: Any) -> Iterator[tuple[str, list[str]]]:
    """(dotted name, its parameters missing from its docstring) of ``obj`` and its methods."""
    if inspect.isfunction(obj):
        missing = [p for p in parameters(obj) if p not in documented_names(inspect.getdoc(obj))]
        if missing:
            yield qual, missing
        return
    if not issubclass(obj, enum.Enum):
        # the constructor: documented on the class, or on the __init__ it inherits
        owner = next(c for c in obj.__mro__ if "__init__" in vars(c))
        if owner is not object and not (issubclass(obj, BaseException) and owner is not obj):
            have = documented_names(obj.__doc__) | documented_names(owner.__doc__)
            have |= documented_names(vars(owner)["__init__"].__doc__)
            missing = [p for p in parameters(obj) if p not in have]
            if missing:
                yield qual, missing
    fields = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
    for name, member in vars(obj).items():
        if name.startswith("_") or name in fields:
            continue
        fn = member.__func__ if isinstance(member, classmethod | staticmethod) else member
        if inspect.isfunction(fn):
            doc = inspect.getdoc(getattr(obj, name))
            missing = [p for p in parameters(fn) if p not in documented_names(doc)]
            if missing:
                yield f"{qual}.{name}", missing


def test_the_public_api_is_found() -> None:
    """The walk sees the package's exports and the documented modules' members."""
    names = dict(public_members())
    assert names["yolo_robot.build_session"] is yolo_robot.build_session
    assert "yolo_robot.checks.number" in names and "yolo_robot.compat.Agent" in names
    assert len(names) > 100


def test_documented_names_reads_google_sections() -> None:
    doc = """Do it.

    Args:
        first: the first.
        second (int): the second,
            on two lines.
        **more: the rest.

    Returns:
        nothing: not a parameter.
    """
    assert documented_names(doc) == {"first", "second", "more"}


def test_every_public_parameter_is_documented() -> None:
    missing = {
        qual: params for name, obj in public_members() for qual, params in undocumented(name, obj)
    }
    assert missing == {}, "\n".join(f"{q}: {', '.join(p)}" for q, p in missing.items())
