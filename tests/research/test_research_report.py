"""The report of the shipped scenarios: its figures equal counts made straight from the logs."""

from __future__ import annotations

import json
import re
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.research.report import write_report


def _independent(records: list[dict[str, Any]]) -> dict[str, Any]:
    """The figures, computed from raw events without the research package's model."""
    by_seq = {r["seq"]: r for r in records}
    touches = [r for r in records if r["type"] == "touch_end"]
    phase = "none"
    responses: Counter[tuple[str, str]] = Counter()
    latencies = []
    for r in records:
        if r["type"] == "phase":
            phase = r["phase"]
        if r["type"] == "behavior_start" and r["role"] in ("social", "creativity"):
            key = r["role"] + ("/" + r["technique"] if "technique" in r else "")
            responses[(r.get("phase", phase), key)] += 1
            latencies.append(r["t"] - by_seq[r["cause"]]["t"])
    attention = sum(
        1 for r in records if r["type"] == "behavior_start" and r["role"] == "attention"
    )
    return {
        "touches": len(touches),
        "manipulation_seconds": round(sum(r["duration"] for r in touches), 3),
        "responses": dict(responses),
        "latency_mean": round(statistics.fmean(latencies), 3) if latencies else None,
        "attention_calls": attention,
    }


@pytest.fixture(scope="module")
def report(shipped_logs: list[Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_report(shipped_logs, tmp_path_factory.mktemp("report"))


def test_figures_match_counts_from_the_logs(shipped_logs: list[Path], report: Path) -> None:
    figures = json.loads((report.parent / "figures.json").read_text())
    assert len(figures["sessions"]) == len(shipped_logs) == 3
    for log, got in zip(shipped_logs, figures["sessions"], strict=True):
        want = _independent(list(read_log(log)))
        assert got["touches"] == want["touches"]
        assert got["manipulation_seconds"] == pytest.approx(want["manipulation_seconds"])
        flat = {(p, k): v for p, row in got["responses"].items() for k, v in row.items()}
        assert flat == want["responses"]
        assert got["latency_mean"] == want["latency_mean"]
        assert got["attention_calls"] == want["attention_calls"]
        # the file keeps its key's spelling (analysis scripts read it), whatever Python's is
        starts = [r for r in read_log(log) if r["type"] == "behavior_start"]
        roles = Counter(r["role"] for r in starts if r["role"] != "sync")  # not the robot's
        assert got["behaviours_by_role"] == dict(roles)
    # the football session has touches and responses; alone has attention calls
    assert figures["sessions"][0]["responses_total"] > 0
    assert figures["sessions"][2]["attention_calls"] > 0


def test_figures_by_condition(shipped_logs: list[Path], report: Path) -> None:
    figures = json.loads((report.parent / "figures.json").read_text())
    conds = {c["condition"]: c for c in figures["conditions"]}
    assert set(conds) == {"mirror", "contrast"}
    for name, c in conds.items():
        mine = [s for s in figures["sessions"] if s["condition"] == name]
        assert c["sessions"] == len(mine)
        assert c["touches"] == sum(s["touches"] for s in mine)
        assert c["attention_calls"] == sum(s["attention_calls"] for s in mine)
        assert c["responses_total"] == sum(s["responses_total"] for s in mine)


def test_report_is_offline_html_with_images(report: Path) -> None:
    text = report.read_text()
    assert text.startswith("<!DOCTYPE html>")
    urls = re.findall(r"(?:src|href)=['\"]([^'\"]+)['\"]", text)
    assert urls and all(u.startswith("data:image/png;base64,") for u in urls)
    assert "<script" not in text and "http://" not in text and "https://" not in text
    assert text.count("alt='timeline'") == 3
    assert "By condition" in text


def test_report_command(shipped_logs: list[Path], tmp_path: Path) -> None:
    assert main(["report", str(shipped_logs[1]), "--out", str(tmp_path / "r")]) == 0
    assert (tmp_path / "r" / "report.html").exists()


def test_report_of_a_truncated_log(shipped_logs: list[Path], tmp_path: Path) -> None:
    data = shipped_logs[0].read_bytes()
    cut = tmp_path / "cut.jsonl"
    cut.write_bytes(data[: len(data) // 2 + 7])
    page = write_report([cut], tmp_path / "r")
    assert "truncated" in page.read_text()
