"""A robot's side of the hub: presence, state, its log (journalled, re-sent) and commands.

The agent watches a `RobotPanel` (the controller that runs the robot's sessions) from
the outside, through its typed `PanelState`. The session thread only appends each log record to
the journal and a queue (never a network call), so a robot whose hub, broker or Wi-Fi
goes away goes on playing exactly as before. Its own thread sends what is queued; paho's
thread receives commands.

No log line is lost: every record stays in the journal until the collector's
``log/ack`` (its highest contiguous ``seq`` of that session) covers it, and everything
above the ack is sent again after any reconnect of the robot or of the hub, and when the
ack stalls. The collector writes idempotently by (robot, session, seq), so sending a line
twice costs bandwidth, never a duplicate.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from yolo_robot import __version__
from yolo_robot.events import EndReason, EventType
from yolo_robot.hub import mqtt as hubmqtt
from yolo_robot.hub.broker import HubLogin
from yolo_robot.hub.topics import ALL_CMD, PREFIX, check_name, group_cmd, robot_topic

if TYPE_CHECKING:
    import paho.mqtt.client as mqtt

    from yolo_robot.web.panel import RobotPanel

__all__ = ["Journal", "RobotAgent", "name_color"]

log = logging.getLogger("yolo_robot.hub")

#: Commands a robot takes; ``stop`` from any panel, the others from the panel holding it.
COMMANDS = ("stop", "start", "character", "lock", "unlock", "ping")
#: How many sessions' journals are kept once fully acknowledged (older ones are on disk).
KEEP_ACKED = 3
#: Records per ``log`` message, and about how many bytes of them: one message for the
#: lines a tick or a session's end writes together, instead of one each (each message
#: costs both ends a round of parsing and an acknowledgement).
LOG_BATCH = 50
LOG_BATCH_BYTES = 32_000
#: After a STOP, how long (s) the robot keeps its log lines and state to itself. A STOP
#: ALL ends every session at once; without this, each robot's last lines and state (the
#: hub parses, files and acknowledges them) compete with the other robots' answers for
#: the broker, the hub and, on one laptop of simulated robots, the processor. The lines
#: wait in the journal, as they do while the hub is away.
STOP_QUIET = 0.05


@dataclass
class Journal:
    """One session's records as the robot wrote them, and what the collector confirmed."""

    session_id: str
    records: list[dict[str, Any]] = field(default_factory=list)
    acked: int = -1
    #: The highest seq handed to paho on the current connection; a re-send moves it back
    #: to ``acked`` and the sender goes on from there.
    sent: int = -1
    #: Monotonic time the ack last moved, or lines became outstanding, or were re-sent.
    progress_at: float = 0.0
    resend_after: float = 3.0

    def rewind(self, now: float) -> None:
        """Send again everything above the ack (from the next round of the sender)."""
        self.sent = min(self.sent, self.acked)
        self.progress_at = now

    @property
    def complete(self) -> bool:
        return self.acked >= len(self.records) - 1


class RobotAgent:
    """Joins a robot (its controller) to the hub over MQTT; ``close()`` leaves cleanly."""

    def __init__(
        self,
        controller: RobotPanel,
        login: HubLogin,
        *,
        groups: tuple[str, ...] = (),
        state_hz: float = 4.0,
        info: dict[str, Any] | None = None,
        journal_dir: str | Path | None = None,
        monotonic: Callable[[], float] = time.monotonic,
    ) -> None:
        self.controller = controller
        self.login = login
        self.name = check_name(login.robot)
        self.groups = tuple(check_name(g, "group name") for g in groups)
        self.state_period = 1.0 / state_hz
        self.info_extra = dict(info or {})
        self.monotonic = monotonic
        self.journals: dict[str, Journal] = {}
        self._current: Journal | None = None
        self._jlock = threading.Lock()
        self._wake = threading.Event()
        self._closing = threading.Event()
        self._connected = False
        #: When to send again everything above the acks (a panel came back online).
        self._rewind_at: float | None = None
        #: Panels' presence as last seen (``online`` | ``lost`` | ``offline``).
        self.panels: dict[str, str] = {}
        #: Panels whose ``connection`` says they take batched ``log`` messages.
        self.batching_panels: set[str] = set()
        #: The panel whose commands this robot takes (None: any panel may take it).
        self.lock_holder: str | None = None
        self.commands_done = 0
        #: Until when (monotonic) the sender holds back, just after a STOP (STOP_QUIET).
        self._quiet_until = -1e9
        #: Set by paho's thread (a STOP): the sender's next round sends the state.
        self._state_due = threading.Event()
        self._next_state = 0.0
        self._client: mqtt.Client = hubmqtt.new_client(
            f"yolo-robot-{self.name}",
            login,
            will=(self.topic("connection"), hubmqtt.dumps({"status": "lost"})),
        )
        self._client.on_connect = self._on_connect
        self._client.on_disconnect = self._on_disconnect
        self._client.on_message = self._on_message
        self._client.on_connect_fail = self._on_connect_fail
        self._say = hubmqtt.SayOnce(log)
        controller.event_listeners.append(self._on_record)
        controller.wakers.append(self._waker)
        self._thread = threading.Thread(target=self._run, name="yolo-hub-robot", daemon=True)
        if journal_dir is not None:
            self._load_journals(Path(journal_dir))

    def _load_journals(self, folder: Path, newest: int = 10) -> None:
        """Earlier sessions' logs on disk (a crash, a power cut): offer what the hub lacks.

        The hub's ack says how far it got; with no ack for a session (the hub never heard
        of it, or long ago) the whole file is offered and the hub drops what it has.
        """
        from yolo_robot.log import read_log

        files = sorted(folder.rglob("*.jsonl"), key=lambda p: p.stat().st_mtime)[-newest:]
        for path in files:
            try:
                records = list(read_log(path))
            except (OSError, ValueError):
                continue
            first = records[0] if records else {}
            sid = first.get("session_id")
            if first.get("type") == EventType.SESSION_START and isinstance(sid, str):
                # Offered after the next connect, once the retained ack said what the hub has.
                j = Journal(sid, records, progress_at=self.monotonic())
                j.sent = len(records) - 1
                self.journals[sid] = j

    def topic(self, leaf: str) -> str:
        return robot_topic(self.name, leaf)

    # -- life -------------------------------------------------------------------------------
    def start(self) -> None:
        hubmqtt.connect(self._client, self.login, keepalive=5, clean_start=True)
        self._thread.start()

    def flush(self, timeout: float = 3.0) -> bool:
        """Wait (bounded) until the hub acknowledged every line; False if it did not."""
        deadline = self.monotonic() + timeout
        while self.monotonic() < deadline:
            with self._jlock:
                done = all(j.complete for j in self.journals.values())
            if done:
                return True
            if not self._connected:
                return False
            self._wake.set()
            time.sleep(0.02)
        return False

    def close(self, timeout: float = 2.0, *, flush: float = 3.0) -> None:
        """Say ``offline`` (retained) and disconnect; the robot itself is not touched.

        First wait up to ``flush`` seconds for the hub to acknowledge the last lines (the
        session's end): what it does not get now stays in the local log on disk.
        """
        if flush > 0 and self._connected:
            self.flush(flush)
        self._closing.set()
        self._wake.set()
        if self._thread.is_alive():
            self._thread.join(timeout)
        with _Guarded():
            if self._connected:
                # The last word on the session (ended, if the robot was stopped first),
                # so the hub never shows an offline robot as still running.
                self._client.publish(self.topic("state"), hubmqtt.dumps(self._state()), 1, True)
                info = self._client.publish(
                    self.topic("connection"), hubmqtt.dumps({"status": "offline"}), 1, True
                )
                info.wait_for_publish(timeout)
        with _Guarded():
            self._client.disconnect()
        with _Guarded():
            self._client.loop_stop()
        with _Guarded():
            self.controller.event_listeners.remove(self._on_record)
        with _Guarded():
            self.controller.wakers.remove(self._waker)

    def set_info(self, **fields: Any) -> None:
        """Add to the retained ``info`` (e.g. ``panel_url``) and publish it again."""
        self.info_extra.update(fields)
        if self._connected:
            with _Guarded():
                self._client.publish(self.topic("info"), hubmqtt.dumps(self._info()), 1, True)

    @property
    def connected(self) -> bool:
        return self._connected

    # -- the session thread: never a network call ------------------------------------------------
    def _on_record(self, record: dict[str, Any]) -> None:
        with self._jlock:
            if record.get("type") == EventType.SESSION_START and isinstance(
                record.get("session_id"), str
            ):
                self._current = Journal(str(record["session_id"]), progress_at=self.monotonic())
                self.journals[self._current.session_id] = self._current
                self._forget_old()
            journal = self._current
            if journal is None:
                return
            journal.records.append(record)
        self._waker()

    def _waker(self) -> None:
        """Wake the sender, except while it holds back after a STOP: the session's end
        would wake it only to wait, in the moment every robot's answer needs the
        processor. It sends at its next round after the hold (``_state_due``)."""
        if self.monotonic() >= self._quiet_until:
            self._wake.set()

    def _forget_old(self) -> None:
        done = [j for j in self.journals.values() if j.complete and j is not self._current]
        for j in done[:-KEEP_ACKED] if len(done) > KEEP_ACKED else []:
            del self.journals[j.session_id]

    # -- paho's thread --------------------------------------------------------------------------
    def _on_connect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        if rc.is_failure:
            self._say(
                f"the hub's broker at {self.login.url} refused robot {self.name}: {rc} (is "
                "its login file from this hub? `yolo-robot hub add-robot NAME --reset` on "
                "the hub issues a new one); the robot plays on and retries"
            )
            return
        self._say.reset()
        # Commands at QoS 0 on this side (a panel publishes a STOP at QoS 1, acknowledged by
        # the broker): with a clean session the broker forgets an undelivered command when
        # the link drops anyway, so a PUBACK per command would only cost both ends time.
        subs = [
            (self.topic("cmd"), 0),
            (self.topic("log/ack"), 1),
            (ALL_CMD, 0),
            (f"{PREFIX}/panels/+/connection", 1),
            *((group_cmd(g), 0) for g in self.groups),
        ]
        client.subscribe(subs)
        client.publish(self.topic("connection"), hubmqtt.dumps({"status": "online"}), 1, True)
        client.publish(self.topic("info"), hubmqtt.dumps(self._info()), 1, True)
        # A new connection: what was sent on the old one and is not acknowledged may be
        # lost. Send it again once the retained ack (subscribed above) has come in.
        self._rewind_at = self.monotonic() + 0.3
        self._connected = True
        self._wake.set()

    def _on_disconnect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        if self._connected and getattr(rc, "is_failure", False):
            self._say(
                f"robot {self.name} lost the hub's broker at {self.login.url}"
                f"{hubmqtt.link_reason(rc)}; it plays on and reconnects"
            )
        self._connected = False

    def _on_connect_fail(self, client: Any, userdata: Any) -> None:
        self._say(
            f"robot {self.name} cannot reach the hub's broker at {self.login.url}; it plays "
            "on and retries"
        )

    def _on_message(self, client: Any, userdata: Any, msg: Any) -> None:
        data = hubmqtt.loads(msg.payload)
        topic: str = msg.topic
        if not isinstance(data, dict):
            return
        if topic == self.topic("log/ack"):
            self._on_ack(data)
        elif topic.startswith(f"{PREFIX}/panels/") and topic.endswith("/connection"):
            panel = topic.split("/")[3]
            status = str(data.get("status", ""))
            before = self.panels.get(panel)
            self.panels[panel] = status
            if data.get("log_batches") is True:
                self.batching_panels.add(panel)
            else:
                self.batching_panels.discard(panel)
            if status != "online" and self.lock_holder == panel:
                self.lock_holder = None  # its panel died or left: anyone may take the robot
            if status == "online" and before != "online" and before is not None:
                # A hub back from a crash: the broker first hands it what it queued; a
                # second later, send again whatever is still not acknowledged.
                self._rewind_at = self.monotonic() + 1.0
        else:
            self._on_command(data)

    def _on_ack(self, data: dict[str, Any]) -> None:
        acks = data.get("acks")
        if not isinstance(acks, dict):
            return
        now = self.monotonic()
        with self._jlock:
            for sid, seq in acks.items():
                j = self.journals.get(sid)
                if j is not None and isinstance(seq, int) and seq > j.acked:
                    j.acked = seq
                    j.progress_at = now
                    j.resend_after = 3.0

    def _on_command(self, data: dict[str, Any]) -> None:
        cmd = data.get("cmd")
        cmd_id = data.get("cmd_id")
        panel = str(data.get("panel") or "")
        if not isinstance(cmd_id, str) or not isinstance(cmd, str):
            return
        if cmd == "stop":
            # From any panel, at once. The answer is queued before the session thread is
            # woken to end the session (else it waits behind that thread's end of the
            # session); the stop runs whatever happens to the answer. The session's last
            # lines and its state (ended) follow STOP_QUIET later.
            try:
                self._hold_after_stop()
                self._result(cmd_id, True)
            finally:
                self.controller.stop(EndReason.HUB_STOP)
            return
        if cmd not in COMMANDS:
            self._result(cmd_id, False, f"unknown command {cmd!r}")
            return
        if self.lock_holder is not None and panel != self.lock_holder:
            self._result(cmd_id, False, f"locked by panel {self.lock_holder}")
            return
        if cmd == "lock":
            self.lock_holder = panel or None
            self._result(cmd_id, True)
            return
        if cmd == "unlock":
            self.lock_holder = None
            self._result(cmd_id, True)
            return
        if cmd == "ping":
            self._result(cmd_id, True)
            return
        # start / character join the old session's thread: not in paho's thread.
        threading.Thread(
            target=self._slow_command, args=(cmd_id, cmd, data), name="yolo-hub-cmd", daemon=True
        ).start()

    def _hold_after_stop(self) -> None:
        now = self.monotonic()
        if now - self._quiet_until >= 1.0:  # a burst of STOPs never mutes the heartbeat
            self._quiet_until = now + STOP_QUIET
            self._state_due.set()  # the state (ended) goes out as soon as the hold is over

    def _slow_command(self, cmd_id: str, cmd: str, data: dict[str, Any]) -> None:
        try:
            if cmd == "start":
                self.controller.start()
            else:
                self.controller.choose_character(str(data.get("character", "")))
        except Exception as exc:  # noqa: BLE001 - the panel is told; the robot goes on
            self._result(cmd_id, False, str(exc))
            return
        self._client.publish(self.topic("info"), hubmqtt.dumps(self._info()), 1, True)
        self._result(cmd_id, True)

    def _result(self, cmd_id: str, ok: bool, error: str = "") -> None:
        # QoS 0: the panels take answers at QoS 0 (clean sessions), so QoS 1 here would
        # only cover the hop to the broker, and its PUBACK wakes each robot once more just
        # when thirty answers to a STOP ALL need the processors. An answer lost with
        # the link reads "no answer yet" on the panel (its STOP ALL is always there to
        # press again), and the robot's state says whether its session ended.
        self.commands_done += 1
        body: dict[str, Any] = {"cmd_id": cmd_id, "ok": ok}
        if error:
            body["error"] = error
        self._client.publish(self.topic("cmd/result"), hubmqtt.dumps(body), 0, False)

    # -- the agent's thread: sending -------------------------------------------------------------
    def _info(self) -> dict[str, Any]:
        c = self.controller
        return {
            "name": self.name,
            "version": __version__,
            "character": c.character.name,
            "characters": c.character_names(),
            "color": name_color(self.name),
            "simulated": c.simulated or bool(self.info_extra.get("simulated")),
            "groups": list(self.groups),
            "capabilities": list(COMMANDS),
            **self.info_extra,
        }

    def _state(self) -> dict[str, Any]:
        state = self.controller.state()
        status, view = state.status, state.view
        journal = self._current
        behavior = view.behavior
        running = status.running
        return {
            "status": status.status,
            "end_reason": status.end_reason,
            "paused": status.paused,
            "character": status.character,
            "phase": view.phase,
            # The sensors keep their last reading after the end: an ended session is not held.
            "touched": running and view.touched,
            "light": view.light.as_json(),
            "behavior": behavior.get("name") if behavior is not None else None,
            # What the page needs for the panel's plain words (role, info: doingWords).
            "doing": (
                {k: behavior.get(k) for k in ("name", "role", "info")}
                if running and behavior is not None
                else None
            ),
            "t": round(view.t, 4),
            "session_id": journal.session_id if journal else None,
            "seq": len(journal.records) - 1 if journal else -1,
            "lock": self.lock_holder,
        }

    def _run(self) -> None:
        while not self._closing.is_set():
            self._wake.wait(min(self.state_period, 0.25))
            while (hold := self._step()) > 0:  # after the hold, send at once
                if self._closing.wait(hold):
                    return

    def _step(self) -> float:
        """One round of sending; or, just after a STOP, how long to hold back first."""
        hold = self._quiet_until - self.monotonic()
        if hold > 0:
            return hold
        self._wake.clear()
        if not self._connected:
            return 0.0  # records wait in the journal; the robot plays on
        with _Guarded():
            self._send()
            now = self.monotonic()
            due = self._state_due.is_set()
            if now >= self._next_state or due or self._wake.is_set():
                self._state_due.clear()
                self._client.publish(self.topic("state"), hubmqtt.dumps(self._state()), 0, True)
                self._next_state = now + self.state_period
        return 0.0

    def _send(self) -> None:
        """Send each journal from its ``sent`` mark; rewind it when the ack stalls."""
        now = self.monotonic()
        online = {p for p, v in self.panels.items() if v == "online"}
        hub_online = bool(online)
        # Batches only when every panel listening takes them (a hub of 0.5.0 does not).
        batched = hub_online and online <= self.batching_panels
        if self._rewind_at is not None and now < self._rewind_at:
            return  # hold: the acks of what the hub already has are on their way
        rewind_all = self._rewind_at is not None
        self._rewind_at = None
        with self._jlock:
            journals = list(self.journals.values())
        for j in journals:
            if rewind_all:
                j.rewind(now)
            outstanding = j.acked < j.sent
            if outstanding and hub_online and now - j.progress_at >= j.resend_after:
                j.resend_after = min(30.0, j.resend_after * 2)
                j.rewind(now)
            last = len(j.records) - 1
            if j.sent >= last:
                continue
            if not outstanding:
                j.progress_at = now  # the clock of the stall check starts now
            batch: list[bytes] = []
            size = 0
            for seq in range(j.sent + 1, last + 1):
                if not batched:
                    payload = {"session_id": j.session_id, "record": j.records[seq]}
                    self._client.publish(self.topic("log"), hubmqtt.dumps(payload), 1, False)
                    continue
                line = hubmqtt.dumps(j.records[seq])
                batch.append(line)
                size += len(line)
                if len(batch) >= LOG_BATCH or size >= LOG_BATCH_BYTES or seq == last:
                    self._client.publish(self.topic("log"), self._batch(j, batch), 1, False)
                    batch, size = [], 0
            j.sent = last

    @staticmethod
    def _batch(journal: Journal, lines: list[bytes]) -> bytes:
        """``{"session_id": ..., "records": [...]}`` from records already in JSON."""
        head = hubmqtt.dumps({"session_id": journal.session_id})[:-1]
        return head + b',"records":[' + b",".join(lines) + b"]}"


def name_color(name: str) -> str:
    """A stable tile colour per robot name (a sticker of that colour tells them apart)."""
    import colorsys
    import hashlib

    hue = int.from_bytes(hashlib.sha256(name.encode()).digest()[:2], "big") / 65536
    r, g, b = colorsys.hsv_to_rgb(hue, 0.55, 0.95)
    return "#" + "".join(f"{round(v * 255):02x}" for v in (r, g, b))


class _Guarded:
    """Swallow and log any error: the network side must never take the robot down."""

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: Any, exc: Any, tb: Any) -> bool:
        if exc is not None and kind is not None and issubclass(kind, Exception):
            log.debug("hub client: %s", exc, exc_info=True)
            return True
        return False
