"""The optical sensor on fake evdev devices: choosing, non-blocking reads, unplug, replug."""

from __future__ import annotations

import logging
from typing import Any

import pytest

from yolo_robot.body.config import OpticalConfig
from yolo_robot.body.pi import EvdevOptical
from yolo_robot.body.pi.fakes import Event, FakeDeviceTree, FakeInputDevice, motion

try:  # real evdev events where evdev is installed, same-shaped tuples elsewhere
    from evdev import InputEvent

    def ev(type_: int, code: int, value: int) -> Any:
        return InputEvent(0, 0, type_, code, value)
except ImportError:  # pragma: no cover

    def ev(type_: int, code: int, value: int) -> Any:
        return Event(0, 0, type_, code, value)


def sensor(tree: FakeDeviceTree, clock: Any, device: str = "") -> EvdevOptical:
    s = EvdevOptical(
        OpticalConfig(device=device),
        list_devices=tree.list_devices,
        open_device=tree.open_device,
        clock=clock,
    )
    s.open()
    return s


def test_first_pointer_is_chosen_and_motion_summed(tree: FakeDeviceTree, clock: Any) -> None:
    s = sensor(tree, clock)
    assert s.available and s.device_name == "PixArt USB Optical Mouse (/dev/input/event3)"
    assert tree.devices["/dev/input/event0"].closed  # the power button was put back
    mouse = tree.devices["/dev/input/event3"]
    mouse.push(ev(2, 0, 5), ev(2, 1, -3), ev(0, 0, 0), ev(2, 0, 7), ev(2, 8, 1), ev(0, 0, 0))
    assert s.read_motion() == (12, -3)
    assert s.read_motion() == (0, 0)  # empty queue: BlockingIOError inside, no wait


def test_device_by_name_or_path(tree: FakeDeviceTree, clock: Any) -> None:
    tree.plug(FakeInputDevice("/dev/input/event7", "Logitech Optical"))
    assert sensor(tree, clock, "logitech").device_name == "Logitech Optical (/dev/input/event7)"
    by_path = sensor(tree, clock, "/dev/input/event7")
    assert by_path.available
    assert not sensor(tree, clock, "/dev/input/event9").available
    assert not sensor(tree, clock, "Trackball").available


def test_a_mouse_button_is_preferred(tree: FakeDeviceTree, clock: Any) -> None:
    tree.plug(FakeInputDevice("/dev/input/event1", "Wheel only", caps={2: [0, 1]}))
    assert sensor(tree, clock).device_name == "PixArt USB Optical Mouse (/dev/input/event3)"


def test_no_sensor_reads_zero(clock: Any, caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.WARNING)
    s = sensor(FakeDeviceTree(), clock)
    assert not s.available and s.read_motion() == (0, 0)
    assert "optical sensor not found" in caplog.text


def test_unplug_and_replug(
    tree: FakeDeviceTree, clock: Any, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.INFO)
    s = sensor(tree, clock)
    mouse = tree.devices["/dev/input/event3"]
    mouse.push(*motion(4, 4))
    assert s.read_motion() == (4, 4)

    tree.unplug("/dev/input/event3")  # the next read fails with ENODEV
    assert s.read_motion() == (0, 0)
    assert not s.available and mouse.closed
    assert "lost (No such device)" in caplog.text

    opened = len(tree.opened)
    clock.now += 0.5
    assert s.read_motion() == (0, 0)
    assert len(tree.opened) == opened  # rescans are rate-limited (1 s): reads stay cheap

    replug = tree.plug(FakeInputDevice("/dev/input/event4", "PixArt USB Optical Mouse"))
    clock.now += 0.6
    replug.push(*motion(-2, 9))
    assert s.read_motion() == (-2, 9)  # found again and read in the same call
    assert s.available
    assert "optical sensor: PixArt USB Optical Mouse (/dev/input/event4)" in caplog.text


def test_grab_when_asked(tree: FakeDeviceTree, clock: Any) -> None:
    s = EvdevOptical(
        OpticalConfig(grab=True), list_devices=tree.list_devices, open_device=tree.open_device
    )
    s.open()
    assert tree.devices["/dev/input/event3"].grabbed
    s.close()
    assert not s.available


def test_a_missing_sensor_is_looked_for_outside_the_control_loop(
    tree: FakeDeviceTree, clock: Any
) -> None:
    import threading

    gate = threading.Event()
    inner_open = tree.open_device

    def slow_open(path: str) -> Any:
        gate.wait(5)  # listing and opening devices can take long; the loop must not wait
        return inner_open(path)

    s = EvdevOptical(
        OpticalConfig(),
        list_devices=tree.list_devices,
        open_device=slow_open,
        clock=clock,
        background=True,
    )
    gate.set()
    s.open()  # the first look, at start, is in line
    tree.unplug("/dev/input/event3")
    assert s.read_motion() == (0, 0) and not s.available
    replug = tree.plug(FakeInputDevice("/dev/input/event4", "PixArt USB Optical Mouse"))
    gate.clear()
    clock.now += 1.1
    assert s.read_motion() == (0, 0)  # returns at once: the search runs in its thread
    gate.set()
    assert s._searching is not None
    s._searching.join(5)
    replug.push(*motion(3, -1))
    assert s.read_motion() == (3, -1) and s.available


def test_every_queued_event_is_read_each_tick_at_most_64_per_read(
    tree: FakeDeviceTree, clock: Any
) -> None:
    """A 1 kHz mouse: 60 reports (180 events) per 20 ms tick; python-evdev gives at most 64
    events per read, so one read a tick would lose two thirds of the motion."""
    s = sensor(tree, clock)
    mouse = tree.devices["/dev/input/event3"]
    assert mouse.per_read == 64
    total = [0, 0]
    for tick in range(10):
        for i in range(60):
            mouse.push(*motion(1 + (i % 3), -1))
        reads_before = mouse.reads
        dx, dy = s.read_motion()
        total[0] += dx
        total[1] += dy
        assert not mouse.queue  # nothing left behind for a later tick
        assert mouse.reads - reads_before == 4  # 64 + 64 + 52 events, then BlockingIOError
        assert (dx, dy) == (120, -60), tick
    assert total == [1200, -600]


def test_syn_dropped_discards_up_to_the_next_report(tree: FakeDeviceTree, clock: Any) -> None:
    s = sensor(tree, clock)
    mouse = tree.devices["/dev/input/event3"]
    mouse.push(*motion(5, 5))  # a whole report: counted
    mouse.push(ev(2, 0, 7))  # REL_X of a report cut short by the overflow
    mouse.push(ev(0, 3, 0))  # SYN_DROPPED
    mouse.push(ev(2, 0, 100), ev(2, 1, 100), ev(0, 0, 0))  # up to the next SYN_REPORT: dropped
    mouse.push(*motion(2, -3))  # then reports count again
    assert s.read_motion() == (7, 2)
    assert s.dropped == 1


def test_a_report_split_across_ticks_is_counted_once_whole(
    tree: FakeDeviceTree, clock: Any
) -> None:
    s = sensor(tree, clock)
    mouse = tree.devices["/dev/input/event3"]
    mouse.push(ev(2, 0, 4))  # REL_X now, its REL_Y and SYN_REPORT at the next tick
    assert s.read_motion() == (0, 0)
    mouse.push(ev(2, 1, 6), ev(0, 0, 0))
    assert s.read_motion() == (4, 6)


def test_grab_is_the_default(tree: FakeDeviceTree, clock: Any) -> None:
    assert OpticalConfig().grab
    s = sensor(tree, clock)
    assert s.available and tree.devices["/dev/input/event3"].grabbed


def test_devices_that_all_refuse_permission_name_the_input_group(
    clock: Any, caplog: pytest.LogCaptureFixture
) -> None:
    paths = ["/dev/input/event0", "/dev/input/event1"]

    def denied(path: str) -> Any:
        raise PermissionError(13, "Permission denied", path)

    s = EvdevOptical(OpticalConfig(), list_devices=lambda: paths, open_device=denied, clock=clock)
    with caplog.at_level(logging.WARNING):
        s.open()
    assert not s.available
    text = " ".join(r.getMessage() for r in caplog.records)
    assert "permission: add the user to the input group" in text
