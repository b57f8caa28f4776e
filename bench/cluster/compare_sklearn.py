#!/usr/bin/python3
"""Compares pipe's K-means with scikit-learn's on the same data (same machine, same k, same
number of k-means++ restarts, same tolerance and iteration cap).

    /usr/bin/python3 bench/cluster/compare_sklearn.py build/bench/bench_cluster [--restarts 10]

Writes the benchmark data with `bench_cluster --write-data`, fits both with several seeds,
prints the mean inertia, how many fits found the best basin, and the median wall time. Needs
Debian's python3-sklearn and libopenblas0-pthread (with the reference BLAS scikit-learn is
several times slower and the comparison means nothing).
"""
import argparse
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
from sklearn.cluster import KMeans
from threadpoolctl import threadpool_info


# Best-of-restarts inertia is random (which seedings land in the good basin), so both sides fit
# with several seeds and report the mean inertia and the median wall time.
def sklearn_fit(points, clusters, restarts, algorithm, seeds):
    inertias, times = [], []
    for seed in range(seeds):
        model = KMeans(n_clusters=clusters, n_init=restarts, init="k-means++", tol=1e-4, max_iter=300,
                       algorithm=algorithm, random_state=seed)
        start = time.perf_counter()
        model.fit(points)
        times.append(time.perf_counter() - start)
        inertias.append(model.inertia_)
    return inertias, float(np.median(times))


def pipe_fit(binary, path, clusters, restarts, threads, method, seeds):
    inertias, times, methods = [], [], set()
    for seed in range(seeds):
        out = subprocess.run([binary, "--fit", str(path), "--clusters", str(clusters), "--restarts", str(restarts),
                              "--threads", str(threads), "--method", method, "--seed", str(seed)],
                             check=True, capture_output=True, text=True).stdout
        result = json.loads(out)
        inertias.append(result["inertia"])
        times.append(result["seconds"])
        methods.add(result["method"])
    return inertias, float(np.median(times)), "/".join(sorted(methods))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("binary", help="path to build/bench/bench_cluster")
    parser.add_argument("--clusters", type=int, default=21)
    parser.add_argument("--restarts", type=int, default=10)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3,
                        help="fits per implementation on the force frames, each with its own seed")
    parser.add_argument("--lowdim-seeds", type=int, default=20,
                        help="fits per implementation on the 3-D set (cheap, and its best-of-restarts inertia "
                             "varies more: whether a seeding finds the best basin is luck)")
    args = parser.parse_args()

    blas = [f"{i['internal_api']} {i.get('version', '')} ({i.get('threading_layer', '')}, {i['num_threads']} threads)"
            for i in threadpool_info() if i["user_api"] == "blas"]
    # Both sides share the machine with whatever else runs: the load average says how much.
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}; "
          f"scikit-learn BLAS: {', '.join(blas) or 'unknown'}; {args.restarts} restarts; mean inertia and median "
          f"seconds over the seeds; 'best' counts the fits within 0.01 % of the lowest inertia either side found",
          flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.binary, "--write-data", tmp], check=True)
        print(f"{'data':<28}{'implementation':<22}{'seeds':>6}{'inertia':>18}{'best':>7}{'seconds':>10}{'speed-up':>10}")
        for name, seeds in (("forces", args.seeds), ("lowdim", args.lowdim_seeds)):
            path = Path(tmp) / f"{name}.npy"
            points = np.load(path)
            label = f"{name} {points.shape[0]}x{points.shape[1]}"
            rows = []
            for algorithm in ("lloyd", "elkan"):
                inertias, seconds = sklearn_fit(points, args.clusters, args.restarts, algorithm, seeds)
                rows.append((f"sklearn {algorithm}", inertias, seconds))
            inertias, seconds, method = pipe_fit(args.binary, path, args.clusters, args.restarts, args.threads, "auto",
                                                 seeds)
            rows.append((f"pipe {method}", inertias, seconds))
            lowest = min(min(r[1]) for r in rows)
            fastest_sklearn = min(r[2] for r in rows[:2])
            for implementation, fit_inertias, fit_seconds in rows:
                best = sum(i <= lowest * (1 + 1e-4) for i in fit_inertias)
                speed_up = f"{fastest_sklearn / fit_seconds:>9.1f}x" if implementation.startswith("pipe") else ""
                print(f"{label:<28}{implementation:<22}{len(fit_inertias):>6}{np.mean(fit_inertias):>18.3f}"
                      f"{best:>7}{fit_seconds:>10.3f}{speed_up}", flush=True)
            better_sklearn = min(float(np.mean(r[1])) for r in rows[:2])
            print(f"{'':<28}mean inertia {(np.mean(inertias) / better_sklearn - 1) * 100:+.4f}% against scikit-learn's "
                  f"better mean; speed-up against its faster algorithm", flush=True)
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
