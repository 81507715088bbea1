"""Behaviour kinds from installed packages, so character files can use them anywhere.

Registering a kind in a Python script makes it valid for that script. For a kind to be
valid in every program — ``yolo-robot simulate -c my.toml``, ``yolo-robot check``, the robot's
service — a package declares an entry point in the ``yolo_robot.behaviors`` group; the
first time a character is loaded, each such entry point is imported (and called, if it
is a function), which registers its kinds:

    # pyproject.toml of your package
    [project.entry-points."yolo_robot.behaviors"]
    triangle = "my_yolo_shapes:register"

A plugin that fails to load is reported once on stderr and skipped: one broken package
must not keep the robot from starting.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from importlib.metadata import entry_points

__all__ = ["GROUP", "load_plugins"]

#: The entry-point group plugins declare.
GROUP = "yolo_robot.behaviors"


@dataclass
class _PluginState:
    scanned: bool = False
    results: dict[str, str] = field(default_factory=dict)


_STATE = _PluginState()


def load_plugins(*, reload: bool = False) -> dict[str, str]:
    """Import the behaviour plugins once; return {entry point name: "ok" or the error}.

    Args:
        reload: scan the entry points again (a package installed since).
    """
    state = _STATE
    if state.scanned and not reload:
        return dict(state.results)
    state.scanned = True
    for ep in entry_points(group=GROUP):
        if state.results.get(ep.name) == "ok":
            continue  # registered already: registering twice is an error
        try:
            target = ep.load()
            if callable(target):
                target()
            state.results[ep.name] = "ok"
        except Exception as exc:  # noqa: BLE001 - a broken plugin must not stop the robot
            state.results[ep.name] = f"{type(exc).__name__}: {exc}"
            print(f"yolo-robot: behaviour plugin {ep.name!r} failed: {exc}", file=sys.stderr)
    return dict(state.results)
