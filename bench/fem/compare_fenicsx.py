#!/usr/bin/python3
"""Solves the clamped-block benchmark with FEniCSx on the meshes bench_fem wrote, and prints both
solvers' times and reactions side by side.

Same problem as bench_clamped_block.cpp: compressible Neo-Hookean
W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2, E = 1 MPa, nu = 0.35, P1 elements, quadrature
degree 1, bottom face (z = 0) fixed, top face (z = 0.06 m) moved 6 mm down and held laterally in
one load step, Newton with a direct solver. The reaction is the z-sum of the residual on the top
face's dofs.

Usage: /usr/bin/python3 compare_fenicsx.py [DIR]   (DIR: where bench_fem wrote block_*.node/.ele
and block_*.json; default ./fem-block, or $PIPE_FEM_BENCH_DIR)
"""
import json
import os
import sys
import time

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


def main():
    directory = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("PIPE_FEM_BENCH_DIR", "fem-block")
    solver_type = os.environ.get("FENICSX_SOLVER", "cholmod")
    print(f"{'mesh':10} {'tets':>7} | {'pipe it':>7} {'pipe s':>8} {'pipe reaction N':>18} | "
          f"{'FEniCSx it':>10} {'FEniCSx s':>9} {'FEniCSx reaction N':>18} | {'rel. diff':>9}")
    for label in ["block_5k", "block_20k", "block_80k"]:
        base = os.path.join(directory, label)
        if not os.path.exists(base + ".ele"):
            continue
        ours = json.load(open(base + ".json"))
        theirs = solve(base, solver_type)
        diff = abs(ours["reaction_top_z_N"] - theirs["reaction_top_z_N"]) / abs(theirs["reaction_top_z_N"])
        print(f"{label:10} {theirs['tets']:7d} | {ours['newton_iterations']:7d} {ours['solve_s']:8.3f} "
              f"{ours['reaction_top_z_N']:18.10f} | {theirs['newton_iterations']:10d} {theirs['solve_s']:9.3f} "
              f"{theirs['reaction_top_z_N']:18.10f} | {diff:9.2e}", flush=True)


if __name__ == "__main__":
    main()
