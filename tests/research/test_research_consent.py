"""Consent, assent, age and the study's metadata: from a study file or the command line,
into the header; study mode refuses to start without consent; names are refused."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.research.research_helpers import CONSENT
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.study import (
    StudyError,
    StudyFileError,
    StudyInfo,
    load_study_file,
    parse_age,
)

GOOD = """
[study]
name = "Consent test"
authors = ["A. Researcher", "B. Researcher"]
participant_pattern = "K[0-9]{3}"
experimenter = "E3"

[participants.K001]
consent_date = 2026-04-30
assent = "not-asked"
age = "4-5"
"""


@pytest.mark.parametrize("name", ["Emma", "Emma7", "emma7", "p07", "PETRA07", "P07x"])
def test_the_default_pattern_refuses_what_may_be_a_name(name: str) -> None:
    with pytest.raises(StudyError, match="may be a name"):
        StudyInfo(name)


@pytest.mark.parametrize("code", ["P07", "KG12", "ABC1234"])
def test_the_default_pattern_takes_capitals_then_digits(code: str) -> None:
    assert StudyInfo(code).participant_id == code


def test_study_mode_refuses_to_start_without_consent_or_with_a_no(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(StudyError, match="needs the guardian's consent recorded for P07"):
        StudyInfo("P07", study_mode=True)
    with pytest.raises(StudyError, match="did not assent"):
        StudyInfo("P07", study_mode=True, consent_date=CONSENT, assent="no")
    base = ["simulate", "-q", "--scenario", "taps", "--seed", "1", "--log-dir", str(tmp_path)]
    assert main([*base, "--participant", "P07", "--study-mode"]) == 1
    assert "--consent-date YYYY-MM-DD" in capsys.readouterr().err
    assert not list(tmp_path.rglob("*.jsonl"))  # nothing started, nothing written
    for bad, why in (
        (["--consent-date", "2026-02-30"], "use a date YYYY-MM-DD"),
        (["--consent-date", "2999-01-01"], "is in the future"),
        (["--consent-date", CONSENT, "--assent", "maybe"], "use one of yes, no, not-asked"),
        (["--consent-date", CONSENT, "--age", "seven"], "whole years (7) or a band"),
        (["--consent-date", CONSENT, "--age", "8-6"], "whole years (7) or a band"),
    ):
        assert main([*base, "--participant", "P07", "--study-mode", *bad]) == 1
        assert why in capsys.readouterr().err
    assert not list(tmp_path.rglob("*.jsonl"))


def test_the_header_records_consent_assent_age_and_the_study(tmp_path: Path) -> None:
    study = tmp_path / "study.toml"
    study.write_text(GOOD, encoding="utf-8")
    base = ["simulate", "-q", "--scenario", "taps", "--seed", "1", "--log-dir", str(tmp_path)]
    assert main([*base, "--study", str(study), "--participant", "K001", "--study-mode"]) == 0
    (log,) = (tmp_path / "K001").glob("*.jsonl")
    head = next(read_log(log))
    assert head["guardian_consent"] == "yes" and head["consent_date"] == "2026-04-30"
    assert (head["assent"], head["age_years"], head["age_band"]) == ("not-asked", None, "4-5")
    assert head["experimenter"] == "E3"  # from the file
    assert head["study"] == {
        "name": "Consent test",
        "authors": ["A. Researcher", "B. Researcher"],
        "license": None,
        "ethics_approval": None,
        "funding": None,
        "participant_pattern": "K[0-9]{3}",
    }
    # the command line wins over the file; the study's pattern applies (P07 is refused)
    assert main([*base, "--study", str(study), "--participant", "K001", "--age", "6"]) == 0
    newest = max((tmp_path / "K001").glob("*.jsonl"), key=lambda p: p.stat().st_mtime_ns)
    assert (next(read_log(newest))["age_years"], next(read_log(newest))["age_band"]) == (6, None)
    assert main([*base, "--study", str(study), "--participant", "P07"]) == 1


def test_a_bad_study_file_lists_every_problem_and_nothing_is_used(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(
        """
[study]
authors = []
colour = "red"
[participants.Emma]
consent_date = 2026-01-01
[participants.P07]
consent_date = "yesterday"
assent = "maybe"
age = -3
""",
        encoding="utf-8",
    )
    with pytest.raises(StudyFileError) as err:
        load_study_file(bad, "P07")
    text = str(err.value)
    for part in (
        "study.authors:",
        "study.colour: unknown key",
        "participants.Emma: participant id 'Emma' does not match",
        "participants.P07: consent date 'yesterday'",
    ):
        assert part in text, text
    assert main(["simulate", "-q", "--study", str(bad), "--participant", "P07"]) == 1


def test_ages() -> None:
    assert parse_age(7) == (7, None) and parse_age("12") == (12, None)
    assert parse_age("6-8") == (None, "6-8")
    for bad in ("6-6", "-3", "7.5", "", "200", True):
        with pytest.raises(StudyError):
            parse_age(bad)  # type: ignore[arg-type]


def test_every_wrong_field_of_a_participant_is_said_at_once(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(
        '[participants.P07]\nconsent_date = "yesterday"\nassent = "sure"\nage = -3\n',
        encoding="utf-8",
    )
    with pytest.raises(StudyFileError) as err:
        load_study_file(bad, "P07")
    text = str(err.value)
    assert "participants.P07: consent date 'yesterday': use a date YYYY-MM-DD" in text
    assert "participants.P07: assent 'sure': use one of yes, no, not-asked" in text
    assert "participants.P07: age '-3': give whole years (7) or a band" in text
