"""Helpers for the compatibility tests: where the examples are, and a finished run."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "original"
#: A simulated child who touches the robot in every phase of a 15-minute story.
LONG_STORY = str(Path(__file__).resolve().parent / "data" / "long_story.toml")


@dataclass
class Ran:
    agent: Any
    records: list[dict[str, Any]]

    def of(self, type_: str, **match: Any) -> list[dict[str, Any]]:
        return [
            r
            for r in self.records
            if r["type"] == type_ and all(r.get(k) == v for k, v in match.items())
        ]

    @property
    def story_start(self) -> float:
        return float(self.of("phase", phase="rising_action")[0]["t"])
