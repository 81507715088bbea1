"""The documentation: it builds from the docstrings without a warning, and every example
on the tutorial and guide pages runs as written."""

from __future__ import annotations

import contextlib
import html
import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from yolo_robot import load_character, load_character_text, same_character
from yolo_robot.apps.cli import main as cli

REPO = Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.S | re.M)


def blocks(page: str, lang: str) -> list[str]:
    text = (DOCS / page).read_text(encoding="utf-8")
    return [body for kind, body in FENCE.findall(text) if kind == lang]


@contextlib.contextmanager
def inside(folder: Path) -> Iterator[None]:
    old = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(old)


def test_docs_build_strict(tmp_path: Path) -> None:
    pytest.importorskip("mkdocs", reason="pip install 'yolo-robot[docs]'")
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(tmp_path / "site")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    api = (tmp_path / "site" / "api" / "index.html").read_text(encoding="utf-8")
    for name in ("yolo_robot.Character", "yolo_robot.register_movement", "yolo_robot.compat.Agent"):
        assert f'id="{name}"' in api, name
    # the docstrings speak the renderer's Markdown: no Sphinx role or literal-block marker
    # reaches a reader as raw text
    words = html.unescape(re.sub(r"<[^>]+>", "", api))
    roles = re.findall(r":(?:class|func|meth|attr|mod|data|exc|obj):`?\w", words)
    assert roles == [], roles[:5]
    assert re.findall(r"\S::\s", words) == []
    # the parameter sections are Google style, rendered as tables, never shown as raw text
    assert "Args:" not in words and words.count("Parameters:") > 100


def test_tutorial_file_is_the_sum_of_its_parts_and_checks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tomls = blocks("tutorial.md", "toml")
    (complete,) = [b for b in tomls if b.startswith("# file: pirate.toml")]
    parts = "\n".join(b for b in tomls if not b.startswith("# file:"))
    assert same_character(load_character_text(parts), load_character_text(complete))
    (tmp_path / "pirate.toml").write_text(complete, encoding="utf-8")
    with inside(tmp_path):
        assert cli(["check", "pirate.toml"]) == 0
        assert cli(["simulate", "-c", "pirate.toml", "-s", "football", "--seed", "1", "-q"]) == 0
    assert "valid" in capsys.readouterr().out


def test_tutorial_python_runs_and_equals_the_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """pirate.py is written as the page says; each later block runs on its own, as a
    second script beside it would (so each must import what it uses)."""
    (complete,) = [b for b in blocks("tutorial.md", "toml") if b.startswith("# file:")]
    (tmp_path / "pirate.toml").write_text(complete, encoding="utf-8")
    script, *others = blocks("tutorial.md", "python")
    assert script.startswith("# file: pirate.py")
    (tmp_path / "pirate.py").write_text(script, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "pirate", raising=False)
    namespace: dict[str, Any] = {"__name__": "tutorial"}
    with inside(tmp_path):
        exec(compile(script, "pirate.py", "exec"), namespace)
        for code in others:
            exec(compile(code, "tutorial.md", "exec"), {"__name__": "tutorial"})
        assert same_character(namespace["pirate"], load_character("pirate.toml"))
    ran = namespace["simulate"](namespace["pirate"], "football", seed=1)
    echoes = [
        r
        for r in ran.session.log.records
        if r["type"] == "behavior_start" and any(p.get("move") == "echo" for p in r["parts"])
    ]
    assert echoes, "the pirate answers with echo in the football story"


def test_the_shell_lines_of_the_tutorial_name_real_commands() -> None:
    for block in blocks("tutorial.md", "sh"):
        for line in block.splitlines():
            words = line.split("#")[0].split()
            if words and words[0].endswith("yolo-robot"):
                with pytest.raises(SystemExit) as done:
                    cli([words[1], "--help"])
                assert done.value.code == 0


def test_guide_examples_run(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], behavior_registries: None
) -> None:
    monkeypatch.setenv("YOLO_ROBOT_BODY", "sim")
    monkeypatch.setenv("YOLO_ROBOT_CLOCK", "virtual")
    monkeypatch.setenv("YOLO_ROBOT_SEED", "1")
    monkeypatch.setenv("YOLO_ROBOT_QUIET", "1")
    for page in ("hooks.md", "extending.md", "original-scripts.md"):
        for code in blocks(page, "python"):
            exec(compile(code, page, "exec"), {"__name__": "docs"})
    out = capsys.readouterr().out
    assert "rising_action" in out and "session ended (story_end)" in out
