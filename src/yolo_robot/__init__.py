"""yolo-robot: the mind, simulator and drivers of YOLO, a creativity-stimulating toy robot."""

from __future__ import annotations

__version__ = "0.5.0"
