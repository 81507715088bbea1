"""Research-grade sessions: study metadata, video sync, exports, reports, replay.

Nothing outside this package imports it; the heavy libraries it uses (pympi-ling for ELAN,
matplotlib for reports; the ``research`` extra) are imported only inside the functions
that need them, so the robot itself stays light.
"""

from __future__ import annotations

__all__: list[str] = []
