"""Agreement between two coders: a hand-computed Cohen's kappa from ELAN files and from
BORIS tabular exports, and a coder against the robot's own log."""

from __future__ import annotations

from pathlib import Path

import pytest

from yolo_robot.apps.cli import main
from yolo_robot.errors import ExportError

pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
pympi = pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")

from yolo_robot.research.agreement import agreement, read_annotations  # noqa: E402

# 1 s slices over 10 s (the "phase" tier spans them for both coders):
#   A touch: 0-4, 6-8  -> T T T T . . T T . .
#   B touch: 0-3, 5-8  -> T T T . . T T T . .
# agree on 8 of 10 slices: po = 0.8; each coder says "touch" on 6 of 10:
# pe = 0.6 * 0.6 + 0.4 * 0.4 = 0.52; kappa = (0.8 - 0.52) / (1 - 0.52) = 0.28 / 0.48 = 7/12
CODERS = {
    "a": [("child touch", 0, 4, "touch"), ("child touch", 6, 8, "touch")],
    "b": [("child touch", 0, 3, "touch"), ("child touch", 5, 8, "touch")],
}
KAPPA = 7 / 12


def _eaf(path: Path, rows: list[tuple[str, float, float, str]]) -> Path:
    eaf = pympi.Elan.Eaf()
    for tier in ("child touch", "phase", *{r[0] for r in rows} - {"child touch", "phase"}):
        eaf.add_tier(tier)
    for tier, start, end, code in rows:
        eaf.add_annotation(tier, int(start * 1000), int(end * 1000), code)
    eaf.add_annotation("phase", 0, 10_000, "climax")
    pympi.Elan.to_eaf(str(path), eaf)
    return path


def _boris(path: Path, rows: list[tuple[str, float, float, str]]) -> Path:
    lines = ["Observation id\tSubject\tBehavior\tModifiers\tBehavior type\tTime"]
    for _, start, end, code in rows:
        lines += [f"obs1\tchild\t{code}\t\tSTART\t{start}", f"obs1\tchild\t{code}\t\tSTOP\t{end}"]
    lines += ["obs1\tstory\tclimax\t\tSTART\t0", "obs1\tstory\tclimax\t\tSTOP\t10"]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_hand_computed_kappa_from_elan_files(tmp_path: Path) -> None:
    a = read_annotations(_eaf(tmp_path / "a.eaf", CODERS["a"]))
    b = read_annotations(_eaf(tmp_path / "b.eaf", CODERS["b"]))
    result = agreement(a, b, slice_seconds=1.0)
    touch = next(t for t in result.tiers if t.tier == "child touch")
    assert touch.slices == 10 and touch.percent == pytest.approx(0.8)
    assert touch.kappa == pytest.approx(KAPPA)
    assert touch.codes["touch"] == (pytest.approx(KAPPA), pytest.approx(0.8), 6, 6)
    phase = next(t for t in result.tiers if t.tier == "phase")
    assert phase.kappa is None and phase.percent == 1.0  # one code everywhere: undefined


def test_the_same_kappa_from_boris_tabular_exports(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _boris(tmp_path / "a.tsv", CODERS["a"])
    b = _boris(tmp_path / "b.tsv", CODERS["b"])
    result = agreement(read_annotations(a), read_annotations(b), slice_seconds=1.0)
    (child,) = [t for t in result.tiers if t.tier == "child"]
    assert child.kappa == pytest.approx(KAPPA) and child.percent == pytest.approx(0.8)
    assert main(["agreement", str(a), str(b), "--slice", "1", "--tier", "child"]) == 0
    out = capsys.readouterr().out
    assert "tier 'child': Cohen's kappa 0.583, agreement 80.0% over 10 slices" in out
    assert "touch: kappa 0.583, agreement 80.0% (6 slices by a.tsv, 6 by b.tsv)" in out


def test_a_coder_against_the_robots_log(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tests.research.research_helpers import run_session
    from yolo_robot.research.exports import export_logs

    log = run_session(tmp_path, "taps")
    (eaf,) = export_logs([log], "elan", out=tmp_path)  # a "coder" who coded exactly the log
    other = _eaf(tmp_path / "b.eaf", CODERS["b"])
    assert main(["agreement", str(eaf), str(other), "--log", str(log), "--slice", "0.1"]) == 0
    out = capsys.readouterr().out
    assert f"{eaf.name} vs log, slices of 0.1 s" in out
    mine = out.split(f"{eaf.name} vs log")[1].split("b.eaf vs log")[0]
    assert "tier 'child touch': Cohen's kappa 1.000, agreement 100.0%" in mine
    assert "tier 'shape': Cohen's kappa 1.000" in mine


def test_bad_input_says_what_is_wrong(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "x.tsv"
    bad.write_text("a\tb\n1\t2\n", encoding="utf-8")
    with pytest.raises(ExportError, match="not a BORIS tabular export"):
        read_annotations(bad)
    a = _eaf(tmp_path / "a.eaf", CODERS["a"])
    assert main(["agreement", str(a), str(bad)]) == 1
    assert "not a BORIS tabular export" in capsys.readouterr().err
    assert main(["agreement", str(a), str(a), "--tier", "gaze"]) == 1
    assert "tier(s) gaze not coded by both" in capsys.readouterr().err
    (tmp_path / "e.tsv").write_text("", encoding="utf-8")
    assert main(["agreement", str(a), str(tmp_path / "e.tsv")]) == 1
    assert "empty, not a BORIS tabular export" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # a usage error
        main(["agreement", str(a), str(a), "--slice", "0"])
    assert "must be a number from 0.001 to 60, got 0" in capsys.readouterr().err
    (tmp_path / "n.eaf").write_text("not xml", encoding="utf-8")
    assert main(["agreement", str(a), str(tmp_path / "n.eaf")]) == 1
    assert "not an ELAN file" in capsys.readouterr().err


def test_an_elan_export_with_sync_marks_scores_one_against_its_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from tests.research.research_helpers import run_session
    from yolo_robot.research.exports import export_logs
    from yolo_robot.research.model import load_session

    log = run_session(tmp_path, "taps")
    flashes = [iv.onset for iv in load_session(log).tier("sync") if iv.detail.get("flash") == 1]
    marks = (flashes[0] + 7.25, 7.25 + flashes[-1] * 1.004)  # 7.25 s in, a 0.4 % drift
    (eaf,) = export_logs([log], "elan", out=tmp_path, sync_marks=marks)
    other = _eaf(tmp_path / "b.eaf", CODERS["b"])
    assert main(["agreement", str(eaf), str(other), "--log", str(log), "--slice", "0.1"]) == 0
    mine = capsys.readouterr().out.split(f"{eaf.name} vs log")[1].split("b.eaf vs log")[0]
    assert "tier 'child touch': Cohen's kappa 1.000, agreement 100.0%" in mine
    assert "tier 'shape': Cohen's kappa 1.000, agreement 100.0%" in mine
    assert "tier 'robot behaviour': Cohen's kappa 1.000, agreement 100.0%" in mine


def test_a_tier_only_one_coder_has_is_said_not_dropped(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a = _eaf(tmp_path / "a.eaf", [*CODERS["a"], ("gaze", 1, 2, "robot")])
    b = _eaf(tmp_path / "b.eaf", CODERS["b"])
    result = agreement(read_annotations(a), read_annotations(b), slice_seconds=1.0)
    assert [t.tier for t in result.tiers] == ["child touch", "phase"]
    assert result.one_coder == {"gaze": "A"}
    assert main(["agreement", str(a), str(b), "--slice", "1"]) == 0
    assert "tier 'gaze': coded by a.eaf only, not compared" in capsys.readouterr().out
