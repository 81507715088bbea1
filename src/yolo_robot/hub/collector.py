"""The hub's MQTT side: every robot's presence and state, commands, and the log collector.

The collector keeps a persistent MQTT session (``clean_start`` false, a week's session
expiry, a fixed client id), so the broker queues the robots' log lines while the hub is
down. It writes each session's log as ``DIR/logs/<robot>/<session>.jsonl`` in ``seq``
order, keyed by (robot, session, seq): a line it already has is counted and dropped, a
line that arrives early waits for the ones before it. What it has written contiguously is
what it acknowledges on ``<robot>/log/ack`` (retained); the robots re-send everything
above that, so neither a hub crash, nor a broker restart, nor a cut link loses a line.

Commands travel on a second connection of their own (``yolo-hub.cmd.<panel>``), with their own
thread and lock: a STOP ALL and the robots' ``cmd/result`` never queue behind the burst
of log lines that 30 sessions ending at once send to the log connection (measured with 30
playing robots: results waited 25-40 ms behind those lines on a shared connection).

Presence comes from the age of a robot's ``state`` (published 4 times a second), not
only from its last will, because the broker notices a robot that lost power only after
its keepalive (seconds later).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import re
import threading
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from yolo_robot.hub import mqtt as hubmqtt
from yolo_robot.hub.broker import HubLogin
from yolo_robot.hub.topics import (
    ALL_CMD,
    PREFIX,
    HubNotConnected,
    check_name,
    group_cmd,
    panel_connection,
)
from yolo_robot.log import json_line, restrict_mode

if TYPE_CHECKING:
    import paho.mqtt.client as mqtt

__all__ = ["LOST_AFTER", "Collector", "CommandRecord", "LogStore"]

log = logging.getLogger("yolo_robot.hub")

#: A robot whose last state is older than this is shown ``lost``.
LOST_AFTER = 2.0
#: Seconds a command may wait in a queue before the broker drops it (MQTT 5 expiry).
CMD_EXPIRY = 5
#: Out-of-order lines a session may hold waiting for a gap to be filled.
MAX_PENDING = 100_000
#: Sessions whose ack goes into a robot's retained ``log/ack``.
ACK_SESSIONS = 50
_HEX_COLOR = re.compile(r"#[0-9a-fA-F]{6}")


def _web_url(value: Any) -> str | None:
    """A robot's live-view link, only if it is a plain web address (never ``javascript:``)."""
    if isinstance(value, str) and value.startswith(("http://", "https://")) and len(value) < 300:
        return value
    return None


# What a robot says about itself goes to the page as the page reads it, or not at all:
# any login may publish anything under its own topics, and one robot's bad ``info`` must
# not blank the other tiles.
def _text(value: Any) -> str | None:
    return value if isinstance(value, str) and len(value) <= 200 else None


def _texts(value: Any) -> list[str]:
    return [v for v in value if _text(v) is not None] if isinstance(value, list) else []


def _dict(value: Any) -> dict[str, Any] | None:
    return value if isinstance(value, dict) else None


def _light(value: Any) -> dict[str, Any] | None:
    return value if isinstance(value, dict) and _color(value.get("emitted")) else None


def _color(value: Any) -> str | None:
    return value if isinstance(value, str) and _HEX_COLOR.fullmatch(value) else None


def _complete_lines(path: Path) -> int:
    """Lines ended by a newline (a torn last line is cut when its session is next written)."""
    with path.open("rb") as f:
        return sum(block.count(b"\n") for block in iter(lambda: f.read(1 << 20), b""))


class _SessionFile:
    """One collected session log: the next seq it needs, lines waiting for a gap, and how
    many lines are durably on disk (``fsync``: only those are acknowledged)."""

    def __init__(self, path: Path, say: Callable[[str], None]) -> None:
        self.path = path
        self._say = say
        self.next_seq = 0
        self.durable = 0
        self.pending: dict[int, str] = {}
        self.file: IO[str] | None = None
        self.last_used = 0.0
        #: Why the last write failed; until the file is repaired nothing more is taken.
        self.error: str | None = None
        if path.exists() and not self.repair():
            self.error = f"cannot read {path} to go on with it"

    def _recover(self) -> None:
        """Count the complete lines; cut a torn last line (a crash, a failed write)."""
        data = self.path.read_bytes()
        end = data.rfind(b"\n") + 1
        with self.path.open("r+b") as f:
            if end < len(data):
                f.truncate(end)
            os.fsync(f.fileno())
        self.next_seq = self.durable = data[:end].count(b"\n")
        self.pending = {s: line for s, line in self.pending.items() if s >= self.next_seq}

    def repair(self) -> bool:
        """After a failed write: back to what the disk holds, or still broken (False)."""
        try:
            if self.path.exists():
                self._recover()
            else:
                self.next_seq = self.durable = 0
        except OSError:
            return False
        self.error = None
        return True

    def write(self, lines: list[str]) -> None:
        try:
            if self.file is None:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                self.file = self.path.open("a", encoding="utf-8")
                restrict_mode(self.path, self.file.fileno())  # a child's log: 0600 or 0640
            self.file.write("".join(lines))
            self.file.flush()
        except (OSError, UnicodeError) as exc:
            self._failed(exc)

    def sync(self) -> None:
        """Make what was written durable; the ack moves only past lines synced here."""
        if self.file is None or self.durable == self.next_seq or self.error is not None:
            return
        try:
            os.fsync(self.file.fileno())
        except OSError as exc:
            self._failed(exc)
            return
        self.durable = self.next_seq

    def _failed(self, exc: BaseException) -> None:
        why = getattr(exc, "strerror", None) or str(exc)
        self.error = f"cannot write {self.path}: {why}"
        self._say(
            f"hub: {self.error}; lines from seq {self.durable} on are not acknowledged (the "
            "robot keeps them and sends them again)"
        )
        file, self.file = self.file, None
        if file is not None:
            with contextlib.suppress(OSError, UnicodeError):
                file.close()
        self.next_seq = self.durable

    def close(self) -> None:
        self.sync()
        if self.file is not None:
            with contextlib.suppress(OSError):
                self.file.close()
            self.file = None


@dataclass
class _Counts:
    lines: int = 0
    duplicates: int = 0
    #: Why the robot's last line could not be written (None once writing works again).
    error: str | None = None


class LogStore:
    """Idempotent, ordered writing of (robot, session, seq) lines into ``root``."""

    MAX_OPEN = 64

    def __init__(self, root: Path) -> None:
        self.root = Path(root)
        self._files: dict[tuple[str, str], _SessionFile] = {}
        #: Lines already on disk count from the start: a restarted hub's page must not say
        #: "0 lines collected" over a folder of logs. Duplicates count since this start.
        self.counts: dict[str, _Counts] = {
            folder.name: _Counts(lines=sum(_complete_lines(f) for f in folder.glob("*.jsonl")))
            for folder in (sorted(self.root.iterdir()) if self.root.is_dir() else [])
            if folder.is_dir()
        }
        self._lock = threading.Lock()
        #: A full disk fails every message of every robot: said once per reason.
        self._say = hubmqtt.SayOnce(log)

    def path_of(self, robot: str, session_id: str) -> Path:
        return self.root / robot / f"{session_id}.jsonl"

    def add(self, robot: str, session_id: str, record: dict[str, Any]) -> bool:
        """Store one line (written, not yet synced: ``acked`` syncs); False if it was a
        duplicate or cannot be written now. Session ids are checked names."""
        seq = record.get("seq")
        if not isinstance(seq, int) or isinstance(seq, bool) or seq < 0:
            return False
        counts = self.counts.setdefault(robot, _Counts())
        with self._lock:
            sf = self._session(robot, session_id)
            if sf.error is not None and not sf.repair():
                counts.error = sf.error
                return False
            if seq < sf.next_seq or seq in sf.pending:
                counts.duplicates += 1
                return False
            if seq > sf.next_seq:
                if len(sf.pending) < MAX_PENDING:
                    sf.pending[seq] = json_line(record)
                return True
            lines = [json_line(record)]
            sf.next_seq += 1
            while sf.next_seq in sf.pending:
                lines.append(sf.pending.pop(sf.next_seq))
                sf.next_seq += 1
            sf.write(lines)
            counts.error = sf.error
            if sf.error is not None:
                return False
            counts.lines += len(lines)
            return True

    def acked(self, robot: str, session_id: str) -> int:
        """The highest seq durably written contiguously (-1: none): what was written since
        the last call is ``fsync``ed first, once per file, so a robot's message of many
        lines costs one sync and an ack never covers a line a power cut could lose."""
        with self._lock:
            sf = self._session(robot, session_id)
            sf.sync()
            if sf.error is not None:
                self.counts.setdefault(robot, _Counts()).error = sf.error
            return sf.durable - 1

    def error(self, robot: str, session_id: str) -> str | None:
        """Why the session's last write failed (None: it did not)."""
        with self._lock:
            return self._session(robot, session_id).error

    def _session(self, robot: str, session_id: str) -> _SessionFile:
        key = (robot, session_id)
        sf = self._files.get(key)
        if sf is None:
            sf = _SessionFile(self.path_of(robot, session_id), self._say)
            self._files[key] = sf
            open_files = [f for f in self._files.values() if f.file is not None]
            if len(open_files) > self.MAX_OPEN:
                min(open_files, key=lambda f: f.last_used).close()
        sf.last_used = time.monotonic()
        return sf

    def close(self) -> None:
        with self._lock:
            for sf in self._files.values():
                sf.close()

    def sessions(self, robot: str) -> list[dict[str, Any]]:
        """The collected logs of one robot, newest first, with what their header says."""
        folder = self.root / robot
        out = []
        for path in sorted(folder.glob("*.jsonl"), key=lambda p: p.stat().st_mtime, reverse=True):
            header: dict[str, Any] = {}
            try:
                with path.open(encoding="utf-8") as f:
                    header = json.loads(f.readline() or "{}")
            except (OSError, json.JSONDecodeError):
                pass
            out.append(
                {
                    "session_id": path.stem,
                    "file": path.name,
                    "bytes": path.stat().st_size,
                    "character": header.get("character"),
                    "started_at": header.get("started_at"),
                }
            )
        return out


@dataclass
class RobotView:
    """What the hub knows of one robot."""

    name: str
    connection: str | None = None
    info: dict[str, Any] = field(default_factory=dict)
    state: dict[str, Any] = field(default_factory=dict)
    state_at: float | None = None
    seen_at: float | None = None


@dataclass
class CommandRecord:
    """A command sent to robots, and when each answered (seconds after sending)."""

    cmd_id: str
    cmd: str
    sent_at: float
    targets: tuple[str, ...]
    results: dict[str, dict[str, Any]] = field(default_factory=dict)

    def latencies(self) -> list[float]:
        return [r["latency_s"] for r in self.results.values()]


class Collector:
    """The hub's MQTT client; thread-safe readers for the HTTP API."""

    def __init__(
        self,
        data: Path,
        login: HubLogin,
        *,
        panel_id: str = "hub",
        lost_after: float = LOST_AFTER,
        monotonic: Callable[[], float] = time.monotonic,
    ) -> None:
        self.data = Path(data)
        self.login = login
        self.panel_id = check_name(panel_id, "panel name") if panel_id != "hub" else panel_id
        self.lost_after = lost_after
        self.monotonic = monotonic
        self.store = LogStore(self.data / "logs")
        self.robots: dict[str, RobotView] = {}
        self.commands: dict[str, CommandRecord] = {}
        self._lock = threading.RLock()
        self._dirty_acks: set[str] = set()
        #: (robot, session) written to but not yet synced: their acks wait for the sync.
        self._unsynced: set[tuple[str, str]] = set()
        self._acks: dict[str, dict[str, int]] = {}
        self._connected = threading.Event()
        self._cmd_connected = threading.Event()
        self._closing = threading.Event()
        self._result_waiters: list[Callable[[], None]] = []
        #: Guards ``commands`` and their results; never held while a log line is written.
        self._cmd_lock = threading.Lock()
        self._client: mqtt.Client = hubmqtt.new_client(
            f"yolo-hub-{self.panel_id}",
            login,
            will=(panel_connection(self.panel_id), hubmqtt.dumps({"status": "lost"})),
        )
        self._client.on_connect = self._on_connect
        self._client.on_disconnect = self._on_disconnect
        self._client.on_message = self._on_message
        # No will: the panel's presence is the log connection's (robots release its lock).
        # "." is not allowed in panel names: no panel's client id can be this one.
        self._cmd_client: mqtt.Client = hubmqtt.new_client(f"yolo-hub.cmd.{self.panel_id}", login)
        self._cmd_client.on_connect = self._on_cmd_connect
        self._cmd_client.on_disconnect = self._on_cmd_disconnect
        self._cmd_client.on_connect_fail = self._on_cmd_connect_fail
        self._client.on_connect_fail = self._on_connect_fail
        #: Why the command connection is down, for the person who pressed a button.
        self._cmd_down = "not connected yet (is Mosquitto running?)"
        self._say = hubmqtt.SayOnce(log)
        self._cmd_client.on_message = self._on_cmd_message
        self._ticker = threading.Thread(target=self._tick, name="yolo-hub-acks", daemon=True)

    # -- life -------------------------------------------------------------------------------
    def start(self) -> None:
        # A persistent session: the broker queues log lines (QoS 1) while the hub is down.
        hubmqtt.connect(
            self._client, self.login, keepalive=5, clean_start=False, expiry_seconds=7 * 86400
        )
        # Commands expire in seconds: nothing to keep for them across a restart.
        hubmqtt.connect(self._cmd_client, self.login, keepalive=5, clean_start=True)
        self._ticker.start()

    def wait_connected(self, timeout: float = 10.0) -> bool:
        """Both connections up (the command one subscribed to the answers)."""
        deadline = time.monotonic() + timeout
        return self._connected.wait(timeout) and self._cmd_connected.wait(
            max(0.0, deadline - time.monotonic())
        )

    def close(self) -> None:
        """Say ``offline`` (robots release this panel's lock) and leave; keep the session."""
        self._closing.set()
        if self._ticker.is_alive():
            self._ticker.join(2.0)
        try:
            self._sync_logs()
            if self._connected.is_set():
                self._publish_acks()
                msg = self._client.publish(
                    panel_connection(self.panel_id), hubmqtt.dumps({"status": "offline"}), 1, True
                )
                msg.wait_for_publish(2.0)
            self._client.disconnect()
            self._cmd_client.disconnect()
        except Exception:
            log.debug("hub: error while leaving the broker", exc_info=True)
        self._client.loop_stop()
        self._cmd_client.loop_stop()
        self.store.close()

    # -- paho's thread --------------------------------------------------------------------------
    def _on_connect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        if rc.is_failure:
            self._say(
                f"the broker at {self.login.url} refused the hub: {rc} (is DIR/hub-login.toml "
                "this broker's?); retrying"
            )
            return
        self._say.reset()
        client.subscribe(
            [
                (f"{PREFIX}/+/connection", 1),
                (f"{PREFIX}/+/info", 1),
                (f"{PREFIX}/+/state", 0),
                (f"{PREFIX}/+/log", 1),
            ]
        )
        client.publish(
            panel_connection(self.panel_id),
            # log_batches: robots may send several records per log message.
            hubmqtt.dumps({"status": "online", "log_batches": True}),
            1,
            True,
        )
        with self._lock:
            self._dirty_acks.update(self._acks)
        self._connected.set()

    def _on_disconnect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        if self._connected.is_set() and getattr(rc, "is_failure", False):
            self._say(
                f"the hub lost the broker at {self.login.url}{hubmqtt.link_reason(rc)}; it "
                "reconnects on its own and the robots' log lines wait for it in the broker"
            )
        self._connected.clear()

    def _on_message(self, client: Any, userdata: Any, msg: Any) -> None:
        parts = msg.topic.split("/")
        if len(parts) < 4 or parts[2] in ("all", "group", "panels"):
            return
        robot, leaf = parts[2], "/".join(parts[3:])
        try:
            check_name(robot)
        except ValueError:
            return
        data = hubmqtt.loads(msg.payload)
        if not isinstance(data, dict):
            return
        now = self.monotonic()
        if leaf == "log":
            # The store has its own lock: a slow disk never holds up the robots' views
            # (nor a STOP ALL, which reads them to know whom it waits for).
            self._on_log(robot, data)
        with self._lock:
            view = self.robots.get(robot)
            if view is None:
                view = self.robots[robot] = RobotView(robot)
            if leaf == "connection":
                view.connection = str(data.get("status"))
            elif leaf == "info":
                view.info = data
            elif leaf == "state":
                view.state = data
                # A retained state may be old: it proves nothing about the robot now.
                view.state_at = now - self.lost_after - 1 if msg.retain else now
                if not msg.retain:
                    view.seen_at = now
            elif leaf == "log":
                view.seen_at = now

    def _on_log(self, robot: str, data: dict[str, Any]) -> None:
        """``{"session_id", "records": [...]}``, or one ``"record"`` (robots of 0.5.0)."""
        sid = data.get("session_id")
        records = data.get("records", [data.get("record")])
        if not isinstance(sid, str) or not isinstance(records, list):
            return
        try:
            check_name(sid, "session id")
        except ValueError:
            return
        for record in records:
            if isinstance(record, dict):
                self.store.add(robot, sid, record)
        with self._lock:
            self._unsynced.add((robot, sid))  # acknowledged once synced (_sync_logs)

    def _sync_logs(self) -> None:
        """Sync the files written since the last tick, then move their acks.

        One tick's files together: the first ``fsync`` commits the file system's journal
        with every file written before it, so those after it cost next to nothing. A sync
        per message instead (30 sessions ending at once: 30 journal commits, one after the
        other) made the robots' STOP answers wait (benchmarks/classroom.py, 30 robots: STOP
        ALL p99 212-214 ms, against 34-48 ms without syncs; 80 ms with this, under more load).
        """
        with self._lock:
            todo, self._unsynced = self._unsynced, set()
        acked = {key: self.store.acked(*key) for key in sorted(todo)}
        with self._lock:
            for (robot, sid), seq in acked.items():
                acks = self._acks.setdefault(robot, {})
                acks[sid] = seq
                if len(acks) > ACK_SESSIONS:
                    del acks[next(iter(acks))]
                self._dirty_acks.add(robot)

    # -- the command connection's thread ----------------------------------------------------
    def _on_cmd_connect(self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any) -> None:
        if rc.is_failure:  # the same login as the log connection's, which says so
            self._cmd_down = f"the broker refused the hub's login: {rc}"
            return
        # QoS 0, as the robots publish their answers: this connection's session is clean,
        # so an answer in flight when it drops is gone either way, and a PUBACK per answer
        # would only make the thirty answers of a STOP ALL wait longer behind each other.
        # A missing answer reads "no answer yet" on the panel, whose STOP ALL stays there.
        client.subscribe([(f"{PREFIX}/+/cmd/result", 0)])
        self._cmd_connected.set()

    def _on_cmd_disconnect(
        self, client: Any, userdata: Any, flags: Any, rc: Any, props: Any
    ) -> None:
        if self._cmd_connected.is_set():  # else the refusal above says more
            self._cmd_down = f"the connection dropped: {rc}; reconnecting"
        self._cmd_connected.clear()

    def _on_cmd_connect_fail(self, client: Any, userdata: Any) -> None:
        self._cmd_down = "cannot reach it (is Mosquitto running?)"

    def _on_connect_fail(self, client: Any, userdata: Any) -> None:
        self._say(f"the hub cannot reach the broker at {self.login.url}; retrying")

    def _on_cmd_message(self, client: Any, userdata: Any, msg: Any) -> None:
        now = self.monotonic()
        parts = msg.topic.split("/")
        if len(parts) != 5 or parts[3:] != ["cmd", "result"]:
            return
        data = hubmqtt.loads(msg.payload)
        if isinstance(data, dict):
            self._on_result(parts[2], data, now)

    def _on_result(self, robot: str, data: dict[str, Any], now: float) -> None:
        with self._cmd_lock:
            record = self.commands.get(str(data.get("cmd_id")))
            if record is None or robot in record.results:
                return
            if robot not in record.targets:
                # Any login may publish a result with any command's id: only the robots
                # the command went to can answer it (nobody else's "ok" ends a STOP ALL).
                log.warning(
                    "hub: %s answered command %s, which was not sent to it: ignored",
                    robot,
                    record.cmd_id,
                )
                return
            record.results[robot] = {
                "ok": bool(data.get("ok")),
                "error": data.get("error"),
                "latency_s": now - record.sent_at,
            }
            waiters = list(self._result_waiters)
        for waiter in waiters:
            waiter()

    def _tick(self) -> None:
        while not self._closing.wait(0.05):
            self._sync_logs()
            if self._connected.is_set():
                self._publish_acks()

    def _publish_acks(self) -> None:
        with self._lock:
            dirty, self._dirty_acks = self._dirty_acks, set()
            payloads = {r: dict(self._acks.get(r, {})) for r in dirty}
        for robot, acks in payloads.items():
            self._client.publish(
                f"{PREFIX}/{robot}/log/ack", hubmqtt.dumps({"acks": acks}), 1, True
            )

    # -- presence -------------------------------------------------------------------------------
    def _status(self, view: RobotView, now: float) -> str:
        if view.connection == "online":
            fresh = view.state_at is not None and now - view.state_at < self.lost_after
            return "online" if fresh else "lost"
        return "lost" if view.connection == "lost" else "offline"

    def robots_list(self) -> list[dict[str, Any]]:
        """``GET /api/robots``: every robot the hub has heard of, by name."""
        now = self.monotonic()
        out = []
        with self._lock:
            for name in sorted(self.robots):
                v = self.robots[name]
                counts = self.store.counts.get(name)
                status = self._status(v, now)
                session_status = v.state.get("status")
                if status != "online" and session_status == "running":
                    # Its last word said running, but it is gone: nobody knows any more.
                    session_status = "unknown"
                live = status == "online" and session_status == "running"
                st, info = v.state, v.info
                out.append(
                    {
                        "name": name,
                        "status": status,
                        "last_seen_s": None if v.seen_at is None else round(now - v.seen_at, 3),
                        "character": _text(st.get("character")) or _text(info.get("character")),
                        "phase": _text(st.get("phase")),
                        # Only a running session of a robot that is there can be held.
                        "touched": live and bool(st.get("touched")),
                        "session_id": _text(st.get("session_id")),
                        "session_status": _text(session_status),
                        "end_reason": _text(st.get("end_reason")),
                        "paused": bool(st.get("paused")),
                        "behavior": _text(st.get("behavior")),
                        "doing": _dict(st.get("doing")) if live else None,
                        "light": _light(st.get("light")),
                        "lock": _text(st.get("lock")),
                        "color": _color(info.get("color")),
                        "characters": _texts(info.get("characters")),
                        "groups": _texts(info.get("groups")),
                        "simulated": bool(info.get("simulated")),
                        "version": _text(info.get("version")),
                        "panel_url": _web_url(v.info.get("panel_url")),
                        "log": {
                            "lines": counts.lines if counts else 0,
                            "duplicates": counts.duplicates if counts else 0,
                            "error": counts.error if counts else None,
                        },
                    }
                )
        return out

    # -- commands -------------------------------------------------------------------------------
    def send(
        self,
        cmd: str,
        *,
        robot: str | None = None,
        group: str | None = None,
        expiry: int = CMD_EXPIRY,
        **args: Any,
    ) -> CommandRecord:
        """Send ``cmd`` to one robot, a group, or (neither) every robot.

        Refused (`HubNotConnected`) while the command connection is down: paho
        would queue it and send it on reconnecting with a fresh expiry, so a START pressed
        during an outage would fire whenever the link came back.
        """
        if not self._cmd_connected.is_set():
            raise HubNotConnected(
                f"the hub is not connected to the broker at {self.login.url} "
                f"({self._cmd_down}): nothing was sent"
            )
        if robot is not None:
            topic = f"{PREFIX}/{check_name(robot)}/cmd"
            targets: tuple[str, ...] = (robot,)
        elif group is not None:
            topic = group_cmd(check_name(group, "group name"))
            with self._lock:
                targets = tuple(
                    n for n, v in self.robots.items() if group in (v.info.get("groups") or [])
                )
        else:
            topic = ALL_CMD
            with self._lock:
                targets = tuple(
                    n
                    for n, v in self.robots.items()
                    if self._status(v, self.monotonic()) != "offline"
                )
        cmd_id = uuid.uuid4().hex[:12]
        record = CommandRecord(cmd_id, cmd, self.monotonic(), targets)
        with self._cmd_lock:
            self.commands[cmd_id] = record
            if len(self.commands) > 1000:
                del self.commands[next(iter(self.commands))]
        body = {"cmd_id": cmd_id, "cmd": cmd, "panel": self.panel_id, **args}
        # A STOP at QoS 1: if the link drops before the broker has it, paho sends it again
        # on reconnecting, and a late STOP is still right. Anything else at QoS 0: sent
        # again on reconnecting (with a fresh expiry) it would start a robot whenever the
        # link came back; lost, it has no answer and the panel says so.
        qos = 1 if cmd == "stop" else 0
        record.sent_at = self.monotonic()
        self._cmd_client.publish(topic, hubmqtt.dumps(body), qos, False, hubmqtt.expiry(expiry))
        return record

    def stop_all(self) -> CommandRecord:
        return self.send("stop", expiry=10)

    def when_answered(
        self, record: CommandRecord, callback: Callable[[], None]
    ) -> Callable[[], None]:
        """Call ``callback`` once every target answered (now, or from the command
        connection's thread: it must return at once); returns what cancels it."""
        fired = threading.Event()

        def check() -> None:
            if not fired.is_set() and all(t in record.results for t in record.targets):
                fired.set()
                callback()

        self._result_waiters.append(check)
        check()

        def cancel() -> None:
            with contextlib.suppress(ValueError):
                self._result_waiters.remove(check)

        return cancel

    def wait_results(self, record: CommandRecord, timeout: float = 5.0) -> bool:
        """Wait until every target answered (tests, scripts)."""
        done = threading.Event()
        cancel = self.when_answered(record, done.set)
        try:
            return done.wait(timeout)
        finally:
            cancel()

    # -- logs -----------------------------------------------------------------------------------
    def log_path(self, robot: str, session_id: str) -> Path:
        check_name(robot)
        check_name(session_id, "session id")
        return self.store.path_of(robot, session_id)
