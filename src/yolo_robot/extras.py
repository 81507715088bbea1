"""Which optional extra installs which library, declared once: a command that needs an
extra that is not installed says which one instead of ending in a traceback.

Heavy and hardware libraries are imported lazily, where they are used; when one is
missing, its ``ModuleNotFoundError`` reaches the ``yolo-robot`` command, which turns it
into one line with `missing_extra` ("... pip install 'yolo-robot[research]'").
The table is tested against ``pyproject.toml``'s optional dependencies.
"""

from __future__ import annotations

from yolo_robot.errors import MissingExtraError

__all__ = ["EXTRA_LIBRARIES", "missing_extra"]

#: (top-level module, the distribution pip installs, the extra that brings it).
EXTRA_LIBRARIES: tuple[tuple[str, str, str], ...] = (
    ("starlette", "starlette", "web"),
    ("uvicorn", "uvicorn", "web"),
    ("websockets", "websockets", "web"),
    ("paho", "paho-mqtt", "hub"),
    ("sklearn", "scikit-learn", "train"),
    ("mkdocs", "mkdocs", "docs"),
    ("matplotlib", "matplotlib", "research"),
    ("pandas", "pandas", "research"),
    ("pympi", "pympi-ling", "research"),
    ("bids_validator", "bids-validator", "research"),
    ("gpiozero", "gpiozero", "pi"),
    ("evdev", "evdev", "pi"),
    ("neopixel", "adafruit-circuitpython-neopixel", "pi"),
    ("neopixel_spi", "adafruit-circuitpython-neopixel-spi", "pi"),
    ("board", "Adafruit-Blinka", "pi"),
)


def missing_extra(exc: ImportError) -> MissingExtraError | None:
    """The error to show for a missing optional library (None: not one of ours)."""
    top = (exc.name or "").split(".")[0]
    for module, distribution, extra in EXTRA_LIBRARIES:
        if module == top:
            return MissingExtraError(
                f"this needs {distribution}, which is not installed: it comes with the "
                f"'{extra}' extra, pip install 'yolo-robot[{extra}]'"
            )
    return None
