#!/usr/bin/python3
"""Referees `pipe run bench/fem/clamped_block.yaml` against FEniCSx as a user meets both: two
whole processes on the same TetGen mesh files, run interleaved (A B A B ...), medians of at
least 5, each side's own solve time beside the whole process's wall and CPU time.

    /usr/bin/python3 bench/fem/compare_fenicsx.py build/bin/pipe [OTHER_PIPE ...] --meshes-dir DIR
        [--meshes block_20k block_80k] [--repeats 5]

Several `pipe` binaries (say main's and a branch's) run in the same interleaving, each against
the same FEniCSx runs.

DIR holds the meshes bench_fem writes (block_5k/20k/80k .node/.ele; `PIPE_FEM_BENCH_DIR=DIR
build/bench/bench_fem --benchmark_filter=clamped_block`). Same problem both sides, as in
bench_clamped_block.cpp: compressible Neo-Hookean W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2,
E = 1 MPa, nu = 0.35, P1 elements, quadrature degree 1, bottom face (z = 0) fixed, top face
(z = 0.06 m) moved 6 mm down and held laterally in one load step, Newton with a direct solver
(CHOLMOD both sides unless FENICSX_SOLVER names another) to a residual of 1e-10 of the force
scale (pipe) or relative to the first residual (PETSc's rtol; its atol 1e-12). The reaction is
the z-sum of the residual on the top face's dofs (FEniCSx) and the top region's reaction (pipe).
The peer runs with the OPENBLAS_* variables of this shell removed; `pipe` with the environment
as it is. A first FEniCSx run compiles its forms (cached in ~/.cache/fenics), so one untimed run
of each side comes first. Needs Debian's python3-dolfinx.
"""
import argparse
import csv
import json
import os
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from referee import peer_environment, timed  # noqa: E402

import numpy as np
import ufl
from dolfinx import fem, mesh
from dolfinx.fem.petsc import NonlinearProblem
from dolfinx.nls.petsc import NewtonSolver
from mpi4py import MPI
from petsc4py import PETSc


def read_tetgen(base):
    with open(base + ".node") as f:
        rows = [l.split() for l in f if l.strip() and not l.startswith("#")]
    n = int(rows[0][0])
    points = np.array([[float(v) for v in r[1:4]] for r in rows[1:n + 1]])
    first = int(rows[1][0])
    with open(base + ".ele") as f:
        rows = [l.split() for l in f if l.strip() and not l.startswith("#")]
    m = int(rows[0][0])
    cells = np.array([[int(v) - first for v in r[1:5]] for r in rows[1:m + 1]], dtype=np.int64)
    return points, cells


def solve(base, solver_type):
    points, cells = read_tetgen(base)
    domain = ufl.Mesh(ufl.VectorElement("Lagrange", ufl.tetrahedron, 1))
    msh = mesh.create_mesh(MPI.COMM_WORLD, cells, points, domain)
    V = fem.VectorFunctionSpace(msh, ("Lagrange", 1))
    E, nu = 1e6, 0.35
    mu = E / (2 * (1 + nu))
    lmbda = E * nu / ((1 + nu) * (1 - 2 * nu))
    u = fem.Function(V)
    v = ufl.TestFunction(V)
    F = ufl.Identity(3) + ufl.grad(u)
    J = ufl.det(F)
    psi = mu / 2 * (ufl.tr(F.T * F) - 3) - mu * ufl.ln(J) + lmbda / 2 * ufl.ln(J) ** 2
    dx = ufl.Measure("dx", domain=msh, metadata={"quadrature_degree": 1})
    Pi = psi * dx
    residual = ufl.derivative(Pi, u, v)
    jacobian = ufl.derivative(residual, u, ufl.TrialFunction(V))

    bottom = fem.locate_dofs_geometrical(V, lambda x: np.isclose(x[2], 0.0, atol=1e-9))
    top = fem.locate_dofs_geometrical(V, lambda x: np.isclose(x[2], 0.06, atol=1e-9))
    zero = fem.Function(V)
    down = fem.Function(V)
    down.interpolate(lambda x: np.vstack([0 * x[0], 0 * x[0], -0.006 + 0 * x[0]]))
    bcs = [fem.dirichletbc(zero, bottom), fem.dirichletbc(down, top)]

    problem = NonlinearProblem(residual, u, bcs, J=jacobian)
    newton = NewtonSolver(MPI.COMM_WORLD, problem)
    newton.convergence_criterion = "residual"
    newton.rtol = 1e-10
    newton.atol = 1e-12
    newton.max_it = 50
    ksp = newton.krylov_solver
    opts = PETSc.Options()
    prefix = ksp.getOptionsPrefix()
    opts[f"{prefix}ksp_type"] = "preonly"
    if solver_type == "cholmod":
        opts[f"{prefix}pc_type"] = "cholesky"
        opts[f"{prefix}pc_factor_mat_solver_type"] = "cholmod"
    else:
        opts[f"{prefix}pc_type"] = "lu"
        opts[f"{prefix}pc_factor_mat_solver_type"] = solver_type
    ksp.setFromOptions()

    start = time.perf_counter()
    iterations, converged = newton.solve(u)
    seconds = time.perf_counter() - start
    assert converged

    # Reaction: the residual vector without boundary conditions, summed over the top z-dofs.
    b = fem.petsc.assemble_vector(fem.form(residual))
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    values = b.getArray()
    reaction = float(np.sum(values[3 * top + 2]))
    return {"tets": len(cells), "newton_iterations": int(iterations), "solve_s": seconds, "reaction_top_z_N": reaction}


def pipe_result(run_dir):
    """Newton iterations, solve seconds and top reaction of a `pipe run` of clamped_block.yaml (the
    stage logs its Newton time; outputs hold no times, so that reruns reproduce them)."""
    newton = re.search(r"Newton: (\d+) iterations, ([0-9.]+) s", (run_dir / "log.txt").read_text())
    with open(run_dir / "outputs" / "solve" / "reactions.csv") as f:
        reaction = next(float(row["fz"]) for row in csv.DictReader(f) if row["region"] == "top")
    return {"newton_iterations": int(newton.group(1)), "solve_s": float(newton.group(2)), "reaction_top_z_N": reaction}


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--peer":  # one FEniCSx solve, as its own process
        result = solve(sys.argv[2], os.environ.get("FENICSX_SOLVER", "cholmod"))
        Path(sys.argv[3]).write_text(json.dumps(result))
        return
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pipes", nargs="+", help="path to build/bin/pipe (several: each is timed)")
    parser.add_argument("--meshes-dir", required=True, help="directory holding the meshes bench_fem wrote")
    parser.add_argument("--meshes", dest="labels", nargs="*", default=["block_20k", "block_80k"])
    parser.add_argument("--repeats", type=int, default=5, help="runs of each side (interleaved); at least 5")
    args = parser.parse_args()
    if args.repeats < 5:
        sys.exit("--repeats must be at least 5: a median of fewer runs on a shared machine says little")
    graph = Path(__file__).resolve().parent / "clamped_block.yaml"
    peer_env, removed = peer_environment()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {os.cpu_count()} cores; "
          f"peer without {', '.join(removed) or 'no OPENBLAS_ variables'}; solver {os.environ.get('FENICSX_SOLVER', 'cholmod')}",
          flush=True)
    print(f"{'mesh':<11}{'side':<9}{'wall s':>8}{'cpu s':>8}{'solve s':>9}{'Newton':>7}{'reaction N':>20}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for label in args.labels:
            base = Path(args.meshes_dir) / label
            if not (base.with_suffix(".ele")).exists():
                sys.exit(f"{base}.ele: no such mesh (bench_fem writes it)")
            sides = [f"pipe{i + 1 if len(args.pipes) > 1 else ''}" for i in range(len(args.pipes))]
            runs = {side: [] for side in sides + ["FEniCSx"]}
            for rep in range(args.repeats + 1):  # the first of each side is untimed: FEniCSx's form compilation
                for side, pipe in zip(sides, args.pipes):
                    out = tmp / f"{label}-{side}-{rep}"
                    wall, cpu = timed([pipe, "run", str(graph), "--no-cache", "--set", f"load.path={base}", "--out", str(out)],
                                      os.environ.copy())
                    if rep:
                        runs[side].append({"wall": wall, "cpu": cpu, **pipe_result(out)})
                out = tmp / f"{label}-peer-{rep}.json"
                wall, cpu = timed(["/usr/bin/python3", __file__, "--peer", str(base), str(out)], peer_env)
                if rep:
                    runs["FEniCSx"].append({"wall": wall, "cpu": cpu, **json.loads(out.read_text())})
            median = {side: {k: statistics.median(r[k] for r in results) for k in ("wall", "cpu", "solve_s")}
                      for side, results in runs.items()}
            for side, results in runs.items():
                med = median[side]
                print(f"{label:<11}{side:<9}{med['wall']:>8.2f}{med['cpu']:>8.2f}{med['solve_s']:>9.2f}"
                      f"{results[0]['newton_iterations']:>7}{results[0]['reaction_top_z_N']:>20.10f}", flush=True)
            theirs = runs["FEniCSx"][0]["reaction_top_z_N"]
            for side in sides:
                ours = runs[side][0]["reaction_top_z_N"]
                print(f"{label:<11}{side} is {median['FEniCSx']['wall'] / median[side]['wall']:.2f}x faster whole process, "
                      f"{median['FEniCSx']['solve_s'] / median[side]['solve_s']:.2f}x in the solve (medians of {args.repeats}); "
                      f"reactions differ by {abs(ours - theirs) / abs(theirs):.2e} relative", flush=True)
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
