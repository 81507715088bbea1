"""The shipped default model and model files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yolo_robot.errors import YoloError
from yolo_robot.shapes import ModelError, OriginalRecognizer, Recognizer, load_recognizer, synth
from yolo_robot.shapes.features import FEATURE_GROUPS, FEATURE_NAMES, named_features, path_features
from yolo_robot.shapes.forest import Forest
from yolo_robot.vocab import Shape


def test_default_model_recognises_every_synthetic_shape() -> None:
    rec = load_recognizer()
    assert isinstance(rec, Recognizer)
    assert set(rec.classes) == set(Shape.drawable())
    rng = np.random.default_rng(123)  # not the training seed
    for shape in Shape.drawable():
        got = [rec.classify(synth.generate(shape, rng)).shape for _ in range(12)]  # type: ignore[arg-type]
        assert got.count(shape) >= 8, (shape, got)


def test_the_feature_vector_is_the_named_groups_in_order() -> None:
    x, _ = synth.dataset(3, np.random.default_rng(4))
    for path in x:
        named = named_features(path)
        vector = path_features(path)
        assert named is not None and vector is not None
        assert tuple(named) == FEATURE_NAMES and len(FEATURE_NAMES) == 56
        assert vector.tolist() == list(named.values())  # the same floats, bit for bit
    assert len(FEATURE_GROUPS) == 8
    # the names the shipped model was trained with are the ones the groups give
    assert "turn_hist_135_180" in FEATURE_NAMES and "dir_hist_75_90" in FEATURE_NAMES
    assert FEATURE_NAMES[-1] == "cali_a2_over_rect_circle"


def test_original_recogniser_works_untrained() -> None:
    rec = OriginalRecognizer(k=3)
    rng = np.random.default_rng(8)
    right = sum(
        rec.classify(synth.generate(s, rng)).shape is s  # type: ignore[arg-type]
        for s in Shape.drawable()
        for _ in range(5)
    )
    assert right >= 10  # well above chance (5 of 35), far from perfect: it is the baseline


def test_bad_model_files_raise_model_error(tmp_path: Path) -> None:
    with pytest.raises(ModelError):
        load_recognizer(tmp_path / "missing.npz")
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip file at all")
    with pytest.raises(ModelError) as err:
        load_recognizer(junk)
    assert isinstance(err.value, YoloError) and str(junk) in str(err.value)
    other = tmp_path / "other.npz"
    np.savez(other, a=np.zeros(3))
    with pytest.raises(ModelError):
        load_recognizer(other)


def test_save_and_load_round_trip(tmp_path: Path) -> None:
    rec = load_recognizer()
    out = tmp_path / "copy.npz"
    rec.save(out)
    back = load_recognizer(out)
    p = synth.generate(Shape.LOOPS, np.random.default_rng(0))
    assert back.classify(p).shape is rec.classify(p).shape  # type: ignore[arg-type]
    assert back.threshold == rec.threshold and back.classes == rec.classes


def test_forest_export_matches_scikit_learn() -> None:
    pytest.importorskip("sklearn", reason="pip install 'yolo-robot[train]'")
    from sklearn.ensemble import ExtraTreesClassifier

    x, y = synth.dataset(15, np.random.default_rng(1))
    feats = np.array([path_features(p) for p in x])
    assert feats.shape[1] == len(FEATURE_NAMES)
    m = ExtraTreesClassifier(n_estimators=7, random_state=0).fit(
        feats.astype(np.float32), [s.value for s in y]
    )
    forest = Forest.from_sklearn(m)
    want = m.predict_proba(feats.astype(np.float32))
    got = forest.predict_proba_many(feats)
    np.testing.assert_allclose(got, want, atol=2e-3)


def test_the_dev_recipe_says_where_it_looked_for_the_dev_traces(tmp_path: Path) -> None:
    from yolo_robot.shapes.build_default_model import build, main

    with pytest.raises(FileNotFoundError) as info:
        build(recipe="dev+synthetic", shared=tmp_path)
    assert str(tmp_path / "data" / "yolo-traces" / "dev.txt") in str(info.value)
    assert "--recipe synthetic" in str(info.value)
    assert (
        main(
            [
                "--recipe",
                "dev+synthetic",
                "--shared",
                str(tmp_path),
                "--out",
                str(tmp_path / "m.npz"),
            ]
        )
        == 2
    )
    assert not (tmp_path / "m.npz").exists()
    with pytest.raises(ValueError, match="recipe 'dev' is not one of synthetic, dev\\+synthetic"):
        build(recipe="dev")
