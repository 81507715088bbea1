"""The project's recogniser: path features + a numpy tree ensemble, saved as one ``.npz``.

Optionally (format 2) a second member: MiniRocket-style convolutional features of the
resampled path and a linear head (`yolo_robot.shapes.rocket`); the answer is then the
weighted mean of both members' class probabilities. The head is the cheaper member (about a
third of the time), so it runs first and, when it is sure (its best class ahead of the next
by at least ``rocket_margin``), it answers alone and the path features are never computed.
Format 1 files (forest only) still load.

A model file holds the forest's node table, the class names, the feature names it was
trained with (checked on load, so a model from another feature set is refused rather than
silently wrong), the confidence threshold and a short JSON description of how it was made.
"""

from __future__ import annotations

import copy
import hashlib
import io
import json
import logging
import math
import os
import re
import zipfile
import zlib
from collections.abc import Sequence
from importlib import resources
from typing import Any

import numpy as np

from yolo_robot.checks import Invalid, number, parse_json, read_bytes, show
from yolo_robot.errors import ModelError
from yolo_robot.shapes.base import UNKNOWN, Point, Recognition
from yolo_robot.shapes.features import FEATURE_NAMES, features_of_resampled, prepare
from yolo_robot.shapes.forest import Forest
from yolo_robot.shapes.geometry import Array
from yolo_robot.shapes.rocket import CHANNELS, RocketHead, channels
from yolo_robot.vocab import Shape

__all__ = [
    "DATA_SHA256",
    "DEFAULT_MODEL",
    "DEFAULT_ROCKET_MARGIN",
    "DEFAULT_THRESHOLD",
    "SHIPPED_MODELS",
    "ForestRecognizer",
    "ModelError",
    "load_recognizer",
]

#: File name of the model shipped in the package (``yolo_robot/shapes/models/``).
DEFAULT_MODEL = "default.npz"

#: The shipped models by name (docs/shapes.md, "Two shipped models"): ``gesture``, trained
#: on synthetic traces of all seven shapes, for the simulator and the web panel, where a
#: hand draws; ``robot``, trained on the real robot's dev traces (the five shapes they
#: hold), for the Pi body, whose optical sensor on a floor sees what those traces saw.
SHIPPED_MODELS = {"gesture": DEFAULT_MODEL, "robot": "robot.npz"}

#: Below this probability of the best class the recogniser says Shape.NONE.
DEFAULT_THRESHOLD = 0.3

#: The rocket head answers alone when its best class leads the next by this much: on the
#: 213 development traces the blend then disagreed with it once, and the head was right
#: (docs/shapes.md, "How it works").
DEFAULT_ROCKET_MARGIN = 0.5

#: The model info's list of the SHA-256 of each training file (``trained_on``).
DATA_SHA256 = "data_sha256"

_FORMAT = "yolo-shapes-forest/1"  # forest only
_FORMAT2 = "yolo-shapes-forest/2"  # forest + optional rocket head
_FORMATS = (_FORMAT, _FORMAT2)

log = logging.getLogger(__name__)


class ForestRecognizer:
    """Recogniser: `path_features` → `Forest`.

    ``allowed`` optionally restricts the answer to some shapes (e.g. the five the original
    data knows), by taking the best of those classes' probabilities.
    """

    def __init__(
        self,
        forest: Forest,
        classes: Sequence[Shape],
        *,
        threshold: float = DEFAULT_THRESHOLD,
        info: dict[str, Any] | None = None,
        rocket: RocketHead | None = None,
        rocket_weight: float = 0.5,
        rocket_margin: float | None = None,
    ) -> None:
        self.forest = forest
        self.rocket = rocket
        self.rocket_weight = float(rocket_weight)
        #: ``None``: always blend both members (files made before the cascade).
        self.rocket_margin = None if rocket_margin is None else float(rocket_margin)
        self.classes = tuple(classes)
        self.threshold = float(threshold)
        self.info: dict[str, Any] = dict(info or {})
        self._mask: Array | None = None
        #: Where the model was read from and the SHA-256 of that file (set by
        #: ``load_recognizer``): the session header names the exact model played.
        self.model_name: str | None = None
        self.model_sha256: str | None = None

    def describe(self) -> dict[str, Any]:
        """The model as a session header records it (enough to find it again)."""
        return {
            "kind": "forest" if self.rocket is None else "forest+rocket",
            "name": self.model_name,
            "sha256": self.model_sha256,
            "format": _FORMAT if self.rocket is None else _FORMAT2,
            "threshold": self.threshold,
            "rocket_weight": self.rocket_weight if self.rocket is not None else None,
            "rocket_margin": self.rocket_margin,
            "allowed": None
            if self._mask is None
            else [c.value for c, m in zip(self.classes, self._mask.tolist(), strict=True) if m],
            "info": self.info,
        }

    def trained_on(self) -> set[str]:
        """The SHA-256 (or its first 16 hex digits, in older files) of each file the model
        was trained on, from its info: ``data_sha256``, or the ``sha256 …`` its ``data``
        line names. An evaluation on one of them is in-sample, not a measure."""
        found = {str(h).lower() for h in self.info.get(DATA_SHA256) or [] if h}
        data = self.info.get("data")
        if isinstance(data, str):
            found |= {m.lower() for m in re.findall(r"sha256 ([0-9a-fA-F]{16,64})", data)}
        return found

    def was_trained_on(self, digest: str) -> bool:
        return any(digest.lower().startswith(h) for h in self.trained_on())

    @property
    def shapes(self) -> tuple[Shape, ...]:
        """The shapes this model can answer (besides ``none``): its classes, less those a
        `restricted` copy leaves out. ``check`` and the planner go by these."""
        if self._mask is None:
            return self.classes
        return tuple(c for c, m in zip(self.classes, self._mask.tolist(), strict=True) if m)

    def restricted(self, allowed: Sequence[Shape]) -> ForestRecognizer:
        """A copy that only ever answers one of ``allowed``."""
        r = copy.copy(self)  # members are never mutated, so they can be shared
        r._mask = np.array([c in set(allowed) for c in self.classes], dtype=np.float64)
        return r

    def with_rocket_margin(self, margin: float | None) -> ForestRecognizer:
        """A copy with another cascade margin (``None``: always blend both members)."""
        r = copy.copy(self)
        r.rocket_margin = None if margin is None else float(margin)
        return r

    def proba(self, points: Sequence[Point] | Array, *, cascade: bool = True) -> Array | None:
        """Class probabilities (order of `classes`), ``None`` for too little motion.

        With ``cascade`` a sure rocket head answers alone (see the module docstring);
        ``cascade=False`` always gives the blend of both members.
        """
        q = prepare(points)
        if q is None:
            return None
        head = None
        if self.rocket is not None:
            sig = channels(q)
            if sig is not None:
                head = self.rocket.proba(sig)
                if cascade and self.rocket_margin is not None:
                    top = np.sort(head if self._mask is None else head * self._mask)
                    if top[-1] - top[-2] >= self.rocket_margin:
                        return head
        f = features_of_resampled(q)
        if f is None:
            return None
        p = self.forest.predict_proba(f)
        if head is not None:
            w = self.rocket_weight
            p = (1.0 - w) * p + w * head
        return p

    def classify(self, points: Sequence[Point] | Array) -> Recognition:
        """The best class and its probability; Shape.NONE when unsure or too little motion.

        Input that is not a path (not number pairs, NaN/inf rows) is handled where it is
        read (`clean`). The one error a path can still
        cause is numpy's FloatingPointError, when the caller has set numpy to raise and an
        extreme path under/overflows: that is logged and answered Shape.NONE. Anything else
        is a bug and is raised (the planner logs it as an ``error`` event and carries on).
        """
        try:
            p = self.proba(points)
        except FloatingPointError as exc:
            log.warning("shape recogniser: numeric error on a path (%s): answered none", exc)
            return UNKNOWN
        if p is None:
            return UNKNOWN
        if self._mask is not None:
            p = p * self._mask
        i = int(np.argmax(p))
        conf = float(p[i])
        if not conf >= self.threshold:
            return Recognition(Shape.NONE, conf if math.isfinite(conf) else 0.0)
        return Recognition(self.classes[i], conf)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the model as a compressed ``.npz`` (no pickles: safe to load from anywhere)."""
        arrays = self.forest.arrays()
        meta: dict[str, Any] = {
            "format": _FORMAT if self.rocket is None else _FORMAT2,
            "classes": [c.value for c in self.classes],
            "features": list(FEATURE_NAMES),
            "threshold": self.threshold,
            "info": self.info,
        }
        if self.rocket is not None:
            arrays.update(self.rocket.arrays())
            meta["rocket_channels"] = list(CHANNELS)
            meta["rocket_weight"] = self.rocket_weight
            meta["rocket_margin"] = self.rocket_margin
        arrays["meta"] = np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8)
        with open(path, "wb") as fh:
            np.savez_compressed(fh, allow_pickle=False, **arrays)


_UNIT = number(0, 1, what="a number in [0, 1]")
#: Largest model file read (the default model is about 1 MiB).
MAX_MODEL_BYTES = 64 * 1024 * 1024


def _load(source: Any, name: str) -> ForestRecognizer:
    try:
        raw = read_bytes(source, MAX_MODEL_BYTES)
    except Invalid as exc:
        raise ModelError(f"{name}: {exc}") from None
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as data:
            meta = parse_json(bytes(np.asarray(data["meta"], dtype=np.uint8)))
            if not isinstance(meta, dict) or meta.get("format") not in _FORMATS:
                raise ModelError(f"{name}: not a yolo-robot shape model ({_FORMAT})")
            if list(meta.get("features", [])) != list(FEATURE_NAMES):
                raise ModelError(
                    f"{name}: made for another feature set; "
                    "retrain it with `yolo-robot shapes train`"
                )
            classes = [Shape.parse(c) for c in meta["classes"]]
            forest = Forest.from_arrays(data)
            rocket = None
            if "rocket_coef" in data.files:
                if list(meta.get("rocket_channels", [])) != list(CHANNELS):
                    raise ModelError(f"{name}: made for other rocket channels; retrain it")
                rocket = RocketHead.from_arrays(data)
    except ModelError:
        raise
    except (
        OSError,
        ValueError,
        KeyError,
        TypeError,
        EOFError,
        IndexError,
        AttributeError,
        ArithmeticError,
        RecursionError,
        zipfile.BadZipFile,
        zlib.error,
    ) as exc:  # a damaged, truncated or foreign file, whatever numpy/zipfile make of it
        why = show(str(exc) or type(exc).__name__, 120)[1:-1]
        raise ModelError(f"{name}: not a readable shape model ({why})") from None
    shapes_ok = (
        forest.value.ndim == 2
        and forest.feature.size > 0
        and forest.value.shape[1] == len(classes)
        and int(forest.feature.max()) < len(FEATURE_NAMES)
    )
    if not shapes_ok:
        raise ModelError(f"{name}: model arrays do not match its classes and features")
    if rocket is not None and rocket.coef.shape[0] != len(classes):
        raise ModelError(f"{name}: rocket head does not match its classes")
    info = meta.get("info", {})
    unit: dict[str, float | None] = {}
    for key, label, default in (
        ("rocket_weight", "rocket weight", 0.5),
        ("rocket_margin", "rocket margin", None),
        ("threshold", "threshold", DEFAULT_THRESHOLD),
    ):
        value = meta.get(key, default)
        try:
            unit[key] = None if value is None and key == "rocket_margin" else _UNIT(value)
        except Invalid as exc:
            raise ModelError(f"{name}: {label} {exc}") from None
    weight, margin, threshold = unit["rocket_weight"], unit["rocket_margin"], unit["threshold"]
    assert weight is not None and threshold is not None  # _UNIT refused None for these
    return ForestRecognizer(
        forest,
        classes,
        threshold=float(threshold),
        info=info if isinstance(info, dict) else {},
        rocket=rocket,
        rocket_weight=float(weight),
        rocket_margin=None if margin is None else float(margin),
    )


def load_recognizer(path: str | os.PathLike[str] | None = None) -> ForestRecognizer:
    """Load a shape model: a shipped one by name (``gesture``, ``robot``; ``None`` is
    ``gesture``), else a file. The model's ``model_name`` (the session header's) is the
    name, or the path.

    Raises `ModelError` (a `YoloError`) for a missing or
    bad file.
    """
    name = "gesture" if path is None else os.fspath(path)
    if name.startswith("default:"):  # logs written before there were two
        name = "gesture"
    if name in SHIPPED_MODELS:
        file = SHIPPED_MODELS[name]
        ref = resources.files("yolo_robot.shapes").joinpath("models", file)
        with resources.as_file(ref) as real:
            model = _load(str(real), f"the shipped {name} model ({file})")
            model.model_sha256 = _sha256(str(real))
        model.model_name = name
        return model
    model = _load(name, name)
    model.model_name = name
    model.model_sha256 = _sha256(name)
    return model


def _sha256(path: str) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()
