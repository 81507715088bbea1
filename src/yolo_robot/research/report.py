"""Placeholder, replaced by the report in the next commit."""

from __future__ import annotations

from pathlib import Path

__all__ = ["write_report"]


def write_report(logs: list[Path], out: Path) -> Path:
    raise NotImplementedError
