"""Exports and shared copies: never outside ``--out``, never world-readable."""

from __future__ import annotations

import grp
import json
import os
import stat
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.research.research_helpers import run_session
from yolo_robot.apps.cli import main
from yolo_robot.errors import ExportError
from yolo_robot.log import LOG_GROUP_ENV
from yolo_robot.research.exports import export_logs
from yolo_robot.research.share import share_study


@pytest.fixture
def umask022() -> Iterator[None]:
    old = os.umask(0o022)
    yield
    os.umask(old)


def _other_group() -> grp.struct_group:
    """A group that is not the user's own, so that setting it is seen."""
    for g in grp.getgrall():
        if g.gr_gid != os.getgid():
            return g
    pytest.skip("no second group on this computer")


def _modes(folder: Path) -> dict[str, set[int]]:
    files = {stat.S_IMODE(p.stat().st_mode) for p in folder.rglob("*") if p.is_file()}
    dirs = {stat.S_IMODE(p.stat().st_mode) for p in [folder, *folder.rglob("*")] if p.is_dir()}
    return {"files": files, "dirs": dirs}


def _with_participant(log: Path, who: str, out: Path) -> Path:
    lines = log.read_text(encoding="utf-8").splitlines()
    head = json.loads(lines[0])
    head["participant_id"] = who
    out.write_text("\n".join([json.dumps(head), *lines[1:]]) + "\n", encoding="utf-8")
    return out


def test_share_refuses_a_participant_id_that_leaves_the_folder(tmp_path: Path) -> None:
    good = run_session(tmp_path / "logs", "taps", seed=4)
    bad = _with_participant(good, "../../etc", tmp_path / "logs" / "bad.jsonl")
    out = tmp_path / "out" / "x" / "share"
    before = sorted(tmp_path.rglob("*"))
    with pytest.raises(ExportError, match=r"bad\.jsonl: participant id '\.\./\.\./etc'"):
        share_study([good, bad], out)
    assert sorted(tmp_path.rglob("*")) == before  # nothing written anywhere
    assert main(["share", str(good), str(bad), "--out", str(out)]) == 1
    assert sorted(tmp_path.rglob("*")) == before


def test_a_failed_share_leaves_no_half_copy(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from yolo_robot.research import exports

    log = run_session(tmp_path / "logs", "taps", seed=4)

    def broken(*args: object, **kwargs: object) -> list[Path]:
        raise ExportError("the disk is full")

    monkeypatch.setattr(exports, "write_bids_dataset", broken)
    with pytest.raises(ExportError, match="the disk is full"):
        share_study([log], tmp_path / "share")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["logs"]


def test_exports_and_the_shared_copy_are_private(tmp_path: Path, umask022: None) -> None:
    log = run_session(tmp_path / "logs" / "P07", "taps", seed=4)
    assert stat.S_IMODE(log.parent.stat().st_mode) == 0o700
    assert stat.S_IMODE(log.parent.parent.stat().st_mode) == 0o700
    for to in ("csv", "boris", "elan"):
        export_logs([log], to, out=tmp_path / "exports" / to)
    export_logs([log], "bids", out=tmp_path / "exports" / "bids")
    assert main(["report", str(log), "--out", str(tmp_path / "exports" / "report")]) == 0
    assert main(["share", str(log), "--out", str(tmp_path / "exports" / "share")]) == 0
    exported = _modes(tmp_path / "exports")
    assert exported == {"files": {0o600}, "dirs": {0o700}}
    names = {p.name for p in (tmp_path / "exports").rglob("*")}
    assert {"participants.tsv", "report.html", "figures.json", "SHARING.md"} <= names
    # the manifest beside the log (where the child's data went) too
    assert _modes(tmp_path / "logs") == {"files": {0o600}, "dirs": {0o700}}


def test_with_the_log_group_folders_are_setgid_and_the_groups(
    tmp_path: Path, umask022: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    group = _other_group()
    monkeypatch.setenv(LOG_GROUP_ENV, group.gr_name)
    os.umask(0o027)  # UMask=0027 of a service: the folder was 0750 with the owner's group
    log = run_session(tmp_path / "D" / "P08", "taps", seed=4)
    folder = tmp_path / "D" / "P08"
    assert (stat.S_IMODE(folder.stat().st_mode), folder.stat().st_gid) == (0o2750, group.gr_gid)
    assert (stat.S_IMODE(log.stat().st_mode), log.stat().st_gid) == (0o640, group.gr_gid)
    export_logs([log], "bids", out=tmp_path / "bids")
    assert _modes(tmp_path / "bids") == {"files": {0o640}, "dirs": {0o2750}}
    assert {p.stat().st_gid for p in (tmp_path / "bids").rglob("*")} == {group.gr_gid}


def test_the_shared_copy_drops_the_commit_and_kernel_release_and_sharing_md_nests(
    tmp_path: Path,
) -> None:
    markdown = pytest.importorskip("markdown", reason="pip install 'yolo-robot[docs]'")

    from yolo_robot.log import read_log

    log = run_session(tmp_path / "logs", "taps", seed=4)
    lines = log.read_text(encoding="utf-8").splitlines()
    head = json.loads(lines[0])
    head["git"] = {"commit": "f7796226181a2abf1d5c405cbfc307449f39c280", "modified": False}
    head["os"] = {"system": "Linux", "release": "6.6.31+rpt-rpi-v8", "platform": "Linux-6.6.31"}
    log.write_text("\n".join([json.dumps(head), *lines[1:]]) + "\n", encoding="utf-8")
    result = share_study([log], tmp_path / "share")
    shared = next(read_log(result.logs[0]))
    assert "git" not in shared and shared["os"] == {"system": "Linux"}
    text = (tmp_path / "share" / "SHARING.md").read_text(encoding="utf-8")
    assert "f77962" not in text and "6.6.31" not in text
    page = markdown.markdown(text)
    fields = page.split("Header fields dropped:</strong>")[1].split("</ul>")[0]
    assert fields.lstrip().startswith("<ul>")  # a sub-list, not the items flattened
    assert "<li><code>git</code>: the commit" in fields and "<code>release</code>" in fields


def test_a_participant_without_every_session_leaves_a_documented_warning(
    tmp_path: Path,
) -> None:
    """MISSING_SESSION: P02 came once, P01 twice (docs/study.md lists it, with why)."""
    from tests.research.research_helpers import consented
    from tests.research.test_research_audit import bids_validator

    logs = [
        run_session(tmp_path / "logs", "taps", seed=s, study=consented(p))
        for s, p in ((1, "P01"), (2, "P01"), (3, "P02"))
    ]
    export_logs(logs, "bids", out=tmp_path / "bids")
    issues = bids_validator(tmp_path / "bids")["issues"]
    assert issues["errors"] == []
    keys = {w["key"] for w in issues["warnings"]}
    assert "MISSING_SESSION" in keys
    documented = Path(__file__).parents[2].joinpath("docs", "study.md").read_text()
    assert all(f"`{k}`" in documented for k in keys), keys


def test_a_bids_export_refuses_a_participant_id_naming_the_log(tmp_path: Path) -> None:
    good = run_session(tmp_path / "logs", "taps", seed=4)
    bad = _with_participant(good, "../../etc", tmp_path / "logs" / "bad.jsonl")
    before = sorted(tmp_path.rglob("*"))
    with pytest.raises(ExportError, match=r"bad\.jsonl: participant id '\.\./\.\./etc'"):
        export_logs([good, bad], "bids", out=tmp_path / "out" / "bids")
    assert sorted(tmp_path.rglob("*")) == before


def test_a_session_without_a_participant_is_shared_as_anonymous(tmp_path: Path) -> None:
    """``share`` calls it anonymous (its check said so, and its BIDS step now agrees);
    a BIDS export of the original says what is missing instead of naming ``''``."""
    log = _with_participant(
        run_session(tmp_path / "logs", "taps", seed=4), "", tmp_path / "logs" / "anon.jsonl"
    )
    out = tmp_path / "share"
    share_study([log], out)
    copy = out / "logs" / "anonymous" / "anonymous_s01.jsonl"
    assert json.loads(copy.read_text().splitlines()[0])["participant_id"] == "anonymous"
    assert (out / "bids" / "sub-anonymous" / "ses-01").is_dir()
    with pytest.raises(ExportError, match=r"the session has no participant id.*--participant"):
        export_logs([log], "bids", out=tmp_path / "bids")
