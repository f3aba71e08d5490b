"""The forest on numpy tables, and the scikit-learn estimator."""

import pickle

import numpy as np
import pytest
from sklearn.datasets import make_classification
from sklearn.model_selection import train_test_split
from sklearn.utils.estimator_checks import check_estimator

import handseg
from handseg.sklearn import RandomForestClassifier


def data(seed=0, n=1200):
    X, y = make_classification(
        n_samples=n, n_features=8, n_informative=3, n_redundant=0, random_state=seed
    )
    return X.astype(np.float32), y


def test_passes_scikit_learns_estimator_checks():
    check_estimator(RandomForestClassifier(n_estimators=20))


def test_train_forest_is_deterministic_whatever_the_thread_count():
    X, y = data()
    one = handseg.train_forest(X, y.astype(np.uint8), trees=12, seed=3, threads=1)
    two = handseg.train_forest(X, y.astype(np.uint8), trees=12, seed=3, threads=2)
    other = handseg.train_forest(X, y.astype(np.uint8), trees=12, seed=4, threads=2)
    assert one.to_bytes() == two.to_bytes()
    assert one.to_bytes() != other.to_bytes()
    votes = one.votes_of_rows(X)
    assert votes.dtype == np.uint8 and votes.max() <= 12
    np.testing.assert_array_equal(
        one.probabilities_of_rows(X[::-1]), one.probabilities_of_rows(X)[::-1]
    )


def test_train_forest_refuses_bad_tables():
    X, y = data(n=100)
    with pytest.raises(handseg.Error, match="y must be 0 or 1"):
        handseg.train_forest(X, (y * 2).astype(np.uint8))
    with pytest.raises(handseg.Error, match="one label per row"):
        handseg.train_forest(X, y[:50].astype(np.uint8))
    bad = X.copy()
    bad[3, 2] = np.nan
    with pytest.raises(handseg.Error, match="X"):
        handseg.train_forest(bad, y.astype(np.uint8))
    model = handseg.train_forest(X, y.astype(np.uint8), trees=4)
    with pytest.raises(handseg.Error, match="has 3 columns; the model was trained on 8"):
        model.votes_of_rows(X[:, :3])


def test_classifies_as_well_as_scikit_learns_forest():
    from sklearn.ensemble import RandomForestClassifier as SklearnForest

    X, y = data(seed=1, n=3000)
    Xa, Xb, ya, yb = train_test_split(X, y, test_size=0.3, random_state=0)
    ours = RandomForestClassifier(random_state=0).fit(Xa, ya).score(Xb, yb)
    theirs = SklearnForest(n_estimators=60, random_state=0).fit(Xa, ya).score(Xb, yb)
    assert ours > 0.8
    assert ours > theirs - 0.03, f"handseg {ours:.3f} against scikit-learn {theirs:.3f}"


def test_importance_ranks_the_informative_features_first():
    rng = np.random.default_rng(0)
    X = rng.random((2000, 5)).astype(np.float32)
    y = np.where(X[:, 2] + 0.3 * X[:, 4] > 0.65, "hand", "background")
    clf = RandomForestClassifier(n_estimators=30, random_state=1).fit(X, y)
    assert list(clf.classes_) == ["background", "hand"]
    assert np.argmax(clf.feature_importances_) == 2
    assert np.argsort(clf.feature_importances_)[-2] == 4
    assert np.abs(clf.feature_importances_).sum() == pytest.approx(
        1.0, abs=1e-9
    )  # (2.20): L1-normalised
    assert 0.9 < clf.oob_score_ <= 1.0


def test_pickles_to_the_same_predictions():
    X, y = data(seed=2)
    clf = RandomForestClassifier(n_estimators=15, random_state=2).fit(X, y)
    again = pickle.loads(pickle.dumps(clf))
    np.testing.assert_array_equal(again.predict_proba(X), clf.predict_proba(X))
    assert again.get_params() == clf.get_params()


def test_more_than_two_classes_is_an_error_that_says_binary():
    X, y = data()
    with pytest.raises(ValueError, match="needs 2 classes in y; got 3 classes"):
        RandomForestClassifier().fit(X, np.arange(len(y)) % 3)


def test_train_forest_takes_only_labels_of_exactly_0_or_1_and_a_finite_fraction():
    X, y = data(n=100)
    for wrong, shown in (
        (np.where(y == 1, 257, 256), "25[67]"),
        (np.where(y == 1, 0.9, 0.3), "0.[39]"),
        (np.where(y == 1, 1.0, np.nan), "nan"),
    ):
        with pytest.raises(
            handseg.Error, match=f"y must be 0 or 1 \\(the forest is binary\\); row \\d+ is {shown}"
        ):
            handseg.train_forest(X, wrong)
    with pytest.raises(
        handseg.Error, match="y must be a vector of one label per row of X \\(100 rows\\); got 2"
    ):
        handseg.train_forest(X, y.reshape(-1, 1))
    for fraction in (float("inf"), float("nan"), 0.0, 20.0):
        with pytest.raises(handseg.Error, match="sample fraction must be a number in"):
            handseg.train_forest(X, y, trees=2, sample_fraction=fraction, with_replacement=True)
    assert (
        handseg.train_forest(X, y.astype(np.float64), trees=2).trees == 2
    ), "0.0 and 1.0 as floats are labels"


def test_a_table_forest_is_a_tabular_model_that_loads_as_one_and_cannot_segment(tmp_path):
    X, y = data(n=300)
    model = handseg.train_forest(X, y.astype(np.uint8), trees=3, names=list("abcdefgh"))
    assert isinstance(model, handseg.TabularModel) and model.kind == "tabular"
    assert model.feature_names == list("abcdefgh")
    path = tmp_path / "t.model"
    model.save(str(path))
    again = handseg.load_model(str(path))
    assert isinstance(again, handseg.TabularModel)
    assert again.to_bytes() == model.to_bytes()
    np.testing.assert_array_equal(again.votes_of_rows(X), model.votes_of_rows(X))
    assert pickle.loads(pickle.dumps(model)).to_bytes() == model.to_bytes()
    with pytest.raises(handseg.Error, match="holds a tabular model"):
        handseg.Segmenter(str(path))
    with pytest.raises(handseg.Error, match="got TabularModel"):
        handseg.Segmenter(model)
    with pytest.raises(handseg.Error, match="holds a model that segments RGB-D frames"):
        handseg.TabularModel.from_bytes(handseg.load_model("realtime").to_bytes())
