"""paho-mqtt (>= 2, MQTT 5) clients as the hub and the robots use them.

Imported only by the hub and by a robot that joins one: paho is an extra
(``pip install 'yolo-robot[hub]'``), never loaded by the engine.

Every client sets TCP_NODELAY on its socket as soon as paho opens it (``on_socket_open``):
without it small messages wait for Nagle's algorithm and a robot → panel message took
tens of milliseconds on loopback instead of about one.
"""

from __future__ import annotations

import json
import logging
import socket
from typing import TYPE_CHECKING, Any

from yolo_robot.hub.broker import HubLogin, parse_url
from yolo_robot.hub.topics import HubError

if TYPE_CHECKING:
    import paho.mqtt.client as mqtt
    from paho.mqtt.properties import Properties

__all__ = [
    "SayOnce",
    "dumps",
    "expiry",
    "link_reason",
    "loads",
    "new_client",
    "paho",
    "session_expiry",
]


def paho() -> Any:
    """The ``paho.mqtt.client`` module, or a clear error saying how to install it."""
    try:
        from paho.mqtt import client
    except ImportError:
        raise HubError(
            "the hub needs paho-mqtt >= 2: pip install 'yolo-robot[hub]' "
            "(Debian's python3-paho-mqtt is 1.6, too old)"
        ) from None
    if not hasattr(client, "CallbackAPIVersion"):
        raise HubError("paho-mqtt is older than 2.0: pip install --upgrade 'paho-mqtt>=2'")
    return client


#: paho's own messages. It is given a logger for one reason: with ``suppress_exceptions`` a
#: callback that raises is reported only there. Its link errors ("failed to receive on
#: socket" from every client at each broker restart) are dropped: the hub and the robots
#: say once, in their own words, when and why the link is down.
PAHO_LOG = logging.getLogger("yolo_robot.hub.paho")
_LINK_NOISE = ("failed to receive on socket", "timeout on socket", "Client is not connected")


def _not_link_noise(record: logging.LogRecord) -> bool:
    return not (isinstance(record.msg, str) and record.msg.startswith(_LINK_NOISE))


PAHO_LOG.addFilter(_not_link_noise)


class SayOnce:
    """Warn about the link once per reason: paho retries every second or so, and a
    person reads the first warning, not the fortieth. ``reset`` once the link is up."""

    def __init__(self, logger: logging.Logger) -> None:
        self._log = logger
        self._last = ""

    def __call__(self, message: str) -> None:
        if message != self._last:
            self._last = message
            self._log.warning("%s", message)

    def reset(self) -> None:
        self._last = ""


def link_reason(rc: Any) -> str:
    """`` (REASON)`` for a message about a dropped link; nothing for paho's "Unspecified
    error", which is all it says of a connection that simply ended."""
    text = str(rc)
    return "" if not text or text == "Unspecified error" else f" ({text})"


def _properties(packet: str, **values: int) -> Properties:
    from paho.mqtt.packettypes import PacketTypes
    from paho.mqtt.properties import Properties

    props = Properties(getattr(PacketTypes, packet))  # type: ignore[no-untyped-call]
    for name, value in values.items():
        setattr(props, name, value)
    return props


def expiry(seconds: int) -> Properties:
    """PUBLISH properties with an MQTT 5 message expiry: a queued command dies in time."""
    return _properties("PUBLISH", MessageExpiryInterval=seconds)


def session_expiry(seconds: int) -> Properties:
    """CONNECT properties asking the broker to keep this client's session that long."""
    return _properties("CONNECT", SessionExpiryInterval=seconds)


def _nodelay(client: Any, userdata: Any, sock: Any) -> None:
    if isinstance(sock, socket.socket) and sock.family in (socket.AF_INET, socket.AF_INET6):
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)


def new_client(
    client_id: str,
    login: HubLogin,
    *,
    will: tuple[str, bytes] | None = None,
) -> mqtt.Client:
    """A paho client (callback API 2, MQTT 5) with the login, TCP_NODELAY and a last will.

    The caller sets its callbacks and then calls `connect`.
    """
    m = paho()
    client: mqtt.Client = m.Client(
        callback_api_version=m.CallbackAPIVersion.VERSION2,
        client_id=client_id,
        protocol=m.MQTTv5,
        reconnect_on_failure=True,
    )
    client.username_pw_set(login.robot, login.password)
    client.on_socket_open = _nodelay
    # A callback that raises must not end paho's thread: that would silently stop the
    # hub's presence and logs (or a robot's commands), and a QoS 1 message left without
    # its PUBACK would come back at every start. paho logs it and goes on.
    client.suppress_exceptions = True
    client.enable_logger(PAHO_LOG)
    client.reconnect_delay_set(min_delay=1, max_delay=5)
    client.max_inflight_messages_set(100)
    if will is not None:
        client.will_set(will[0], will[1], qos=1, retain=True)
    if parse_url(login.url).tls:
        client.tls_set(ca_certs=login.ca)
    return client


def connect(
    client: mqtt.Client,
    login: HubLogin,
    *,
    keepalive: int = 5,
    clean_start: bool = True,
    expiry_seconds: int = 0,
) -> None:
    """Connect in the background and keep reconnecting (paho's own loop thread)."""
    url = parse_url(login.url)
    client.connect_async(
        url.host,
        url.port,
        keepalive=keepalive,
        clean_start=clean_start,
        properties=session_expiry(expiry_seconds) if expiry_seconds else None,
    )
    client.loop_start()


def dumps(value: Any) -> bytes:
    return json.dumps(value, ensure_ascii=False, separators=(",", ":")).encode("utf-8")


def loads(payload: bytes) -> Any:
    """JSON of a payload, or None when it is not JSON (a foreign or broken message).

    Also None for JSON nested too deep for the parser (RecursionError): any login may
    publish on its own topics, and a payload must never end the thread that reads it.
    """
    try:
        return json.loads(payload.decode("utf-8"))
    except (ValueError, RecursionError):  # UnicodeDecodeError, JSONDecodeError are ValueErrors
        return None
