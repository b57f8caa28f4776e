#!/usr/bin/python3
"""Referees `pipe exec cluster.kmeans` against scikit-learn's KMeans as a user meets both: two
whole processes on the same input files, run interleaved (A B A B ...), with the same k,
k-means++ restarts, tolerance, iteration cap and thread count.

    /usr/bin/python3 bench/cluster/compare_sklearn.py build/bin/pipe build/bench/bench_cluster \\
        [--restarts 4] [--repeats 5]

The data come from `bench_cluster --write-data` (deterministic) and are written once as a
VertexForces directory (the format `pipe` reads; scikit-learn's process loads the same
`.npy` files). Each process is timed whole: start-up, reading, the fit and writing the result.
Inertia is computed here, the same way for both, from the labels and centroids each wrote.
The peer runs with the OPENBLAS_* variables of this shell removed (they tune OpenBLAS for
another CPU and slow scikit-learn down); `pipe` runs with the environment as it is. Needs
Debian's python3-sklearn and libopenblas0-pthread (the peer prints the BLAS it loaded).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from referee import peer_environment, timed  # noqa: E402

import numpy as np

PEER = r"""
import json, sys
from pathlib import Path
import numpy as np
from sklearn.cluster import KMeans
from threadpoolctl import threadpool_info
data, out, k, restarts, tol, max_iter, seed, algorithm = sys.argv[1:9]
index = json.loads((Path(data) / "index.json").read_text())
frames = np.vstack([np.load(Path(data) / f"{d['prefix']}_magnitude.npy") for d in index["demos"]])
model = KMeans(n_clusters=int(k), n_init=int(restarts), init="k-means++", tol=float(tol),
               max_iter=int(max_iter), algorithm=algorithm, random_state=int(seed)).fit(frames)
Path(out).mkdir()
np.save(Path(out) / "labels.npy", model.labels_.astype(np.float64))
np.save(Path(out) / "centroids.npy", model.cluster_centers_)
blas = [f"{i['internal_api']} {i.get('version', '')} {i.get('threading_layer', '')} {i['num_threads']} threads"
        for i in threadpool_info() if i["user_api"] == "blas"]
(Path(out) / "blas.txt").write_text(", ".join(blas))
"""


def write_vertex_forces(frames, demos, directory):
    """frames (demos * n) x vertices as pipe's VertexForces directory, one block per demo."""
    directory.mkdir()
    per_demo = frames.shape[0] // demos
    np.save(directory / "vertices.npy", np.zeros((frames.shape[1], 3)))
    entries = []
    for d in range(demos):
        block = np.ascontiguousarray(frames[d * per_demo:(d + 1) * per_demo])
        prefix = f"{d:04d}"
        np.save(directory / f"{prefix}_time.npy", np.arange(per_demo, dtype=np.float64) / 100.0)
        np.save(directory / f"{prefix}_magnitude.npy", block)
        np.save(directory / f"{prefix}_contact_total.npy", block.sum(axis=1))
        entries.append({"demo_id": f"demo{d}", "prefix": prefix})
    (directory / "index.json").write_text(json.dumps({"type": "VertexForces", "mesh_name": "bench", "demos": entries}))


def inertia(frames, labels, centroids):
    return float(((frames - centroids[labels.astype(int)]) ** 2).sum())


def pipe_labels(out):
    index = json.loads((out / "index.json").read_text())
    labels = np.concatenate([np.load(out / f"labels_{i}.npy").ravel() for i in range(len(index["demo_ids"]))])
    return labels, np.load(out / "centroids.npy")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pipe", help="path to build/bin/pipe")
    parser.add_argument("bench_cluster", help="path to build/bench/bench_cluster (writes the data)")
    parser.add_argument("--clusters", type=int, default=21)
    parser.add_argument("--restarts", type=int, default=4)
    parser.add_argument("--tolerance", type=float, default=1e-4)
    parser.add_argument("--max-iterations", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5, help="runs of each side (interleaved); at least 5")
    parser.add_argument("--algorithm", default="lloyd", choices=["lloyd", "elkan"], help="scikit-learn's algorithm")
    parser.add_argument("--data", nargs="*", default=["forces", "lowdim"], choices=["forces", "lowdim"])
    args = parser.parse_args()
    if args.repeats < 5:
        sys.exit("--repeats must be at least 5: a median of fewer runs on a shared machine says little")

    threads = os.cpu_count()
    peer_env, removed = peer_environment()
    peer_env["OMP_NUM_THREADS"] = peer_env["OPENBLAS_NUM_THREADS"] = str(threads)
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {threads} threads each side; "
          f"k {args.clusters}, {args.restarts} restarts, tol {args.tolerance}, max_iter {args.max_iterations}; "
          f"peer without {', '.join(removed) or 'no OPENBLAS_ variables'}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        subprocess.run([args.bench_cluster, "--write-data", str(tmp / "raw")], check=True)
        print(f"{'data':<22}{'side':<24}{'wall s (median)':>16}{'cpu s':>8}{'inertia':>16}")
        for name in args.data:
            frames = np.load(tmp / "raw" / f"{name}.npy")
            data = tmp / name
            write_vertex_forces(frames, 10, data)
            walls = {"pipe": [], "scikit-learn": []}
            cpus = {"pipe": [], "scikit-learn": []}
            inertias = {"pipe": [], "scikit-learn": []}
            blas = ""
            for rep in range(args.repeats):
                seed = rep
                out = tmp / f"{name}-pipe-{rep}"
                command = [args.pipe, "exec", "cluster.kmeans", "-i", f"forces={data}", "-o", f"clustering={out}",
                           "-p", f"clusters={args.clusters}", "-p", f"restarts={args.restarts}",
                           "-p", f"tolerance={args.tolerance}", "-p", f"max_iterations={args.max_iterations}",
                           "--seed", str(seed), "--threads", str(threads),
                           "--artifacts", str(tmp / f"{name}-artifacts-{rep}")]
                wall, cpu = timed(command, os.environ.copy())
                walls["pipe"].append(wall)
                cpus["pipe"].append(cpu)
                inertias["pipe"].append(inertia(frames, *pipe_labels(out)))

                out = tmp / f"{name}-peer-{rep}"
                command = ["/usr/bin/python3", "-c", PEER, str(data), str(out), str(args.clusters), str(args.restarts),
                           str(args.tolerance), str(args.max_iterations), str(seed), args.algorithm]
                wall, cpu = timed(command, peer_env)
                walls["scikit-learn"].append(wall)
                cpus["scikit-learn"].append(cpu)
                inertias["scikit-learn"].append(inertia(frames, np.load(out / "labels.npy"), np.load(out / "centroids.npy")))
                blas = (out / "blas.txt").read_text()
            label = f"{name} {frames.shape[0]}x{frames.shape[1]}"
            for side in ("pipe", "scikit-learn"):
                print(f"{label:<22}{side + (' ' + args.algorithm if side != 'pipe' else ''):<24}"
                      f"{statistics.median(walls[side]):>16.3f}{statistics.median(cpus[side]):>8.2f}"
                      f"{statistics.mean(inertias[side]):>16.6g}", flush=True)
            ratio = statistics.median(walls["scikit-learn"]) / statistics.median(walls["pipe"])
            relative = statistics.mean(inertias["pipe"]) / statistics.mean(inertias["scikit-learn"]) - 1
            print(f"{label:<22}pipe is {ratio:.2f}x faster (whole process, median of {args.repeats}); "
                  f"mean inertia {100 * relative:+.2f} % against the peer; peer BLAS: {blas}", flush=True)
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
