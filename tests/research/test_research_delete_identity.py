"""Deleting a participant by what files hold, never by their names: two children each.

Every case here deleted the other child's files before deletion went by content (names
chosen by people overlap: ``day1`` and ``day1.p08``, ``s1`` and ``s1.v2``, ``s[0-9]``).
"""

from __future__ import annotations

import io
import json
import shutil
import sys
from pathlib import Path

import pytest

from tests.research.research_helpers import run_session
from yolo_robot.apps.cli import main
from yolo_robot.research.study import StudyInfo


def _log(folder: Path, participant: str, name: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    study = StudyInfo(participant, study_mode=True, consent_date="2026-12-01")
    return run_session(folder, "taps", seed=len(name), study=study, name=name)


def _tree(*folders: Path) -> set[Path]:
    return {p for f in folders for p in f.rglob("*") if p.is_file()}


def _delete(participant: str, logs: Path, *more: str) -> int:
    return main(["participants", "delete", participant, "--logs", str(logs), *more, "--yes"])


def test_a_longer_name_beside_a_log_is_another_childs(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    mine, theirs = _log(logs, "P07", "day1.jsonl"), _log(logs, "P08", "day1.p08.jsonl")
    for log in (mine, theirs):
        assert main(["export", str(log), "--to", "csv"]) == 0
    p08 = {theirs, logs / "day1.p08.csv", logs / "day1.p08.exports"}
    assert p08 <= _tree(logs)
    assert _delete("P07", logs) == 0
    assert _tree(logs) == p08


def test_also_videos_never_takes_a_name_that_only_starts_alike(tmp_path: Path) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    logs, videos = tmp_path / "logs", tmp_path / "videos"
    mine, theirs = _log(logs, "P07", "s1.jsonl"), _log(logs, "P08", "s1.v2.jsonl")
    for log in (mine, theirs):
        assert main(["export", str(log), "--to", "elan", "--out", str(videos)]) == 0
    assert _delete("P07", logs, "--also", str(videos)) == 0
    assert _tree(logs, videos) == {theirs, logs / "s1.v2.exports", videos / "s1.v2.eaf"}


def test_an_export_replaced_for_another_child_is_theirs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    logs, videos = tmp_path / "logs", tmp_path / "videos"
    videos.mkdir()
    video = videos / "clip.mp4"
    video.write_bytes(b"")
    mine, theirs = _log(logs / "P07", "P07", "a.jsonl"), _log(logs / "P08", "P08", "b.jsonl")
    assert main(["export", str(mine), "--to", "elan", "--video", str(video)]) == 0
    assert main(["export", str(theirs), "--to", "elan", "--video", str(video), "--force"]) == 0
    capsys.readouterr()
    eaf = videos / "clip.eaf"
    assert _delete("P07", logs, "--also", str(videos)) == 0
    assert eaf.exists() and theirs.exists() and not mine.exists()
    err = capsys.readouterr().err
    assert f"keeping {eaf}: recorded as P07's export, but it now holds P08's data" in err
    assert _delete("P08", logs) == 0  # found by P08's own record, checked against the file
    assert not eaf.exists() and video.exists()


def test_glob_characters_in_a_name_match_nothing_else(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    mine, theirs = _log(logs, "P07", "s[0-9].jsonl"), _log(logs, "P08", "s1.jsonl")
    for log in (mine, theirs):
        assert main(["export", str(log), "--to", "csv"]) == 0
    assert (logs / "s[0-9].csv").exists()
    assert _delete("P07", logs) == 0
    assert _tree(logs) == {theirs, logs / "s1.csv", logs / "s1.exports"}


def test_a_record_naming_another_childs_files_is_checked_against_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    logs, elsewhere = tmp_path / "logs", tmp_path / "elsewhere"
    mine, theirs = _log(logs / "P07", "P07", "a.jsonl"), _log(elsewhere, "P08", "b.jsonl")
    assert main(["export", str(theirs), "--to", "csv"]) == 0
    before = _tree(elsewhere)
    with mine.with_name("a.exports").open("a", encoding="utf-8") as f:
        for path in (theirs, elsewhere / "b.csv"):
            f.write(json.dumps({"kind": "csv", "path": str(path)}) + "\n")
    capsys.readouterr()
    assert _delete("P07", logs) == 0
    assert _tree(elsewhere) == before and not mine.exists()
    err = capsys.readouterr().err
    assert (
        f"keeping {theirs}: named in P07's export record, but its header says participant P08"
        in err
    )
    assert f"keeping {elsewhere / 'b.csv'}: recorded as P07's export, but it now holds P08's" in err


def test_look_alike_codes_are_different_children(tmp_path: Path) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    logs, bids = tmp_path / "logs", tmp_path / "bids"
    mine, theirs = _log(logs / "P07", "P07", "P07.jsonl"), _log(logs / "P070", "P070", "P070.jsonl")
    for to in ("csv", "elan", "boris"):
        for log in (mine, theirs):
            assert main(["export", str(log), "--to", to]) == 0
    assert main(["export", str(mine), str(theirs), "--to", "bids", "--out", str(bids)]) == 0
    assert (
        main(
            [
                "export",
                str(mine),
                str(theirs),
                "--to",
                "csv",
                "--combined",
                "--out",
                str(tmp_path / "both.csv"),
            ]
        )
        == 0
    )
    p070 = _tree(logs / "P070", bids / "sub-P070")
    assert len(p070) == 9  # log, record, csv, eaf, boris; events, sidecar, sessions.tsv, .json
    assert _delete("P07", logs, "--also", str(tmp_path)) == 0
    assert _tree(logs, bids / "sub-P070") == p070 and not (bids / "sub-P07").exists()
    rows = (bids / "participants.tsv").read_text(encoding="utf-8").splitlines()
    assert [r.split("\t")[0] for r in rows] == ["participant_id", "sub-P070"]
    assert (tmp_path / "both.csv").exists()  # holds P070's rows too: kept, named


def test_a_table_of_both_children_is_kept_one_of_only_this_child_goes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    logs = tmp_path / "logs"
    mine, theirs = _log(logs / "P07", "P07", "a.jsonl"), _log(logs / "P08", "P08", "b.jsonl")
    both, alone = tmp_path / "both.csv", tmp_path / "alone.csv"
    assert (
        main(["export", str(mine), str(theirs), "--to", "csv", "--combined", "--out", str(both)])
        == 0
    )
    assert main(["export", str(mine), "--to", "csv", "--combined", "--out", str(alone)]) == 0
    capsys.readouterr()
    assert _delete("P07", logs) == 0
    assert both.exists() and not alone.exists()
    assert (
        f"keeping {both}: holds P08's data too: regenerate it without P07"
        in capsys.readouterr().err
    )


def test_dry_run_lists_what_would_go_and_why_and_deletes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    logs, bids = tmp_path / "logs", tmp_path / "bids"
    mine, theirs = _log(logs / "P07", "P07", "a.jsonl"), _log(logs / "P08", "P08", "b.jsonl")
    assert main(["export", str(mine), "--to", "csv"]) == 0
    assert main(["export", str(mine), str(theirs), "--to", "bids", "--out", str(bids)]) == 0
    before = {p: p.read_bytes() for p in _tree(tmp_path)}
    from yolo_robot.research.participants import plan_deletion  # (checked fails before it)

    capsys.readouterr()
    assert main(["participants", "delete", "P07", "--logs", str(logs), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert {p: p.read_bytes() for p in _tree(tmp_path)} == before
    plan = plan_deletion(logs, "P07")
    listed = [line.split()[2] for line in out.splitlines() if line.startswith("  would ")]
    assert listed == [str(i.path) for i in (*plan.delete, *plan.rewrite)]
    assert set(plan.files) == {*_tree(logs / "P07"), *_tree(bids / "sub-P07")}
    assert f"would delete   {mine}  (session log: its header says participant_id P07)" in out
    assert f"would rewrite  {bids / 'participants.tsv'}" in out and "row sub-P07" in out
    assert "dry run: nothing deleted (7 file(s) would be, 1 rewritten)" in out


def test_end_of_input_at_the_question_deletes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    logs = tmp_path / "logs"
    mine = _log(logs, "P07", "a.jsonl")
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    assert main(["participants", "delete", "P07", "--logs", str(logs)]) == 1
    assert "yolo-robot: nothing deleted" in capsys.readouterr().err and mine.exists()


def test_logs_and_records_of_older_versions_still_delete(tmp_path: Path) -> None:
    """A schema-1 header (no seq, no session id: its exports name the session by the
    log's stem) and a record line without the fields this version adds."""
    logs = tmp_path / "logs"
    mine, theirs = _log(logs, "P07", "old.jsonl"), _log(logs, "P08", "old.v2.jsonl")
    for log in (mine, theirs):
        lines = log.read_text(encoding="utf-8").splitlines()
        head = json.loads(lines[0])
        for key in ("seq", "wall", "session_id", "started_at", "software"):
            head.pop(key, None)
        head["schema_version"] = 1
        log.write_text("\n".join([json.dumps(head), *lines[1:]]) + "\n", encoding="utf-8")
        assert main(["export", str(log), "--to", "csv", "--out", str(tmp_path / "csv")]) == 0
    assert _delete("P07", logs) == 0
    assert _tree(logs, tmp_path / "csv") == {
        theirs,
        logs / "old.v2.exports",
        tmp_path / "csv" / "old.v2.csv",
    }


def test_list_counts_each_child_and_says_what_it_could_not_read(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    logs = tmp_path / "logs"
    _log(logs, "P07", "a.jsonl"), _log(logs, "P070", "b.jsonl"), _log(logs, "P07", "c.jsonl")
    (logs / "notes.jsonl").write_text('{"note": "not a log"}\n', encoding="utf-8")
    capsys.readouterr()
    assert main(["participants", "list", "--logs", str(logs)]) == 0
    out, err = capsys.readouterr()
    assert out.split() == ["P07", "2", "session(s)", "P070", "1", "session(s)"]
    assert f"yolo-robot: warning: skipped {logs / 'notes.jsonl'}: line 1: type: missing" in err


def test_an_elan_file_of_a_version_that_named_only_the_session_still_goes(
    tmp_path: Path,
) -> None:
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    logs, videos = tmp_path / "logs", tmp_path / "videos"
    mine, theirs = _log(logs, "P07", "a.jsonl"), _log(logs, "P08", "b.jsonl")
    for log in (mine, theirs):
        assert main(["export", str(log), "--to", "elan", "--out", str(videos)]) == 0
        eaf = videos / f"{log.stem}.eaf"
        text = eaf.read_text(encoding="utf-8")
        start = text.index('<PROPERTY NAME="yolo:participant_id">')
        end = text.index("</PROPERTY>", start) + len("</PROPERTY>")
        eaf.write_text(text[:start] + text[end:], encoding="utf-8")  # as before 7a1bd53
    assert _delete("P07", logs, "--also", str(videos)) == 0
    assert not (videos / "a.eaf").exists() and (videos / "b.eaf").exists() and theirs.exists()


def test_deleting_in_a_copied_study_folder_never_reaches_the_original(tmp_path: Path) -> None:
    """A study folder copied (``cp -a``) for a trial deletion: its export records name the
    copy's own files, so the original stays whole."""
    original = tmp_path / "study"
    log = _log(original / "logs", "P07", "day1.jsonl")
    assert main(["export", str(log), "--to", "csv", "--out", str(original / "tables")]) == 0
    copy = tmp_path / "copy"
    shutil.copytree(original, copy)
    before = {p: p.read_bytes() for p in _tree(original)}
    assert _delete("P07", copy / "logs") == 0
    assert {p: p.read_bytes() for p in _tree(original)} == before
    assert _tree(copy) == set()  # the copy's csv went too: its record names the copy's own
