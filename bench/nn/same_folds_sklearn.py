#!/usr/bin/env python3
"""scikit-learn's classifiers on exactly the folds a `compatibility.yaml` run scored.

Referees the planner stages' logistic-regression baseline: each nn.train_planner stage lists the
windows it tested on (metrics `evaluated_windows`); this script trains on all other windows (the
stage's refit set: its training and validation folds) and tests on those, so the figures sit
beside `planner_folds/report.json` fold by fold. Features: the 159 post-condition columns of
outputs/windows/windows/post.npy and the one-hot current action, standardised on the training
rows (StandardScaler on all columns).

  /usr/bin/python3 bench/nn/same_folds_sklearn.py RUN_DIR [stage ...]

RUN_DIR is a `pipe run pipelines/compatibility.yaml --out RUN_DIR` directory; the stages default
to compatibility.yaml's five planner stages. Needs Debian's python3-sklearn.
"""
import csv
import json
import sys
import warnings
from pathlib import Path

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.linear_model import LogisticRegression
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

ACTIONS = 13  # the nn plugin's action vocabulary (actions.h)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    run = Path(sys.argv[1]) / "outputs"
    stages = sys.argv[2:] or ["planner"] + [f"planner_fold{k}" for k in range(1, 5)]
    windows = run / "windows" / "windows"
    post = np.load(windows / "post.npy")
    with open(windows / "labels.csv", newline="") as f:
        labels = list(csv.DictReader(f))
    current = np.array([int(r["action_index"]) for r in labels])
    following = np.array([int(r["next_action_index"]) for r in labels])
    if len(labels) != post.shape[0]:
        sys.exit(f"{windows}: {post.shape[0]} rows in post.npy but {len(labels)} in labels.csv")
    features = np.hstack([post, np.eye(ACTIONS)[current]])

    models = {
        "sklearn logistic regression C=1": lambda: LogisticRegression(C=1.0, max_iter=10000),
        "sklearn logistic regression C=0.1": lambda: LogisticRegression(C=0.1, max_iter=10000),
    }
    rows = {"pipe planner (8-d embedding)": [], "pipe logistic regression": [], "pipe current action alone": []}
    rows.update({name: [] for name in models})
    for stage in stages:
        metrics_file = run / stage / "metrics.json"
        metrics = json.loads(metrics_file.read_text())
        if "evaluated_windows" not in metrics:
            sys.exit(f"{metrics_file}: no 'evaluated_windows' (a run of an older pipe?)")
        test = np.zeros(len(labels), bool)
        test[np.array(metrics["evaluated_windows"], int)] = True
        rows["pipe planner (8-d embedding)"].append(metrics["accuracy"])
        rows["pipe logistic regression"].append(metrics["logistic_regression_accuracy"])
        rows["pipe current action alone"].append(metrics["current_action_baseline_accuracy"])
        for name, make in models.items():
            model = make_pipeline(StandardScaler(), make())
            with warnings.catch_warnings():
                warnings.simplefilter("error", ConvergenceWarning)  # a figure from an unconverged fit is no referee
                model.fit(features[~test], following[~test])
            rows[name].append(model.score(features[test], following[test]))
    print("stages: " + " ".join(stages))
    for name, accs in rows.items():
        print(f"{name:36} " + " ".join(f"{a:.3f}" for a in accs) +
              f"  mean {np.mean(accs):.3f} sd {np.std(accs, ddof=1):.3f}")


if __name__ == "__main__":
    main()
