"""How to start Debian's headless chromium for the panel's browser tests and benchmarks.

One place for the flags: without the background-networking ones chromium keeps trying to
reach the network, which this machine and CI refuse.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["CHROMIUM", "CHROMIUM_ARGS"]

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
