"""Random convolutional features of a path (MiniRocket style) and a linear head, numpy only.

The resampled path becomes a few 1-D signals (`CHANNELS`) that do not depend on where
it is, its size or its rotation: the coordinates along the path's principal axes (signs
canonicalised: it starts on the negative side of the major axis, the minor axis points to
its heavier side), the turning angle and its running sum, the distance from the centroid and
how parallel each step is to the major axis. Each of 84 fixed kernels of length 9 (weights
-1 with three 2s, as in MiniRocket) is run at a few dilations over one of those signals
(MiniRocket sums random channel subsets; one channel per kernel, 12 kernels per channel,
keeps it one batched matrix product). Every output becomes the proportions of its values
above a few biases (PPV), the biases taken from quantiles of the outputs on training
paths. A ridge classifier on those proportions is a matrix product at run time.

Dempster, Schmidt, Webb (2021), "MiniRocket: a very fast (almost) deterministic transform
for time series classification".
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from yolo_robot.shapes.geometry import Array

__all__ = ["CHANNELS", "Rocket", "RocketHead", "channels"]

#: The signals the kernels see, in order (stored in model files and checked on load).
CHANNELS: tuple[str, ...] = (
    "major_axis",
    "minor_axis",
    "turning",
    "cumulative_turning",
    "centroid_distance",
    "abs_cos_to_major",
    "turning_squared",
)

_KERNELS = np.array(
    [[2.0 if j in c else -1.0 for j in range(9)] for c in itertools.combinations(range(9), 3)]
)  # (84, 9)


def channels(q: Array) -> Array | None:
    """The (len(CHANNELS), n) signals of a resampled path (n ≥ 3), ``None`` if it has no length."""
    seg = np.diff(q, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    length = float(seg_len.sum())
    if not length > 0 or not math.isfinite(length):
        return None
    c = (q - q.mean(axis=0)) * (1.0 / length)
    cx, cy = c[:, 0], c[:, 1]
    sxx = float(np.dot(cx, cx))
    syy = float(np.dot(cy, cy))
    sxy = float(np.dot(cx, cy))
    phi = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    cp, sp = math.cos(phi), math.sin(phi)
    n = q.shape[0]
    out = np.empty((len(CHANNELS), n))
    u = out[0]
    v = out[1]
    np.multiply(cx, 4.0 * cp, out=u)
    u += (4.0 * sp) * cy
    np.multiply(cy, 4.0 * cp, out=v)
    v -= (4.0 * sp) * cx
    if u[0] > u[-1]:
        u *= -1.0
    if float(np.dot(v * v, v)) < 0:
        v *= -1.0
    theta = np.arctan2(seg[:, 1], seg[:, 0])
    tau = out[2]
    tau[1:-1] = np.diff(theta)
    tau[1:-1] += math.pi
    np.remainder(tau[1:-1], 2.0 * math.pi, out=tau[1:-1])
    tau[1:-1] -= math.pi
    tau[0] = tau[1]
    tau[-1] = tau[-2]
    cum = out[3]
    np.cumsum(tau, out=cum)
    cum -= cum.mean()
    cum *= 1.0 / (2.0 * math.pi)
    np.multiply(np.hypot(cx, cy), 4.0, out=out[4])
    cosd = out[5]
    cosd[1:] = np.abs(seg[:, 0] * cp + seg[:, 1] * sp) / np.maximum(seg_len, 1e-300)
    cosd[0] = cosd[1]
    np.multiply(tau, tau, out=out[6])
    if not bool(np.isfinite(out).all()):
        out = np.nan_to_num(out, nan=0.0, posinf=0.0, neginf=0.0)
    return out


_PER_CHANNEL = 84 // len(CHANNELS)  # 12 kernels per channel and dilation
_CLIP = 1e3  # kernel outputs are far smaller; clipping keeps the row offsets below exact


@dataclass(frozen=True)
class Rocket:
    """The fixed transform: dilations, which kernels each channel gets, biases per kernel.

    ``order[d]`` is a permutation of the 84 kernels; at dilation ``d`` channel ``c`` is seen
    by kernels ``order[d, 12c:12c+12]``, so every kernel sees one channel and every channel
    the same number of kernels (one small matrix product per channel and dilation).
    """

    dilations: npt.NDArray[np.int32]  # (D,)
    order: npt.NDArray[np.int32]  # (D, 84)
    bias: npt.NDArray[np.float32]  # (D, 84, Q), sorted along Q

    @property
    def n_features(self) -> int:
        return int(self.bias.size)

    @cached_property
    def _kernels(self) -> Array:
        k = _KERNELS[self.order].reshape(self.order.shape[0], len(CHANNELS), _PER_CHANNEL, 9)
        return np.ascontiguousarray(np.transpose(k, (1, 0, 3, 2)))  # (C, D, 9, 12)

    @cached_property
    def _bias_rows(self) -> Array:
        return np.clip(self.bias.reshape(self.order.size, -1).astype(np.float64), -_CLIP, _CLIP)

    @cached_property
    def _pad(self) -> int:
        return 4 * int(self.dilations.max())

    def _taps(self, n_len: int) -> npt.NDArray[np.int64]:
        cache: dict[int, npt.NDArray[np.int64]] = self.__dict__.setdefault("_tap_cache", {})
        if n_len not in cache:
            dil = self.dilations.astype(np.int64)
            cache[n_len] = (
                self._pad + np.arange(n_len)[None, :, None] + dil[:, None, None] * np.arange(-4, 5)
            )
        return cache[n_len]

    def _conv(self, x: Array) -> Array:
        """Outputs (N, D*84, L) of every kernel at every dilation; ``x`` is (N, C, L)."""
        n, n_ch, n_len = x.shape
        n_d = self.dilations.shape[0]
        pad = self._pad
        xp = np.zeros((n, n_ch, n_len + 2 * pad))
        xp[:, :, pad : pad + n_len] = x
        taps = xp[:, :, self._taps(n_len)]  # (N, C, D, L, 9)
        z = taps @ self._kernels  # (N, C, D, L, 12)
        z = np.transpose(z, (0, 2, 1, 4, 3)).reshape(n, n_d * 84, n_len)
        return np.asarray(np.clip(z, -_CLIP, _CLIP), dtype=np.float64)

    def _ppv(self, z: Array) -> Array:
        """Share of each row of ``z`` (N, R, L) above each of its row's biases → (N, R*Q)."""
        n, rows, n_len = z.shape
        row = np.arange(n * rows).reshape(n, rows, 1)
        off = (4.0 * _CLIP) * row
        zs = np.sort(z, axis=-1) + off
        pos = np.searchsorted(zs.ravel(), (self._bias_rows + off).ravel(), "right")
        within = pos.reshape(n, rows, -1) - n_len * row
        return np.asarray((n_len - within).reshape(n, -1) / n_len, dtype=np.float64)

    @cached_property
    def _single(self) -> tuple[Array, Array, Array]:
        """Row offsets, offset biases and their row bases for one signal (run-time path)."""
        rows = self.order.size
        off = (4.0 * _CLIP) * np.arange(rows, dtype=np.float64)[:, None]
        q = self.bias.shape[-1]
        return off, (self._bias_rows + off).ravel(), np.repeat(np.arange(rows), q)

    def _ppv_one(self, z: Array) -> Array:
        off, boff, base = self._single
        n_len = z.shape[-1]
        zs = np.sort(z, axis=-1)
        zs += off
        within = np.searchsorted(zs.ravel(), boff, "right") - n_len * base
        return np.asarray((n_len - within) * (1.0 / n_len), dtype=np.float64)

    def transform(self, x: Array) -> Array:
        """Features of one (C, L) signal, or rows of many (N, C, L)."""
        xa = np.asarray(x, dtype=np.float64)
        if xa.ndim == 2:
            return self._ppv_one(self._conv(xa[None])[0])
        parts = [self._ppv(self._conv(xa[i : i + 128])) for i in range(0, xa.shape[0], 128)]
        if not parts:
            return np.zeros((0, self.n_features))
        return np.asarray(np.concatenate(parts), dtype=np.float64)

    @classmethod
    def fit(
        cls,
        signals: Array,
        *,
        seed: int = 0,
        dilations: Sequence[int] = (1, 2, 3),
        n_bias: int = 6,
    ) -> Rocket:
        """Random kernel-to-channel assignment; biases from quantiles of outputs on ``signals``."""
        rng = np.random.default_rng(seed)
        order = np.stack([rng.permutation(84) for _ in dilations]).astype(np.int32)
        n_d = len(dilations)
        bare = cls(
            np.asarray(dilations, dtype=np.int32), order, np.zeros((n_d, 84, n_bias), np.float32)
        )
        z = bare._conv(np.asarray(signals, dtype=np.float64))  # (N, D*84, L)
        flat = np.moveaxis(z, 1, 0).reshape(n_d * 84, -1)
        bias = np.quantile(flat, np.linspace(0.1, 0.9, n_bias), axis=1).T.reshape(n_d, 84, -1)
        return cls(bare.dilations, order, np.sort(bias, axis=-1).astype(np.float32))

    def arrays(self, prefix: str = "rocket_") -> dict[str, npt.NDArray[Any]]:
        return {
            f"{prefix}dilations": self.dilations,
            f"{prefix}order": self.order,
            f"{prefix}bias": self.bias,
        }

    @classmethod
    def from_arrays(cls, data: Any, prefix: str = "rocket_") -> Rocket:
        dil = np.asarray(data[f"{prefix}dilations"], dtype=np.int32).reshape(-1)
        order = np.asarray(data[f"{prefix}order"], dtype=np.int32)
        bias = np.asarray(data[f"{prefix}bias"], dtype=np.float32)
        if (
            dil.shape[0] == 0
            or order.shape != (dil.shape[0], 84)
            or bias.ndim != 3
            or bias.shape[:2] != (dil.shape[0], 84)
            or int(dil.min()) < 1
            or int(dil.max()) > 64
            or not bool(np.all(np.sort(order, axis=1) == np.arange(84)))
            or not bool(np.all(np.isfinite(bias)))
        ):
            raise ValueError("rocket arrays are inconsistent")
        return cls(dil, order, bias)


@dataclass(frozen=True)
class RocketHead:
    """Rocket features → linear scores (ridge, standardisation folded in) → softmax."""

    rocket: Rocket
    coef: npt.NDArray[np.float32]  # (K, F)
    intercept: npt.NDArray[np.float32]  # (K,)
    scale: float = 3.0

    @cached_property
    def _coef_t(self) -> Array:
        return np.ascontiguousarray(self.coef.T, dtype=np.float64)

    def scores(self, signals: Array) -> Array:
        f = self.rocket.transform(signals)
        return np.asarray(f @ self._coef_t + self.intercept, dtype=np.float64)

    def proba(self, signals: Array) -> Array:
        s = self.scale * self.scores(signals)
        s = s - s.max(axis=-1, keepdims=True)
        e = np.exp(s)
        return np.asarray(e / e.sum(axis=-1, keepdims=True), dtype=np.float64)

    def arrays(self, prefix: str = "rocket_") -> dict[str, npt.NDArray[Any]]:
        out = self.rocket.arrays(prefix)
        out[f"{prefix}coef"] = self.coef
        out[f"{prefix}intercept"] = self.intercept
        out[f"{prefix}scale"] = np.array([self.scale], dtype=np.float64)
        return out

    @classmethod
    def from_arrays(cls, data: Any, prefix: str = "rocket_") -> RocketHead:
        rocket = Rocket.from_arrays(data, prefix)
        coef = np.asarray(data[f"{prefix}coef"], dtype=np.float32)
        intercept = np.asarray(data[f"{prefix}intercept"], dtype=np.float32).reshape(-1)
        scale = float(np.asarray(data[f"{prefix}scale"]).reshape(-1)[0])
        if (
            coef.ndim != 2
            or coef.shape != (intercept.shape[0], rocket.n_features)
            or not math.isfinite(scale)
            or not bool(np.all(np.isfinite(coef)))
            or not bool(np.all(np.isfinite(intercept)))
        ):
            raise ValueError("rocket head arrays are inconsistent")
        return cls(rocket, coef, intercept, scale)
