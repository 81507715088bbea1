"""Which hosts are this machine only: the one rule the panel, the hub and its CLI share.

On loopback the panel and the hub need no token (only this machine reaches them) and a
hub's login that points there reaches no real robot; anything else is the network.
"""

from __future__ import annotations

import ipaddress

__all__ = ["LOOPBACK_HOSTS", "is_loopback"]

#: The Host names a page served on loopback is reached by (the others are refused: a
#: DNS-rebinding page cannot reach the panel).
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a name or an address, IPv6 with or without brackets) is this
    machine only.

    Args:
        host: ``localhost``, an IPv4 or IPv6 address (``[::1]`` too), or any other name
            (never loopback: a name is not resolved).
    """
    host = host.strip().lower()
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False
