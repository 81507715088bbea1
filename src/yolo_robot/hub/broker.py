"""Mosquitto for the hub: its generated config, the robots' logins, and the child process.

The hub writes everything Mosquitto reads into ``DIR/broker/`` and starts it with that
config only (never the system's ``/etc/mosquitto``), so a classroom laptop needs nothing
but the Debian package. Passwords are stored as Mosquitto 2's own PBKDF2-SHA512 hashes,
written here with ``hashlib`` (byte-identical to ``mosquitto_passwd``), so that
``hub add-robot`` works on a machine without Mosquitto, too.
"""

from __future__ import annotations

import base64
import contextlib
import hashlib
import os
import pwd
import secrets
import shutil
import signal
import socket
import subprocess
import time
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlsplit

from yolo_robot.hub.topics import PREFIX, HubError, check_name
from yolo_robot.net import is_loopback

__all__ = [
    "DEFAULT_MQTT_PORT",
    "HUB_USER",
    "ROBOT_LOGIN_PATH",
    "Broker",
    "BrokerSettings",
    "HubFolderLock",
    "HubLogin",
    "LoginLock",
    "MqttUrl",
    "acl_text",
    "add_robot",
    "find_mosquitto",
    "hub_login",
    "lan_address",
    "load_login",
    "mosquitto_conf",
    "parse_url",
    "password_hash",
    "robots_url",
]

DEFAULT_MQTT_PORT = 1883
#: The hub's own broker login (it may read and write every ``yolo/`` topic).
HUB_USER = "hub"
INSTALL_HINT = (
    "Mosquitto is not installed. On Debian or Raspberry Pi OS: `sudo apt-get install "
    "mosquitto` (the hub starts its own with its own config; the system service may stay "
    "off: `sudo systemctl disable --now mosquitto`). Or use an existing broker with "
    "--broker mqtt://HOST:PORT."
)


@dataclass(frozen=True)
class MqttUrl:
    host: str
    port: int
    tls: bool = False

    def __str__(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{'mqtts' if self.tls else 'mqtt'}://{host}:{self.port}"


def parse_url(url: str) -> MqttUrl:
    """``mqtt://HOST[:PORT]`` or ``mqtts://HOST[:PORT]`` (TLS), with a clear error."""
    parts = urlsplit(url)
    if parts.scheme not in ("mqtt", "mqtts") or not parts.hostname:
        raise HubError(f"broker URL {url!r}: expected mqtt://HOST:PORT or mqtts://HOST:PORT")
    try:
        port = parts.port
    except ValueError:
        raise HubError(f"broker URL {url!r}: the port is not a number 1-65535") from None
    tls = parts.scheme == "mqtts"
    return MqttUrl(parts.hostname, port or (8883 if tls else DEFAULT_MQTT_PORT), tls)


# -- logins ---------------------------------------------------------------------------------
def password_hash(password: str, *, salt: bytes | None = None, iterations: int = 101) -> str:
    """Mosquitto 2's ``$7$`` password hash (PBKDF2-SHA512), as ``mosquitto_passwd`` writes."""
    salt = salt if salt is not None else secrets.token_bytes(12)
    digest = hashlib.pbkdf2_hmac("sha512", password.encode("utf-8"), salt, iterations, 64)
    b64 = base64.b64encode
    return f"$7${iterations}${b64(salt).decode()}${b64(digest).decode()}"


@dataclass(frozen=True)
class HubLogin:
    """What a client needs to join: where, as whom. ``robot`` is the MQTT user name."""

    url: str
    robot: str
    password: str
    source: str = "<login>"
    #: For ``mqtts://``: the CA certificate (PEM) to trust; None: the system's CAs.
    ca: str | None = None


def load_login(path: str | Path) -> HubLogin:
    """A credentials file written by ``yolo-robot hub add-robot`` (or the hub's own)."""
    from yolo_robot.checks import Invalid, parse_toml, read_text

    p = Path(path)
    try:
        data = parse_toml(read_text(p, 64 * 1024))  # a binary or huge file: said, not raised
    except Invalid as exc:
        raise HubError(f"{p}: cannot read the hub credentials: {exc}") from None
    table = data.get("hub")
    if not isinstance(table, dict):
        raise HubError(f"{p}: no [hub] table (write it with `yolo-robot hub add-robot NAME`)")
    problems = [
        f"hub.{key}: missing or not a string"
        for key in ("url", "robot", "password")
        if not isinstance(table.get(key), str) or not table.get(key)
    ]
    if problems:
        raise HubError(f"{p}: " + "; ".join(problems))
    parse_url(table["url"])
    user = table["robot"]
    if user != HUB_USER:
        check_name(user)
    ca = table.get("ca")
    if ca is not None and not isinstance(ca, str):
        raise HubError(f"{p}: hub.ca: must be the path of a PEM file")
    if ca is not None and not Path(ca).is_absolute():
        ca = str(p.parent / ca)
    return HubLogin(table["url"], user, table["password"], str(p), ca)


def _write_private(path: Path, text: str) -> None:
    """Write a secret file readable by its owner only, replacing any old one atomically."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def _login_toml(login: HubLogin, note: str, extra: str = "") -> str:
    return (
        f"# {note}\n[hub]\n"
        f'url = "{login.url}"\nrobot = "{login.robot}"\npassword = "{login.password}"\n' + extra
    )


#: Where a robot keeps its login; ``hub add-robot`` and the docs say the same path.
ROBOT_LOGIN_PATH = "/etc/yolo-robot/hub.toml"
ALL_INTERFACES = ("0.0.0.0", "::", "")


def lan_address() -> str | None:
    """This machine's primary non-loopback address, found without sending any packet.

    ``connect()`` on a UDP socket only asks the kernel for a route (nothing goes out);
    the socket's own address is then the one robots on the network reach. Failing that
    (no default route), any non-loopback address the host name resolves to.
    """
    with contextlib.suppress(OSError), socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.connect(("10.254.254.254", 9))  # UDP: no traffic, only a route lookup
        host = str(s.getsockname()[0])
        if host and not is_loopback(host) and host != "0.0.0.0":
            return host
    with contextlib.suppress(OSError):
        for *_, addr in socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET):
            host = str(addr[0])
            if not is_loopback(host):
                return host
    return None


def robots_url(data: Path) -> str:
    """The broker URL a new robot login gets by default: what the running hub wrote.

    A hub whose broker listens on every interface writes the laptop's network address
    (a robot told ``127.0.0.1`` would connect to itself); when it found none, it wrote
    an empty ``robots_url`` and this asks for ``--url``.
    """
    path = data / "hub-login.toml"
    if not path.exists():
        return f"mqtt://127.0.0.1:{DEFAULT_MQTT_PORT}"
    login = load_login(path)
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))["hub"]
    except (OSError, tomllib.TOMLDecodeError, KeyError):
        table = {}
    url = table.get("robots_url", login.url)
    if not isinstance(url, str) or not url:
        raise HubError(
            f"{path}: the hub's broker listens on every interface but this machine's "
            "network address was not found: give the address robots reach it at, "
            "e.g. --url mqtt://192.168.1.10:1883"
        )
    return url


def _passwd_entries(passwd: Path) -> dict[str, str]:
    out: dict[str, str] = {}
    if passwd.exists():
        for line in passwd.read_text(encoding="utf-8").splitlines():
            user, sep, hashed = line.partition(":")
            if sep and user:
                out[user] = hashed
    return out


def _set_password(data: Path, user: str, password: str) -> None:
    passwd = data / "broker" / "passwd"
    entries = _passwd_entries(passwd)
    entries[user] = password_hash(password)
    _write_private(passwd, "".join(f"{u}:{h}\n" for u, h in sorted(entries.items())))
    _write_private(data / "broker" / "acl", acl_text(tuple(entries)))


def acl_text(robots: list[str] | tuple[str, ...] = ()) -> str:
    """The broker's ACL: the hub reads and writes ``yolo/``; a robot only its own topics.

    Each robot gets its own section: it may write its presence, info, state, log and
    command results, and read its commands, its log acknowledgements, the commands to
    every robot or a group, and the panels' presence. Nothing else, so a robot can never
    pose as another.
    """
    lines = [
        "# written by yolo-robot hub; regenerated on every add-robot",
        f"user {HUB_USER}",
        f"topic readwrite {PREFIX}/#",
    ]
    for name in sorted(set(robots) - {HUB_USER}):
        mine = f"{PREFIX}/{name}"
        lines += [
            "",
            f"user {name}",
            *(
                f"topic write {mine}/{leaf}"
                for leaf in ("connection", "info", "state", "log", "cmd/result")
            ),
            f"topic read {mine}/cmd",
            f"topic read {mine}/log/ack",
            f"topic read {PREFIX}/all/cmd",
            f"topic read {PREFIX}/group/+/cmd",
            f"topic read {PREFIX}/panels/+/connection",
        ]
    return "\n".join([*lines, ""])


class _FileLock:
    """An advisory ``flock`` held through an open descriptor: it goes with the process,
    so a killed one leaves none."""

    _fd: int | None = None

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the last descriptor drops the flock
            self._fd = None


class HubFolderLock(_FileLock):
    """One running hub per folder (``DIR/hub.lock``, an advisory ``flock``).

    A second ``yolo-robot hub`` on the same folder would end the first one's Mosquitto
    (taken for an orphan), and the two would then throw each other off the broker with
    the same client ids.
    """

    def __init__(self, data: Path) -> None:
        self.path = data / "hub.lock"

    def acquire(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o600)
        if not _flock(fd):
            other = os.read(fd, 32).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise HubError(
                f"a hub already runs on {self.path.parent} (pid {other}): use its page, stop "
                "it first, or give this one another --data folder"
            )
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd


class LoginLock(_FileLock):
    """One process per robot login on a machine (an advisory ``flock`` on the login file).

    Two processes with one login are one MQTT client id: the broker drops the older at
    every connect and they throw each other off about once a second (a second ``fleet
    simulate`` on a folder, or ``run`` beside the robot's service). Only reading the file
    is needed, so a login in ``/etc`` that the service reads works too.
    """

    def __init__(self, path: str | Path, robot: str) -> None:
        self.path = Path(path)
        self.robot = robot

    def acquire(self) -> None:
        fd = os.open(self.path, os.O_RDONLY)
        if not _flock(fd):
            os.close(fd)
            raise HubError(
                f"robot {self.robot} already plays with {self.path} on this machine (another "
                "`fleet simulate` on this folder, or the robot's service?): stop that one first"
            )
        self._fd = fd

    def taken(self) -> bool:
        """Whether another process holds it now (for a check before starting)."""
        try:
            self.acquire()
        except HubError:
            return True
        self.release()
        return False


def _flock(fd: int) -> bool:
    """Take an exclusive advisory lock on ``fd`` if no other process holds one."""
    import fcntl

    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    return True


def hub_login(data: Path, url: str, robots: str | None = None) -> HubLogin:
    """The hub's own login (made on first use), pointing at ``url``.

    ``robots``: the URL robots are given by ``add-robot`` (default ``url``; ``""``: none
    known, so ``add-robot`` asks for ``--url``).
    """
    path = data / "hub-login.toml"
    if path.exists() and HUB_USER in _passwd_entries(data / "broker" / "passwd"):
        old = load_login(path)
        login = HubLogin(url, HUB_USER, old.password, str(path))
    else:
        login = HubLogin(url, HUB_USER, secrets.token_urlsafe(18), str(path))
        _set_password(data, HUB_USER, login.password)
    robots = url if robots is None else robots
    extra = f'# what `hub add-robot` gives robots by default\nrobots_url = "{robots}"\n'
    _write_private(path, _login_toml(login, "the hub's own broker login: keep it private", extra))
    return login


def add_robot(data: Path, name: str, url: str, *, reset: bool = False) -> Path:
    """A new robot login: password hash + ACL for the broker, a credentials file to copy.

    Returns the credentials file (``DIR/robots/NAME.toml``). A robot that already has a
    login keeps it unless ``reset`` (a new password; the old one stops working).
    """
    check_name(name)
    parse_url(url)
    if name in _passwd_entries(data / "broker" / "passwd") and not reset:
        raise HubError(
            f"robot {name!r} already has a login ({data / 'robots' / (name + '.toml')}); "
            "use --reset to issue a new password"
        )
    login = HubLogin(url, name, secrets.token_urlsafe(18))
    _set_password(data, name, login.password)
    path = data / "robots" / f"{name}.toml"
    _write_private(
        path,
        _login_toml(
            login,
            f"yolo-robot hub login of robot {name}: copy it onto the robot "
            f"(e.g. {ROBOT_LOGIN_PATH}) and keep it private",
        ),
    )
    _reload_running_broker(data)
    return path


def _reload_running_broker(data: Path) -> None:
    """Tell a running hub's Mosquitto to re-read its password and ACL files (SIGHUP)."""
    pid_file = data / "broker" / "mosquitto.pid"
    try:
        pid = int(pid_file.read_text().strip())
    except (OSError, ValueError):
        return
    with contextlib.suppress(OSError):
        if _is_mosquitto(pid):
            os.kill(pid, signal.SIGHUP)


def _is_zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return True


def _is_mosquitto(pid: int) -> bool:
    try:
        return "mosquitto" in Path(f"/proc/{pid}/comm").read_text()
    except OSError:
        return False


# -- the broker -------------------------------------------------------------------------------
@dataclass(frozen=True)
class BrokerSettings:
    """What the generated ``mosquitto.conf`` says (docs/classroom.md explains each)."""

    port: int = DEFAULT_MQTT_PORT
    #: Loopback by default: pass the laptop's address (or 0.0.0.0) for real robots.
    bind: str = "127.0.0.1"
    #: Persistent-session queue per client: far above a class's log backlog; the
    #: default 1000 drops the newest messages silently.
    max_queued_messages: int = 200_000
    #: Seconds between saves of the in-memory store (time-based, not per change).
    autosave_interval: int = 2
    #: Optional TLS listener (certificate and key files in PEM).
    tls_port: int | None = None
    tls_cert: str | None = None
    tls_key: str | None = None


def mosquitto_conf(data: Path, settings: BrokerSettings) -> str:
    broker = (data / "broker").resolve()
    lines = [
        "# written by yolo-robot hub at every start: edits are overwritten",
        "per_listener_settings false",
        "allow_anonymous false",
        f"password_file {broker / 'passwd'}",
        f"acl_file {broker / 'acl'}",
        f"pid_file {broker / 'mosquitto.pid'}",
        # Keep the rights of whoever started the hub (as root Mosquitto would switch to
        # the 'mosquitto' user, which cannot read the hub's private files).
        f"user {pwd.getpwuid(os.getuid()).pw_name}",
        f"listener {settings.port} {settings.bind}",
        "protocol mqtt",
    ]
    if settings.tls_port is not None:
        if not (settings.tls_cert and settings.tls_key):
            raise HubError("a TLS listener needs both --tls-cert and --tls-key")
        lines += [
            f"listener {settings.tls_port} {settings.bind}",
            "protocol mqtt",
            f"certfile {Path(settings.tls_cert).resolve()}",
            f"keyfile {Path(settings.tls_key).resolve()}",
            "tls_version tlsv1.2",
        ]
    lines += [
        "set_tcp_nodelay true",
        "persistence true",
        f"persistence_location {broker}{os.sep}",
        "persistence_file mosquitto.db",
        f"autosave_interval {settings.autosave_interval}",
        "autosave_on_changes false",
        f"max_queued_messages {settings.max_queued_messages}",
        "max_queued_bytes 0",
        "max_inflight_messages 100",
        "persistent_client_expiration 14d",
        "max_keepalive 60",
        f"log_dest file {broker / 'mosquitto.log'}",
        "log_type error",
        "log_type warning",
        "log_type notice",
        "log_type information",
        "log_timestamp_format %Y-%m-%dT%H:%M:%S",
        "",
    ]
    return "\n".join(lines)


def find_mosquitto() -> str:
    """The ``mosquitto`` executable (Debian puts it in /usr/sbin, often not on PATH)."""
    found = shutil.which("mosquitto") or shutil.which("mosquitto", path="/usr/sbin:/sbin")
    if found is None:
        raise HubError(INSTALL_HINT)
    return found


def _port_open(host: str, port: int) -> bool:
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
        s.settimeout(0.2)
        return s.connect_ex((host, port)) == 0


class Broker:
    """A Mosquitto child process with the hub's generated config; ``stop()`` ends it."""

    def __init__(self, data: Path, settings: BrokerSettings | None = None) -> None:
        self.data = Path(data)
        self.settings = settings or BrokerSettings()
        self.conf = self.data / "broker" / "mosquitto.conf"
        self.process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        """Where the hub itself connects (loopback when the broker listens everywhere)."""
        host = "127.0.0.1" if self.settings.bind in ALL_INTERFACES else self.settings.bind
        return str(MqttUrl(host, self.settings.port))

    def robots_url(self, find_address: Callable[[], str | None] | None = None) -> str:
        """Where robots on the network connect; ``""`` when no address was found.

        Bound to every interface: this machine's network address. Bound to loopback:
        loopback (only robots simulated on this machine can join anyway).
        """
        if self.settings.bind not in ALL_INTERFACES:
            return self.url
        host = (find_address or lan_address)()
        return str(MqttUrl(host, self.settings.port)) if host else ""

    def start(self, timeout: float = 10.0) -> None:
        exe = find_mosquitto()
        (self.data / "broker").mkdir(parents=True, exist_ok=True)
        if not (self.data / "broker" / "passwd").exists():
            _write_private(self.data / "broker" / "passwd", "")  # no login yet: nobody
        users = tuple(_passwd_entries(self.data / "broker" / "passwd"))
        _write_private(self.data / "broker" / "acl", acl_text(users))
        self.conf.write_text(mosquitto_conf(self.data, self.settings), encoding="utf-8")
        self._stop_orphan()
        host = self.url.split("://", 1)[1].rsplit(":", 1)[0].strip("[]")
        if _port_open(host, self.settings.port):
            raise HubError(
                f"port {self.settings.port} on {host} is already taken (the system's "
                "Mosquitto service? `sudo systemctl disable --now mosquitto`, or choose "
                "another with --mqtt-port)"
            )
        self.process = subprocess.Popen(
            [exe, "-c", str(self.conf)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            start_new_session=True,  # a Ctrl-C in the terminal reaches the hub, not it
        )
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                err = (
                    self.process.stderr.read().decode(errors="replace")
                    if self.process.stderr
                    else ""
                )
                self.process = None
                tail = self._log_tail()
                raise HubError(
                    f"mosquitto did not start ({self.conf}): {(err + tail).strip()[-800:]}"
                )
            if _port_open(host, self.settings.port):
                return
            time.sleep(0.05)
        self.stop()
        raise HubError(f"mosquitto did not open port {self.settings.port} within {timeout:g} s")

    def _stop_orphan(self, timeout: float = 5.0) -> None:
        """End a Mosquitto left running with *this* config by a hub that was killed.

        Only a process whose command line names this very config file is touched.
        """
        try:
            pid = int((self.data / "broker" / "mosquitto.pid").read_text().strip())
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except (OSError, ValueError):
            return
        if str(self.conf).encode() not in cmdline or not _is_mosquitto(pid):
            return
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGTERM)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and Path(f"/proc/{pid}").exists():
            if _is_zombie(pid):
                return
            time.sleep(0.05)

    def _log_tail(self) -> str:
        log = self.data / "broker" / "mosquitto.log"
        try:
            return "\n".join(log.read_text(errors="replace").splitlines()[-5:])
        except OSError:
            return ""

    @property
    def pid(self) -> int | None:
        return self.process.pid if self.process is not None else None

    def stop(self, timeout: float = 5.0) -> None:
        """SIGTERM (Mosquitto saves its store), then SIGKILL if it does not go."""
        p, self.process = self.process, None
        if p is None or p.poll() is not None:
            return
        p.terminate()
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout)
        if p.stderr is not None:
            p.stderr.close()

    def kill(self) -> None:
        """SIGKILL: a crash (benchmarks)."""
        p, self.process = self.process, None
        if p is not None and p.poll() is None:
            p.kill()
            p.wait(5.0)
        if p is not None and p.stderr is not None:
            p.stderr.close()
