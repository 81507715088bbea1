"""Hardware faults on the record: a session on the Pi body (mock pins, fake input devices)
with its optical sensor unplugged for 5 s, reports dropped by the kernel, a light strip
that fails; the log, the report, the ELAN and BORIS exports all show them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.pi.test_pi_session import RATE, make_body
from yolo_robot.body.pi.fakes import Event as InputEvent
from yolo_robot.body.pi.fakes import FakeDeviceTree, FakePixels, motion, motor_pins_zero
from yolo_robot.body.pi.optical import EV_SYN, SYN_DROPPED
from yolo_robot.characters import find_character
from yolo_robot.clock import VirtualClock
from yolo_robot.log import SessionLog, read_log
from yolo_robot.planner import Decision
from yolo_robot.session import Session

MOUSE = "/dev/input/event3"
UNPLUG, REPLUG, DROP = 10.0, 15.0, 20.0


def _at(t: float, when: float) -> bool:
    return abs(t - when) < 1e-6


def fault_session(factory: Any, tree: FakeDeviceTree, log: Path, seconds: float = 25.0) -> Path:
    """A child moves the robot (1-3 s, 5-7 s), the sensor is unplugged at 10 s and plugged
    back at 15 s, and at 20 s the kernel drops reports (SYN_DROPPED)."""
    clock = VirtualClock()
    pixels: list[FakePixels] = []
    body = make_body(factory, tree, pixels, clock)
    body.optical.background = False  # type: ignore[attr-defined]  # scan in line: exact times
    mouse = tree.devices[MOUSE]
    pin = factory.pin(16)

    def child(s: Session, d: Decision) -> None:
        nxt = s.now + 1 / RATE
        held = 1.0 <= nxt < 3.0 or 5.0 <= nxt < 7.0
        pin.drive_low() if held else pin.drive_high()
        if held:
            mouse.push(*motion(6, 3 if int(nxt * 5) % 2 else -3))
        if _at(nxt, UNPLUG):
            tree.unplug(MOUSE)
        if _at(nxt, REPLUG):
            tree.plug(mouse)
        if _at(nxt, DROP):
            mouse.push(InputEvent(0, 0, EV_SYN, SYN_DROPPED, 0), *motion(1, 1))

    from yolo_robot.shapes import load_recognizer

    Session(
        character=find_character("exuberant"),
        body=body,
        clock=clock,
        recognizer=load_recognizer(None),  # the shipped model: found again by its hash
        seed=4,
        rate=RATE,
        max_seconds=seconds,
        log=SessionLog(log),
        tick_listeners=[child],
    ).run()
    assert motor_pins_zero(factory)
    return log


def test_a_sensor_unplugged_for_5_s_is_in_the_log_the_report_and_elan(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    log = fault_session(factory, tree, tmp_path / "pi.jsonl")
    records = list(read_log(log))
    # provenance: the model (detect's), the drivers in use, the libraries that ran
    from yolo_robot.body.pi.detect import detect

    head = records[0]
    assert head["body_info"] == {
        "model": detect(check_modules=False).model,
        "drivers": {
            "gpio": "gpiozero MockFactory",
            "lights": "yolo_robot.body.pi.fakes.FakePixels",
            "optical": "PixArt USB Optical Mouse (/dev/input/event3)",
            "watchdog_ms": 200,
        },
    }
    from importlib.metadata import version

    import numpy

    assert head["versions"]["gpiozero"] == version("gpiozero")
    assert head["versions"]["numpy"] == numpy.__version__
    assert head["os"]["system"] and head["os"]["machine"]
    faults = [
        {k: v for k, v in r.items() if k not in ("seq", "wall")}
        for r in records
        if r["type"] in ("sensor_lost", "sensor_back", "sensor_dropped")
    ]
    assert faults == [
        {"t": UNPLUG, "type": "sensor_lost", "device": "optical", "reason": "No such device"},
        {
            "t": REPLUG,
            "type": "sensor_back",
            "device": "optical",
            "name": "PixArt USB Optical Mouse",
            "lost_seconds": 5.0,
        },
        {"t": DROP, "type": "sensor_dropped", "device": "optical", "count": 1},
    ]
    # the report: on the timeline (a red span) and listed under the session
    from yolo_robot.research.report import write_report

    html = write_report([log], tmp_path / "report").read_text(encoding="utf-8")
    assert "Robot faults (2)" in html
    assert "<th>10.00 s – 15.00 s</th><td>optical sensor lost (No such device)</td>" in html
    assert "<th>20.00 s</th><td>optical: 1 report(s) dropped</td>" in html
    # ELAN: a "robot faults" tier, read back with pympi
    pytest.importorskip("pympi", reason="pip install 'yolo-robot[research]'")
    from pympi.Elan import Eaf

    from yolo_robot.research.elan import check_eaf
    from yolo_robot.research.exports import export_logs

    (eaf_path,) = export_logs([log], "elan", out=tmp_path)
    assert check_eaf(eaf_path) == []
    got = sorted(Eaf(str(eaf_path)).get_annotation_data_for_tier("robot faults"))
    assert got == [
        (10000, 15000, "optical sensor lost (No such device)"),
        (20000, 20001, "optical: 1 report(s) dropped"),
    ]
    # BORIS: the lost sensor a state, the dropped reports a POINT event (one row)
    from yolo_robot.research.boris import boris_open_checks

    (boris,) = export_logs([log], "boris", out=tmp_path)
    doc = json.loads(boris.read_text(encoding="utf-8"))
    (obs,) = doc["observations"].values()
    rows = [e[:4] for e in obs["events"] if e[2] in ("sensor_lost", "fault")]
    assert rows == [
        [10.0, "robot", "sensor_lost", ""],
        [15.0, "robot", "sensor_lost", ""],
        [20.0, "robot", "fault", "reports dropped"],
    ]
    kinds = {b["code"]: b["type"] for b in doc["behaviors_conf"].values()}
    assert (kinds["sensor_lost"], kinds["fault"]) == ("State event", "Point event")
    assert boris_open_checks(doc) == []


def test_a_sensor_missing_from_the_start_and_a_failing_light_strip(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    tree.unplug(MOUSE)
    clock = VirtualClock()
    failing: list[FakePixels] = []
    body = make_body(factory, tree, failing, clock)
    body.optical.background = False  # type: ignore[attr-defined]
    pin = factory.pin(16)

    def broken_after_2s(s: Session, d: Decision) -> None:
        if _at(s.now, 2.0):
            failing[0].fill = _raise  # type: ignore[method-assign]
        nxt = s.now + 1 / RATE
        pin.drive_low() if 3.0 <= nxt < 4.5 else pin.drive_high()  # a touch: lights change

    log = tmp_path / "dark.jsonl"
    _session(body, clock, log, broken_after_2s).run()
    faults = [r for r in read_log(log) if r["type"] in ("sensor_lost", "device_error")]
    assert [(r["t"], r["type"], r["device"]) for r in faults][:1] == [
        (0.0, "sensor_lost", "optical")
    ]
    assert faults[0]["reason"] == "not found when the session started"
    errors = [r for r in faults if r["type"] == "device_error"]
    assert len(errors) == 1 and errors[0]["device"] == "lights"
    assert errors[0]["error"] == "OSError: [Errno 5] SPI write failed"
    assert errors[0]["then"] == "running dark" and errors[0]["t"] > 2.0
    assert motor_pins_zero(factory)


def _session(body: Any, clock: VirtualClock, log: Path, *listeners: Any) -> Session:
    """Six seconds of Exuberant on ``body``, logged to ``log``."""
    return Session(
        character=find_character("exuberant"),
        body=body,
        clock=clock,
        seed=1,
        rate=RATE,
        max_seconds=6.0,
        log=SessionLog(log),
        tick_listeners=list(listeners),
    )


def _raise(color: Any) -> None:
    raise OSError(5, "SPI write failed")


class LaggingClock(VirtualClock):
    """Virtual time that reports some ticks late, as a busy Pi's real clock would."""

    name = "lagging"

    def __init__(self, late: dict[float, float]) -> None:
        super().__init__()
        self.late = late

    def wait_until(self, t: float) -> float:
        super().wait_until(t)
        return next((v for k, v in self.late.items() if _at(t, k)), 0.0)


def test_late_ticks_and_a_stall_are_on_the_record(factory: Any, tree: FakeDeviceTree) -> None:
    # 30 ms late: under the 100 ms threshold; 150 ms at 2 s: an event; 120 ms at 2.5 s:
    # held back (one event a second at most), written at the first tick a second later;
    # 1.5 s late: a stall
    clock = LaggingClock({1.0: 0.03, 2.0: 0.15, 2.5: 0.12, 5.0: 1.5})
    session = Session(
        log=SessionLog(None),
        character=find_character("exuberant"),
        body=make_body(factory, tree, [], clock),
        clock=clock,
        seed=1,
        rate=RATE,
        max_seconds=8.0,
    )
    session.run()
    late = [
        {k: v for k, v in r.items() if k not in ("seq", "wall")}
        for r in session.log.records
        if r["type"] == "late_ticks"
    ]
    assert late == [
        {
            "t": 2.0,
            "type": "late_ticks",
            "count": 1,
            "late_ms": 150.0,
            "skipped": 7,
            "stall": False,
            "threshold_ms": 100.0,
        },
        {
            "t": 3.0,
            "type": "late_ticks",
            "count": 1,
            "late_ms": 120.0,
            "skipped": 6,
            "stall": False,
            "threshold_ms": 100.0,
        },
        {
            "t": 5.0,
            "type": "late_ticks",
            "count": 1,
            "late_ms": 1500.0,
            "skipped": 75,
            "stall": True,
            "threshold_ms": 100.0,
        },
    ]


def test_every_fault_and_its_fields_are_documented(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    import re

    from yolo_robot.events import FAULT_TYPES

    doc = (Path(__file__).parents[2] / "docs" / "log-schema.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"`([a-z_0-9]+)`", doc))
    assert {str(k) for k in FAULT_TYPES} <= documented
    for r in read_log(fault_session(factory, tree, tmp_path / "pi.jsonl")):
        assert set(r) <= documented, (r["type"], set(r) - documented)


def test_a_pi_body_session_re_runs_identically_from_its_log(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    from yolo_robot.research.rerun import rerun_log

    log = fault_session(factory, tree, tmp_path / "pi.jsonl", seconds=40.0)
    records = list(read_log(log))
    assert records[0]["body"] == "pi"
    assert sum(r["type"] == "touch_end" for r in records) == 2
    assert sum(r["type"] == "path" and r["source"] == "touch" for r in records) == 2
    result = rerun_log(log)
    assert result.differences == []
    assert result.compared == len(records) == len(result.records)
    assert "the child replayed from the log: 2 touch(es), 3 fault(s)" in result.notes
    from yolo_robot.apps.cli import main

    assert main(["replay", str(log), "--rerun"]) == 0
    # an edited answer is caught: the planner's shape for the first touch changed
    shape = next(r for r in records if r["type"] == "shape" and not r.get("provisional"))
    shape["confidence"] = 0.01
    edited = tmp_path / "edited.jsonl"
    edited.write_text("".join(json.dumps(r) + "\n" for r in records), encoding="utf-8")
    (diff, *_) = rerun_log(edited).differences
    assert f"event {shape['seq']} (shape at t={shape['t']}): differs in confidence" in diff


def test_a_wheel_driver_error_is_on_the_record_and_the_wheels_stop(
    factory: Any, tree: FakeDeviceTree, tmp_path: Path
) -> None:
    clock = VirtualClock()
    body = make_body(factory, tree, [], clock)
    assert body.gpio_wheels is not None
    real_drive = body.gpio_wheels.drive

    def drive(command: Any) -> None:
        if clock.now() >= 2.0:
            raise OSError(5, "PWM write failed")
        real_drive(command)

    body.gpio_wheels.drive = drive  # type: ignore[method-assign]
    log = tmp_path / "wheels.jsonl"
    with pytest.raises(OSError, match="PWM write failed"):
        _session(body, clock, log).run()
    records = list(read_log(log))
    error = next(r for r in records if r["type"] == "device_error")
    assert (error["t"], error["device"], error["then"]) == (2.0, "wheels", "stop")
    assert error["error"] == "OSError: [Errno 5] PWM write failed"
    assert records[-1]["type"] == "session_end"
    assert records[-1]["reason"] == "error: OSError: [Errno 5] PWM write failed"
    assert motor_pins_zero(factory)
