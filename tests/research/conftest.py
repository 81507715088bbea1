"""Fixtures of the research tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.research.research_helpers import CONSENT, run_session
from yolo_robot.research.study import StudyInfo


@pytest.fixture(scope="session")
def shipped_logs(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    """One log per shipped scenario, two conditions, so cross-session figures have data."""
    folder = tmp_path_factory.mktemp("logs")
    out = []
    for i, sc in enumerate(("football", "taps", "alone")):
        cond = "mirror" if i % 2 == 0 else "contrast"
        study = StudyInfo(
            participant_id=f"P0{i + 1}", condition=cond, study_mode=True, consent_date=CONSENT
        )
        out.append(run_session(folder, sc, seed=10 + i, study=study))
    return out
