"""Fixtures for the shape tests: the real traces when the shared data is there."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from yolo_robot.shapes.datasets import Trace, read_original

REPO = Path(__file__).resolve().parents[2]


def dev_path() -> Path:
    shared = os.environ.get("YOLO_SHARED_DIR")
    base = Path(shared) if shared else REPO / ".." / "shared"
    return base / "data" / "yolo-traces" / "dev.txt"


@pytest.fixture(scope="session")
def dev_traces() -> list[Trace]:
    path = dev_path()
    if not path.exists():
        pytest.skip(f"real traces not found at {path} (set YOLO_SHARED_DIR to the shared folder)")
    return read_original(path)
