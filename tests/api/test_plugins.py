"""Behaviour kinds from installed packages (entry points) are valid in every character file."""

from __future__ import annotations

import importlib.metadata
import math
import sys
import types
from collections.abc import Iterator, Sequence

import pytest

from yolo_robot import StartContext, load_character_text, plugins, register_movement


@pytest.fixture
def fake_plugin(
    monkeypatch: pytest.MonkeyPatch, behavior_registries: None
) -> Iterator[types.ModuleType]:
    module = types.ModuleType("yolo_test_plugin")

    def hexagon(ctx: StartContext) -> Sequence[tuple[float, float]]:
        return [(math.cos(k * math.pi / 3), math.sin(k * math.pi / 3)) for k in range(6)]

    def register() -> None:
        register_movement("hexagon", hexagon)

    def broken() -> None:
        raise RuntimeError("half-installed")

    module.register = register  # type: ignore[attr-defined]
    module.broken = broken  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "yolo_test_plugin", module)
    points = [
        importlib.metadata.EntryPoint("hexagon", "yolo_test_plugin:register", plugins.GROUP),
        importlib.metadata.EntryPoint("broken", "yolo_test_plugin:broken", plugins.GROUP),
    ]
    monkeypatch.setattr(
        plugins, "entry_points", lambda group: [p for p in points if group == p.group]
    )
    monkeypatch.setattr(plugins, "_STATE", plugins._PluginState())
    yield module


def test_a_plugin_kind_is_valid_in_files(
    fake_plugin: types.ModuleType, capsys: pytest.CaptureFixture[str]
) -> None:
    ch = load_character_text('name = "H"\n[general.idle]\nmove = { shape = "hexagon" }\n')
    assert ch.general.idle.parts[0].shape == "hexagon"  # type: ignore[attr-defined]
    results = plugins.load_plugins()
    assert results["hexagon"] == "ok"
    assert results["broken"].startswith("RuntimeError")
    assert "half-installed" in capsys.readouterr().err  # said once, then skipped
    load_character_text('name = "again"\n')
    assert "half-installed" not in capsys.readouterr().err
