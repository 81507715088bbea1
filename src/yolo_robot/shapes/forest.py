"""A tree ensemble as flat numpy arrays: trained by scikit-learn, run with numpy alone.

All trees live in one node table. Leaves point to themselves, so evaluating every tree at
once is ``depth`` vectorised steps (no Python loop over trees), a few tens of microseconds
on a Raspberry Pi class CPU for a hundred trees.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from yolo_robot.shapes.geometry import Array

__all__ = ["Forest"]


@dataclass(frozen=True)
class Forest:
    """Node table of an ensemble of decision trees.

    ``feature``/``threshold``: the split (go left when ``x[feature] <= threshold``);
    ``left``/``right``: child node indices (a leaf's are its own index); ``value``: class
    probabilities per node (used at leaves); ``roots``: first node of each tree; ``depth``:
    the deepest path, the number of steps that reaches every leaf.
    """

    feature: npt.NDArray[np.int16]
    threshold: npt.NDArray[np.float32]
    left: npt.NDArray[np.int32]
    right: npt.NDArray[np.int32]
    value: npt.NDArray[np.float16]
    roots: npt.NDArray[np.int32]
    depth: int

    @cached_property
    def _walk(self) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp], npt.NDArray[np.intp]]:
        """(children interleaved as [left, right] per node, split features, roots) as intp."""
        children = np.stack([self.left, self.right], axis=1).ravel().astype(np.intp)
        return children, self.feature.astype(np.intp), self.roots.astype(np.intp)

    def predict_proba(self, x: Array) -> Array:
        """Mean class probabilities over the trees for one feature vector."""
        xf = np.asarray(x, dtype=np.float32)
        children, feature, node = self._walk
        threshold = self.threshold
        for _ in range(self.depth):  # left when x <= threshold (NaN goes right), as before
            node = children[2 * node + 1 - (xf[feature[node]] <= threshold[node])]
        proba = self.value[node].astype(np.float64).mean(axis=0)
        return np.asarray(proba, dtype=np.float64)

    def predict_proba_many(self, xs: Array) -> Array:
        """Probabilities for a batch (rows of ``xs``)."""
        out = np.empty((xs.shape[0], self.value.shape[1]))
        for i in range(xs.shape[0]):
            out[i] = self.predict_proba(xs[i])
        return out

    @property
    def n_nodes(self) -> int:
        return int(self.feature.shape[0])

    def arrays(self, prefix: str = "forest_") -> dict[str, npt.NDArray[Any]]:
        return {
            f"{prefix}feature": self.feature,
            f"{prefix}threshold": self.threshold,
            f"{prefix}left": self.left,
            f"{prefix}right": self.right,
            f"{prefix}value": self.value,
            f"{prefix}roots": self.roots,
            f"{prefix}depth": np.array([self.depth], dtype=np.int32),
        }

    @classmethod
    def from_arrays(cls, data: Any, prefix: str = "forest_") -> Forest:
        """Rebuild from `arrays` output (e.g. an opened ``.npz``); checks consistency."""
        feature = np.asarray(data[f"{prefix}feature"], dtype=np.int16)
        threshold = np.asarray(data[f"{prefix}threshold"], dtype=np.float32)
        left = np.asarray(data[f"{prefix}left"], dtype=np.int32)
        right = np.asarray(data[f"{prefix}right"], dtype=np.int32)
        value = np.asarray(data[f"{prefix}value"], dtype=np.float16)
        roots = np.asarray(data[f"{prefix}roots"], dtype=np.int32)
        depth = int(np.asarray(data[f"{prefix}depth"]).reshape(-1)[0])
        n = feature.shape[0]
        if not (threshold.shape == left.shape == right.shape == (n,)) or value.ndim != 2:
            raise ValueError("forest arrays have inconsistent shapes")
        if value.shape[0] != n or n == 0 or roots.size == 0 or not 0 <= depth <= 64:
            raise ValueError("forest arrays have inconsistent shapes")
        for idx in (left, right, roots):
            if idx.min() < 0 or idx.max() >= n:
                raise ValueError("forest node index out of range")
        if feature.min() < 0:
            raise ValueError("forest feature index out of range")
        return cls(feature, threshold, left, right, value, roots, depth)

    @classmethod
    def from_sklearn(cls, model: Any) -> Forest:
        """Export a fitted scikit-learn forest classifier (RandomForest / ExtraTrees)."""
        feats: list[npt.NDArray[Any]] = []
        thrs: list[npt.NDArray[Any]] = []
        lefts: list[npt.NDArray[Any]] = []
        rights: list[npt.NDArray[Any]] = []
        vals: list[npt.NDArray[Any]] = []
        roots: list[int] = []
        depth = 0
        offset = 0
        for est in model.estimators_:
            t = est.tree_
            n = int(t.node_count)
            leaf = t.children_left < 0
            idx = np.arange(n)
            left = np.where(leaf, idx, t.children_left) + offset
            right = np.where(leaf, idx, t.children_right) + offset
            feat = np.where(leaf, 0, t.feature)
            thr = np.where(leaf, 0.0, t.threshold)
            v = t.value[:, 0, :]
            v = v / np.maximum(v.sum(axis=1, keepdims=True), 1e-12)
            feats.append(feat)
            thrs.append(thr)
            lefts.append(left)
            rights.append(right)
            vals.append(v)
            roots.append(offset)
            depth = max(depth, int(t.max_depth))
            offset += n
        threshold = np.concatenate(thrs).astype(np.float32)
        # float32 rounding must not move a training point across its split
        thr64 = np.concatenate(thrs)
        low = threshold.astype(np.float64) > thr64
        threshold[low] = np.nextafter(threshold[low], np.float32(-np.inf))
        return cls(
            np.concatenate(feats).astype(np.int16),
            threshold,
            np.concatenate(lefts).astype(np.int32),
            np.concatenate(rights).astype(np.int32),
            np.concatenate(vals).astype(np.float16),
            np.asarray(roots, dtype=np.int32),
            depth,
        )
