#!/usr/bin/python3
"""Trains and applies scikit-learn's RandomForestClassifier and `handseg forest` on the same
.npy files, with the closest settings (60 trees, depth 20, min 10 points, 15 features per node,
60 % of the points per tree), and prints times, held-out F1 and the ratios: scikit-learn's
predict (averaged leaf probabilities) against `handseg forest predict --probabilities`, and
both under the thesis's majority vote.

Usage (Debian's python3-sklearn; files from benchmarks' make_benchmark_table):
  make_benchmark_table 200000 train.npy train_labels.npy 1
  make_benchmark_table 307200 test.npy test_labels.npy 2
  /usr/bin/python3 benchmarks/compare/sklearn_forest.py HANDSEG \
      train.npy train_labels.npy test.npy test_labels.npy
"""

import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.ensemble import RandomForestClassifier
from sklearn.metrics import accuracy_score, f1_score


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    handseg, x_train, y_train, x_test, y_test = sys.argv[1:]
    xt, yt = np.load(x_train), np.load(y_train)
    xv, yv = np.load(x_test), np.load(y_test)

    # handseg first: right after scikit-learn's calls the handseg process ran slower (predict
    # 1.65 s against 1.26 s before them, one run each; its worker threads may still be busy).
    with tempfile.TemporaryDirectory() as folder:
        model, votes = os.path.join(folder, "m.model"), os.path.join(folder, "votes.npy")
        start = time.perf_counter()
        subprocess.run(
            [handseg, "forest", "train", x_train, "--labels", y_train, "--model", model, "--quiet"],
            check=True,
        )
        hs_train = time.perf_counter() - start
        start = time.perf_counter()
        subprocess.run([handseg, "forest", "predict", model, x_test, "--out", votes], check=True)
        hs_votes = time.perf_counter() - start
        hs_predicted = np.load(votes) > 30
        hs_f1, hs_accuracy = f1_score(yv, hs_predicted), accuracy_score(yv, hs_predicted)
        probabilities = os.path.join(folder, "probabilities.npy")
        start = time.perf_counter()
        subprocess.run(
            [
                handseg,
                "forest",
                "predict",
                model,
                x_test,
                "--out",
                probabilities,
                "--probabilities",
            ],
            check=True,
        )
        hs_soft_time = time.perf_counter() - start
        # scikit-learn's predict: class 1 where its probability is the larger (ties: class 0).
        hs_soft = np.load(probabilities) > 0.5
        hs_soft_f1, hs_soft_accuracy = f1_score(yv, hs_soft), accuracy_score(yv, hs_soft)

    forest = RandomForestClassifier(
        n_estimators=60,
        max_depth=20,
        min_samples_split=10,
        max_features=15,
        bootstrap=True,
        max_samples=0.6,
        criterion="entropy",
        n_jobs=2,
        random_state=1,
    )
    start = time.perf_counter()
    forest.fit(xt, yt)
    sk_train = time.perf_counter() - start
    start = time.perf_counter()
    sk_predicted = forest.predict(xv)
    sk_votes = time.perf_counter() - start
    sk_f1 = f1_score(yv, sk_predicted)
    sk_accuracy = accuracy_score(yv, sk_predicted)
    # The thesis's rule on scikit-learn's trees: each tree votes its leaf's majority class, the
    # point is positive with more than half of the votes (handseg's votes > 30 of 60).
    sk_hard = (
        sum((tree.predict_proba(xv)[:, 1] > 0.5).astype(int) for tree in forest.estimators_) > 30
    )

    print(f"{'':24}{'handseg':>12}{'scikit-learn':>14}{'ratio':>8}")
    print(f"{'train (s)':24}{hs_train:12.1f}{sk_train:14.1f}{sk_train / hs_train:7.1f}x")
    print(f"{'votes, incl. loading (s)':24}{hs_votes:12.2f}{sk_votes:14.2f}", end="")
    print(f"{sk_votes / hs_votes:7.1f}x")
    print(
        f"{'soft votes (s)':24}{hs_soft_time:12.2f}{sk_votes:14.2f}{sk_votes / hs_soft_time:7.1f}x"
        "   (handseg --probabilities against predict)"
    )
    print(
        f"{'F1, soft votes':24}{hs_soft_f1:12.4f}{sk_f1:14.4f}"
        "   (both average leaf probabilities, > 0.5)"
    )
    print(f"{'accuracy, soft votes':24}{hs_soft_accuracy:12.4f}{sk_accuracy:14.4f}")
    print(
        f"{'F1, majority votes':24}{hs_f1:12.4f}{f1_score(yv, sk_hard):14.4f}"
        "   (both: votes > 30 of 60, the thesis's rule)"
    )
    print(f"{'accuracy, majority votes':24}{hs_accuracy:12.4f}{accuracy_score(yv, sk_hard):14.4f}")
    print(
        "handseg's times include process start and reading the .npy files; scikit-learn's do not."
    )


if __name__ == "__main__":
    main()
