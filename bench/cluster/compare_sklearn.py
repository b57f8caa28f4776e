#!/usr/bin/python3
"""Compares pipe's K-means with scikit-learn's on the same data (same machine, same k, same
number of k-means++ restarts, same tolerance and iteration cap).

    /usr/bin/python3 bench/cluster/compare_sklearn.py build/bench/bench_cluster [--restarts 10]

Writes the benchmark data with `bench_cluster --write-data`, fits both, prints inertia and
wall time (mean inertia and median time over --seeds fits). Needs Debian's python3-sklearn and libopenblas0-pthread (with the reference BLAS
scikit-learn is several times slower and the comparison means nothing).
"""
import argparse
import json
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
    return float(np.mean(inertias)), float(np.median(times))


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
    return float(np.mean(inertias)), float(np.median(times)), "/".join(sorted(methods))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("binary", help="path to build/bench/bench_cluster")
    parser.add_argument("--clusters", type=int, default=21)
    parser.add_argument("--restarts", type=int, default=10)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3, help="fits per implementation, each with its own seed")
    args = parser.parse_args()

    blas = [f"{i['internal_api']} {i.get('version', '')} ({i.get('threading_layer', '')}, {i['num_threads']} threads)"
            for i in threadpool_info() if i["user_api"] == "blas"]
    print(f"scikit-learn BLAS: {', '.join(blas) or 'unknown'}; {args.seeds} seeds, {args.restarts} restarts, "
          f"mean inertia, median seconds", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.binary, "--write-data", tmp], check=True)
        print(f"{'data':<28}{'implementation':<26}{'inertia':>20}{'seconds':>10}{'speed-up':>10}")
        for name in ("forces", "lowdim"):
            path = Path(tmp) / f"{name}.npy"
            points = np.load(path)
            label = f"{name} {points.shape[0]}x{points.shape[1]}"
            rows = []
            for algorithm in ("lloyd", "elkan"):
                inertia, seconds = sklearn_fit(points, args.clusters, args.restarts, algorithm, args.seeds)
                rows.append((f"sklearn {algorithm}", inertia, seconds))
            inertia, seconds, method = pipe_fit(args.binary, path, args.clusters, args.restarts, args.threads, "auto",
                                                args.seeds)
            fastest_sklearn = min(r[2] for r in rows)
            best_sklearn_inertia = min(r[1] for r in rows)
            for implementation, sk_inertia, sk_seconds in rows:
                print(f"{label:<28}{implementation:<26}{sk_inertia:>20.6f}{sk_seconds:>10.3f}", flush=True)
            print(f"{label:<28}{'pipe ' + method:<26}{inertia:>20.6f}{seconds:>10.3f}"
                  f"{fastest_sklearn / seconds:>9.1f}x", flush=True)
            print(f"{'':<28}mean inertia {(inertia / best_sklearn_inertia - 1) * 100:+.4f}% against scikit-learn's "
                  f"better mean; speed-up against its faster algorithm", flush=True)


if __name__ == "__main__":
    main()
