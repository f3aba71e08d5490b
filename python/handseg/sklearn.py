"""handseg's random forest as a scikit-learn classifier (docs/python.md).

Binary only: the forest separates two classes (the thesis's skin and non-skin), so the
estimator declares scikit-learn's ``binary_only`` tag and refuses y with more classes.
"""

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils import check_random_state
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted

from ._handseg import train_forest


class RandomForestClassifier(ClassifierMixin, BaseEstimator):
    """The thesis's random forest (§2.4, Tab. 3.6 defaults), trained by handseg.

    Parameters
    ----------
    n_estimators : int, trees (60).
    max_depth : int, deepest node, the root at 0 (20).
    min_samples_split : int, a node with fewer points is a leaf (10).
    max_features : "sqrt", an int, or a float fraction of the features tried per node ("sqrt").
    max_samples : float, the share of the points each tree is trained on (0.6).
    bootstrap : bool, draw them with replacement (False: without, as the thesis).
    oob_importance : bool, compute feature_importances_ as the out-of-bag permutation
        importance (2.20) while fitting (True). Unlike scikit-learn's impurity importance it
        is not a share that sums to 1: a feature's entry is the accuracy lost when its values
        are permuted, normalised by the sum of the absolute losses; a feature that does not
        help can lose less than nothing, so entries may be slightly negative and the sum a
        little under 1.
    random_state : None, an int or a RandomState; the same seed gives the same forest.
    n_jobs : int or None, threads; None or -1 use every core. Results do not depend on it.

    Attributes
    ----------
    classes_, n_features_in_, feature_importances_ (when oob_importance), oob_score_ (the
    out-of-bag accuracy of the majority vote), model_ (the handseg.Model; model_.to_bytes()).
    ``predict_proba`` gives the mean over trees of the leaves' class shares; ``predict`` is its
    argmax, as scikit-learn's forests.
    """

    def __init__(
        self,
        n_estimators=60,
        max_depth=20,
        min_samples_split=10,
        max_features="sqrt",
        max_samples=0.6,
        bootstrap=False,
        oob_importance=True,
        random_state=None,
        n_jobs=None,
    ):
        self.n_estimators = n_estimators
        self.max_depth = max_depth
        self.min_samples_split = min_samples_split
        self.max_features = max_features
        self.max_samples = max_samples
        self.bootstrap = bootstrap
        self.oob_importance = oob_importance
        self.random_state = random_state
        self.n_jobs = n_jobs

    def _more_tags(self):
        return {"binary_only": True}

    def _threads(self):
        return 0 if self.n_jobs is None or self.n_jobs < 0 else int(self.n_jobs)

    def _features_per_node(self, n_features):
        m = self.max_features
        if m == "sqrt":
            return 0
        if m is None:
            return n_features
        if isinstance(m, (int, np.integer)) and not isinstance(m, bool):
            if m < 1:
                raise ValueError(f"max_features must be at least 1; got {m}")
            return min(int(m), n_features)
        if isinstance(m, float):
            if not 0.0 < m <= 1.0:
                raise ValueError(f"max_features as a fraction must be in (0, 1]; got {m}")
            return max(1, int(m * n_features))
        raise ValueError(f"max_features must be 'sqrt', None, an int or a float; got {m!r}")

    def fit(self, X, y):
        X, y = self._validate_data(X, y, dtype=np.float32, order="C")
        check_classification_targets(y)
        self.classes_, encoded = np.unique(y, return_inverse=True)
        if len(self.classes_) != 2:
            raise ValueError(
                f"{type(self).__name__} needs 2 classes in y; got {len(self.classes_)} class"
                f"{'es' if len(self.classes_) != 1 else ''} (the forest is binary)"
            )
        seed = int(check_random_state(self.random_state).randint(np.iinfo(np.int32).max))
        self.model_ = train_forest(
            X,
            encoded.astype(np.uint8),
            trees=int(self.n_estimators),
            max_depth=int(self.max_depth),
            min_samples_split=int(self.min_samples_split),
            features_per_node=self._features_per_node(X.shape[1]),
            sample_fraction=float(self.max_samples),
            with_replacement=bool(self.bootstrap),
            seed=seed,
            threads=self._threads(),
            importance=bool(self.oob_importance),
        )
        self.oob_score_ = self.model_.oob_accuracy
        return self

    @property
    def feature_importances_(self):
        check_is_fitted(self)
        importance = self.model_.importance
        if importance is None:
            raise AttributeError("feature_importances_ needs oob_importance=True when fitting")
        return importance

    def predict_proba(self, X):
        check_is_fitted(self)
        X = self._validate_data(X, dtype=np.float32, order="C", reset=False)
        p = self.model_.probabilities_of_rows(X, threads=self._threads()).astype(np.float64)
        return np.column_stack([1.0 - p, p])

    def predict(self, X):
        proba = self.predict_proba(X)  # checks that the estimator is fitted first
        return self.classes_[np.argmax(proba, axis=1)]
