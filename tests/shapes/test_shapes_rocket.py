"""The rocket head: invariances of its signals, exact PPV, model files of both formats."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yolo_robot.shapes import ModelError, load_recognizer, synth
from yolo_robot.shapes.features import prepare
from yolo_robot.shapes.model import ForestRecognizer
from yolo_robot.shapes.rocket import CHANNELS, Rocket, channels
from yolo_robot.vocab import Shape


def _signals(n: int, seed: int) -> np.ndarray:
    x, _ = synth.dataset(n, np.random.default_rng(seed))
    out = [channels(q) for q in (prepare(p) for p in x) if q is not None]
    return np.stack([s for s in out if s is not None])


def test_channels_ignore_position_size_and_rotation() -> None:
    p = synth.generate(Shape.RECT, np.random.default_rng(3))
    q = prepare(p)
    assert q is not None
    a = np.radians(37.0)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    moved = prepare(p @ rot.T * 3.5 + np.array([1000.0, -20.0]))
    assert moved is not None
    s1, s2 = channels(q), channels(moved)
    assert s1 is not None and s2 is not None
    assert s1.shape == (len(CHANNELS), q.shape[0])
    np.testing.assert_allclose(s1, s2, atol=1e-6)


def test_ppv_matches_direct_counting_and_batches_agree() -> None:
    sig = _signals(4, 0)
    r = Rocket.fit(sig, seed=1)
    feats = r.transform(sig)
    assert feats.shape == (sig.shape[0], r.n_features)
    z = r._conv(sig[2:3])[0]
    b = r.bias.reshape(z.shape[0], -1)
    want = (z[:, None, :] > b[:, :, None]).mean(axis=-1).ravel()
    # the row offsets of the vectorised search cost ~1e-10 of resolution: a value within
    # that of a bias may fall on the other side, nothing more
    assert np.mean(np.abs(feats[2] - want) > 1e-9) < 0.01
    assert np.max(np.abs(feats[2] - want)) <= 4 / z.shape[1]
    np.testing.assert_allclose(r.transform(sig[2]), feats[2])


def test_default_model_has_a_rocket_head_and_round_trips(tmp_path: Path) -> None:
    rec = load_recognizer()
    assert rec.rocket is not None
    out = tmp_path / "m.npz"
    rec.save(out)
    back = load_recognizer(out)
    assert back.rocket is not None
    rng = np.random.default_rng(11)
    for shape in Shape.drawable():
        p = synth.generate(shape, rng)
        a, b = rec.proba(p), back.proba(p)
        assert a is not None and b is not None
        np.testing.assert_allclose(a, b, atol=1e-6)


def test_forest_only_files_still_load(tmp_path: Path) -> None:
    rec = load_recognizer()
    old = ForestRecognizer(rec.forest, rec.classes, threshold=rec.threshold, info=rec.info)
    out = tmp_path / "v1.npz"
    old.save(out)
    with np.load(out) as data:
        assert "rocket_coef" not in data.files
    back = load_recognizer(out)
    assert back.rocket is None
    p = synth.generate(Shape.LOOPS, np.random.default_rng(0))
    assert back.classify(p).shape is old.classify(p).shape  # type: ignore[arg-type]


def test_inconsistent_rocket_arrays_are_refused(tmp_path: Path) -> None:
    rec = load_recognizer()
    out = tmp_path / "m.npz"
    rec.save(out)
    with np.load(out) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["rocket_order"] = arrays["rocket_order"][:, :10]
    bad = tmp_path / "bad.npz"
    np.savez(bad, **arrays)
    with pytest.raises(ModelError):
        load_recognizer(bad)


def test_training_with_a_rocket_head() -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    from yolo_robot.shapes.training import train_forest

    x, y = synth.dataset(12, np.random.default_rng(5))
    rec = train_forest(x, y, seed=0, params={"n_estimators": 10}, rocket=True)
    assert rec.rocket is not None and rec.rocket.coef.shape[0] == len(rec.classes)
    rng = np.random.default_rng(6)
    right = sum(
        rec.classify(synth.generate(s, rng)).shape is s  # type: ignore[arg-type]
        for s in Shape.drawable()
        for _ in range(3)
    )
    assert right >= 12


def test_bad_rocket_weight_is_refused(tmp_path: Path) -> None:
    import json

    rec = load_recognizer()
    out = tmp_path / "m.npz"
    rec.save(out)
    with np.load(out) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(bytes(arrays["meta"]).decode())
    meta["rocket_weight"] = float("nan")
    arrays["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    bad = tmp_path / "bad.npz"
    np.savez(bad, **arrays)
    with pytest.raises(ModelError):
        load_recognizer(bad)


def _rewrite_meta(src: Path, dst: Path, **changes: object) -> None:
    import json

    with np.load(src) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(bytes(arrays["meta"]).decode())
    meta.update(changes)
    arrays["meta"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    np.savez(dst, **arrays)


def test_cascade_answers_from_a_sure_head_and_blends_otherwise() -> None:
    rec = load_recognizer()
    assert rec.rocket is not None and rec.rocket_margin == 0.5
    x, _ = synth.dataset(15, np.random.default_rng(11))
    sure = unsure = 0
    for p in x:
        q = prepare(p)
        assert q is not None
        sig = channels(q)
        assert sig is not None
        head = rec.rocket.proba(sig)
        blend = rec.proba(p, cascade=False)
        got = rec.proba(p)
        assert blend is not None and got is not None
        top = np.sort(head)
        if top[-1] - top[-2] >= 0.5:
            sure += 1
            np.testing.assert_array_equal(got, head)
        else:
            unsure += 1
            np.testing.assert_array_equal(got, blend)
            assert not np.array_equal(got, head)
    assert sure > 0 and unsure > 0  # both branches were taken


def test_margin_none_always_blends_and_restriction_keeps_the_margin(tmp_path: Path) -> None:
    rec = load_recognizer()
    out = tmp_path / "m.npz"
    rec.save(out)
    assert load_recognizer(out).rocket_margin == 0.5
    old = tmp_path / "old.npz"
    _rewrite_meta(out, old, rocket_margin=None)
    blend_only = load_recognizer(old)
    assert blend_only.rocket_margin is None
    five = rec.restricted([Shape.SPIKES, Shape.CURVED, Shape.LOOPS, Shape.STRAIGHT, Shape.RECT])
    assert five.rocket_margin == 0.5
    assert rec.with_rocket_margin(None).rocket_margin is None and rec.rocket_margin == 0.5
    x, _ = synth.dataset(5, np.random.default_rng(12))
    for p in x:
        a = blend_only.proba(p)
        b = rec.proba(p, cascade=False)
        assert a is not None and b is not None
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("margin", [-0.1, 1.5, "0.5", True])
def test_bad_rocket_margin_is_refused(tmp_path: Path, margin: object) -> None:
    out = tmp_path / "m.npz"
    load_recognizer().save(out)
    bad = tmp_path / "bad.npz"
    _rewrite_meta(out, bad, rocket_margin=margin)
    with pytest.raises(ModelError, match="rocket margin"):
        load_recognizer(bad)
