"""The topic schema (``yolo/v1/...``) and the names that may appear in it.

Every topic a robot uses starts with ``yolo/v1/<robot>/``; the broker's ACL lets a robot
write only there (docs/classroom.md has the table). Names are checked here once so that a
name can never carry an MQTT wildcard or a path into a topic or a file name.
"""

from __future__ import annotations

import re

from yolo_robot.errors import HubError, HubNotConnected

__all__ = [
    "ALL_CMD",
    "PREFIX",
    "RESERVED_NAMES",
    "HubError",
    "HubNotConnected",
    "check_name",
    "group_cmd",
    "panel_connection",
    "robot_topic",
]

PREFIX = "yolo/v1"
#: Commands every robot takes (stop-all).
ALL_CMD = f"{PREFIX}/all/cmd"
#: Names used by the schema itself, never a robot's.
RESERVED_NAMES = frozenset({"all", "group", "panels", "hub", "admin"})
_NAME = re.compile(r"[a-z0-9][a-z0-9_-]{0,31}")  # fullmatch: "$" would let a final "\n" in


def check_name(name: str, what: str = "robot name") -> str:
    """``name`` if it is a valid robot/group name, else a `HubError` saying why."""
    if not _NAME.fullmatch(name):
        raise HubError(
            f"{what} {name!r}: use 1-32 lower-case letters, digits, '-' or '_', "
            "starting with a letter or digit"
        )
    if name in RESERVED_NAMES:
        raise HubError(f"{what} {name!r} is reserved by the topic schema; choose another")
    return name


def robot_topic(robot: str, leaf: str) -> str:
    """``yolo/v1/<robot>/<leaf>`` (leaf: connection, info, state, log, log/ack, cmd...)."""
    return f"{PREFIX}/{robot}/{leaf}"


def group_cmd(group: str) -> str:
    return f"{PREFIX}/group/{group}/cmd"


def panel_connection(panel: str) -> str:
    """A panel's own presence (retained, last will ``lost``): robots drop its lock."""
    return f"{PREFIX}/panels/{panel}/connection"
