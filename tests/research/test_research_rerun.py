"""The session header holds the exact set-up; ``replay --rerun`` repeats a simulated
session from it alone and finds the same events."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.research.research_helpers import CONSENT_ARGS
from yolo_robot.apps.cli import main
from yolo_robot.log import read_log
from yolo_robot.provenance import text_sha256
from yolo_robot.research.rerun import RerunError, rerun_log


def _simulate(tmp_path: Path, name: str, *extra: str) -> Path:
    log = tmp_path / name
    argv = ["simulate", "-q", "-c", "exuberant", "--seed", "5", "--scenario", "taps"]
    argv += ["--log", str(log), *extra]
    assert main(argv) == 0
    return log


def _header(log: Path) -> dict:
    return next(iter(read_log(log)))


def test_header_keeps_character_scenario_model_and_command(tmp_path: Path) -> None:
    log = _simulate(tmp_path, "a.jsonl", "--participant", "P01", "--condition", "mirror")
    h = _header(log)
    assert h["character_sha256"] == text_sha256(h["character_toml"])
    assert h["character_toml"].startswith('name = "Exuberant"')
    assert h["scenario"] == "taps" and h["scenario_source"] == "taps.toml"
    assert h["scenario_sha256"] == text_sha256(h["scenario_toml"])
    model = h["shapes_model"]
    assert model["name"] == "gesture"  # the simulator's own model (docs/shapes.md)
    assert len(model["sha256"]) == 64 and model["format"].startswith("yolo-shapes-forest/")
    assert h["versions"]["yolo_robot"] and h["software"].startswith("yolo-robot ")
    assert h["command"][:2] == ["yolo-robot", "simulate"] and "--seed" in h["command"]
    assert h["options"]["seed"] == 5 and h["options"]["scenario"] == "taps"
    assert h["max_seconds"] > 0 and h["rate"] == 50.0


def test_same_file_name_different_contents_gives_different_headers(tmp_path: Path) -> None:
    from yolo_robot.characters import find_character
    from yolo_robot.characters.serialize import character_to_toml

    text = character_to_toml(find_character("exuberant"))
    one, two = tmp_path / "one", tmp_path / "two"
    one.mkdir(), two.mkdir()
    (one / "kid.toml").write_text(text, encoding="utf-8")
    rising = "[creativity.rising_action]\nminutes = "
    changed = text.replace(rising, rising + "1 #")
    (two / "kid.toml").write_text(changed, encoding="utf-8")
    h1 = _header(_simulate(tmp_path, "1.jsonl", "-c", str(one / "kid.toml")))
    h2 = _header(_simulate(tmp_path, "2.jsonl", "-c", str(two / "kid.toml")))
    assert h1["character_source"] == h2["character_source"] == "kid.toml"
    assert h1["character_sha256"] != h2["character_sha256"]
    assert "minutes = 1.0" in h2["character_toml"].split("[creativity.rising_action]")[1][:30]


def test_rerun_reproduces_a_simulated_session_from_its_log(tmp_path: Path) -> None:
    log = _simulate(tmp_path, "s.jsonl", "--participant", "P02", "--study-mode", *CONSENT_ARGS)
    logged = list(read_log(log))
    result = rerun_log(log)
    assert result.same, result.differences
    assert result.compared == len(logged) > 50
    kinds = {r["type"] for r in result.records}
    assert {"sync", "shape", "path", "behavior_start", "session_end"} <= kinds


def test_rerun_cli_says_same_and_exit_zero(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = _simulate(tmp_path, "s.jsonl")
    capsys.readouterr()
    assert main(["replay", str(log), "--rerun"]) == 0
    out = capsys.readouterr().out
    assert "same" in out and "scenario taps, seed 5" in out


def test_rerun_finds_a_changed_event(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    log = _simulate(tmp_path, "s.jsonl")
    records = list(read_log(log))
    i = next(n for n, r in enumerate(records) if r["type"] == "touch_end")
    records[i]["duration"] += 0.5
    bad = tmp_path / "edited.jsonl"
    bad.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    capsys.readouterr()
    assert main(["replay", str(bad), "--rerun"]) == 1
    out = capsys.readouterr().out
    assert f"event {i} (touch_end" in out and "duration" in out


def test_rerun_refuses_an_edited_character(tmp_path: Path) -> None:
    log = _simulate(tmp_path, "s.jsonl")
    records = list(read_log(log))
    records[0]["character_toml"] = records[0]["character_toml"].replace("30.0", "31.0")
    bad = tmp_path / "edited.jsonl"
    bad.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    with pytest.raises(RerunError, match="character_sha256"):
        rerun_log(bad)


def test_a_log_without_its_scenario_re_runs_from_its_logged_inputs(tmp_path: Path) -> None:
    log = _simulate(tmp_path, "s.jsonl")
    records = list(read_log(log))
    del records[0]["scenario_toml"]  # a person played, as in the web panel
    live = tmp_path / "live.jsonl"
    live.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    result = rerun_log(live)
    assert result.differences == [] and result.compared == len(records)
    assert any(n.startswith("the child replayed from the log") for n in result.notes)
    del records[0]["seed"]
    live.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    with pytest.raises(RerunError, match="lacks seed"):
        rerun_log(live)


def _stopped(tmp_path: Path, stop: str) -> Path:
    """The taps session stopped from outside at about 15 s: by SIGTERM while waiting for
    a tick (``sigterm``), or by the panel's stop during a tick (``stop``)."""
    import os
    import signal

    from yolo_robot.clock import VirtualClock
    from yolo_robot.log import SessionLog
    from yolo_robot.research.rerun import session_from_header

    full = _simulate(tmp_path, "full.jsonl")
    session = session_from_header(_header(full))
    session.log = SessionLog(tmp_path / f"{stop}.jsonl")
    session.handle_signals = True  # as the command line runs it
    if stop == "sigterm":

        class Killed(VirtualClock):
            def wait_until(self, t: float) -> float:
                if t >= 15.0:
                    os.kill(os.getpid(), signal.SIGTERM)
                return super().wait_until(t)

        session.clock = Killed()
    else:
        session.log.listeners.append(
            lambda r: session.request_stop("stop") if r["t"] >= 15.0 else None
        )
    session.run()
    assert session.log.path is not None
    return session.log.path


@pytest.mark.parametrize("stop", ["sigterm", "stop"])
def test_a_session_stopped_early_re_runs_to_the_same_stop(tmp_path: Path, stop: str) -> None:
    log = _stopped(tmp_path, stop)
    logged = list(read_log(log))
    end = logged[-1]
    assert (end["type"], end["reason"]) == ("session_end", stop)
    assert 14.9 <= end["t"] <= 16.0 and 10 < len(logged) < len(
        list(read_log(log.with_name("full.jsonl")))
    )
    result = rerun_log(log)
    assert result.differences == [] and result.compared == len(logged) == len(result.records)
    assert result.records[-1]["t"] == end["t"] and result.records[-1]["reason"] == stop
    assert f"stopped early ({stop}): the re-run stops at the same tick" in result.notes


def test_a_realtime_simulation_re_runs_under_its_clocks_name(tmp_path: Path) -> None:
    """`simulate --realtime` records clock "real": the re-run's header says the same."""
    records = list(read_log(_simulate(tmp_path, "s.jsonl")))
    records[0]["clock"] = "real"
    real = tmp_path / "real.jsonl"
    real.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    result = rerun_log(real)
    assert result.differences == [] and result.records[0]["clock"] == "real"
