"""Sparse direct solvers on the FEM's own tangents: factorisation time and fill, side by side.

Usage::

    python benchmarks/fem_solvers.py dump [--dir DIR]      # with softridge's venv: tangents from real solves
    python benchmarks/fem_solvers.py compare [--dir DIR]   # any venv with numpy/scipy (+ the candidates)

``dump`` runs the default ``softridge.fem.solve`` on the paper's scene (gamma_l/2gamma_s = 0.8) at lam = 0.75,
1, 1.5 and 2 and stores, for each level of the nested solve, the first and the last scaled free-dof tangent
D K D that SuperLU factorises there (exactly the matrix ``softridge.fem.solver`` factorises) as
DIR/lam<lam>_level<k>_<first|last>.npz, and prints how many factorisations each level made.  ``compare``
factorises every stored matrix with each solver available in the running interpreter and prints one markdown
row per (matrix, solver): factorisation time (best of 3; for PARDISO and UMFPACK analysis + factorisation, and
the numerical factorisation alone with the analysis reused, as the FEM's pattern is fixed and only the values
change), fill (nnz(L) + nnz(U), or PARDISO's reported factor size), the relative residual ||A x - b|| / ||b||
of one solve.  Candidates: SuperLU (scipy.sparse.linalg.splu) with the orderings COLAMD (what the FEM uses),
MMD_AT_PLUS_A and NATURAL after a reverse Cuthill-McKee permutation; UMFPACK (scikit-umfpack,
``scikits.umfpack.splu``, or, without it, the system's libumfpack through ctypes, e.g. Debian's
libsuitesparse-dev); PARDISO (pypardiso, MKL).  Install the candidates in a separate venv (they are not
dependencies of softridge): ``python3 -m venv /tmp/solvers && /tmp/solvers/bin/pip install numpy scipy
pypardiso``.

Timings are wall-clock on a shared machine: compare rows of one run, not runs.
"""

from __future__ import annotations

import argparse
import glob
import itertools
import os
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

DIR = "/tmp/fem_tangents"


def dump(directory, stretches=(0.75, 1.0, 1.5, 2.0)):
    from softridge import fem
    from softridge.fem import solver
    from softridge.scene import PAPER_SCENE as P

    os.makedirs(directory, exist_ok=True)
    captured = []
    orig = solver.spla.splu

    def capture(A, *a, **k):
        captured.append(A.copy())
        return orig(A, *a, **k)

    solver.spla.splu = capture
    try:
        for lam in stretches:
            captured.clear()
            r = fem.solve(P.replace(stretch=lam, gamma_l=2 * 0.8 * P.gamma_s))  # the default solve
            print(f"# lam {lam:g}: {r.timings['n_factor']} factorisations, per level "
                  + ", ".join(f"{v['level']}: {v['factorisations']}" for v in r.timings["levels"]), flush=True)
            # the levels come in turn, each with its own size
            for level, (_, group) in enumerate(itertools.groupby(captured, key=lambda A: A.shape)):
                group = list(group)
                for tag, A in (("first", group[0]), ("last", group[-1]))[: 2 if len(group) > 1 else 1]:
                    A = A.tocsc()
                    name = f"lam{lam:g}_level{level}_{tag}"
                    np.savez(os.path.join(directory, name + ".npz"), data=A.data, indices=A.indices,
                             indptr=A.indptr, shape=A.shape)
                    print(name, A.shape[0], A.nnz, f"({len(group)} factorisations of this size)", flush=True)
    finally:
        solver.spla.splu = orig


def _load(path):
    z = np.load(path)
    return sp.csc_matrix((z["data"], z["indices"], z["indptr"]), shape=tuple(z["shape"]))


def _best(f, n=3):
    best, out = np.inf, None
    for _ in range(n):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def _superlu(A, b, spec, rcm=False):
    if rcm:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        perm = reverse_cuthill_mckee(A.tocsr(), symmetric_mode=True)
        A = A[perm][:, perm].tocsc()
        b = b[perm]
    t, lu = _best(lambda: spla.splu(A, permc_spec=spec, diag_pivot_thresh=0.1,
                                    options={"SymmetricMode": True}))
    x = lu.solve(b)
    return t, lu.L.nnz + lu.U.nnz, np.linalg.norm(A @ x - b) / np.linalg.norm(b)


def _umfpack(A, b):
    import scikits.umfpack as um

    t, lu = _best(lambda: um.splu(A))
    x = lu.solve(b)
    return t, lu.L.nnz + lu.U.nnz, np.linalg.norm(A @ x - b) / np.linalg.norm(b)


_UMF_CONTROL, _UMF_INFO, _UMF_LNZ, _UMF_UNZ, _UMF_A = 20, 90, 43, 44, 0  # umfpack.h


def _libumfpack():
    """The system's UMFPACK (SuiteSparse, e.g. Debian's libsuitesparse-dev) through ctypes, or None."""
    import ctypes
    import ctypes.util

    name = ctypes.util.find_library("umfpack")
    if name is None:
        return None
    lib = ctypes.CDLL(name)
    ip, dp, vp = (np.ctypeslib.ndpointer(t, flags="C") for t in (np.int32, np.float64, np.float64))
    pp = ctypes.POINTER(ctypes.c_void_p)
    lib.umfpack_di_defaults.argtypes = [dp]
    lib.umfpack_di_symbolic.argtypes = [ctypes.c_int, ctypes.c_int, ip, ip, dp, pp, dp, dp]
    lib.umfpack_di_numeric.argtypes = [ip, ip, dp, ctypes.c_void_p, pp, dp, dp]
    lib.umfpack_di_solve.argtypes = [ctypes.c_int, ip, ip, dp, dp, vp, ctypes.c_void_p, dp, dp]
    lib.umfpack_di_free_symbolic.argtypes = lib.umfpack_di_free_numeric.argtypes = [pp]
    return lib


def _umfpack_ctypes(A, b, reuse=False):
    """UMFPACK's own analysis + factorisation (default control: AMD/COLAMD, its auto strategy); ``reuse``:
    the numerical factorisation alone, the symbolic analysis of the fixed pattern reused."""
    import ctypes

    lib = _libumfpack()
    A = A.tocsc()
    A.sort_indices()
    Ap, Ai = A.indptr.astype(np.int32), A.indices.astype(np.int32)
    Ax = np.ascontiguousarray(A.data)
    control, info = np.zeros(_UMF_CONTROL), np.zeros(_UMF_INFO)
    lib.umfpack_di_defaults(control)
    n = A.shape[0]

    def symbolic():
        sym = ctypes.c_void_p()
        if lib.umfpack_di_symbolic(n, n, Ap, Ai, Ax, ctypes.byref(sym), control, info) != 0:
            raise RuntimeError(f"umfpack_di_symbolic status {info[0]:g}")
        return sym

    def numeric(sym):
        num = ctypes.c_void_p()
        if lib.umfpack_di_numeric(Ap, Ai, Ax, sym, ctypes.byref(num), control, info) != 0:
            raise RuntimeError(f"umfpack_di_numeric status {info[0]:g}")
        return num

    sym = symbolic()
    keep = []

    def factor():
        s_ = sym if reuse else symbolic()
        keep.append(numeric(s_))
        if not reuse:
            lib.umfpack_di_free_symbolic(ctypes.byref(s_))
        return keep[-1]

    t, num = _best(factor)
    fill = int(info[_UMF_LNZ] + info[_UMF_UNZ])  # both with the diagonal, as SuperLU's L.nnz + U.nnz
    x = np.zeros(n)
    lib.umfpack_di_solve(_UMF_A, Ap, Ai, Ax, x, np.ascontiguousarray(b), num, control, info)
    for num_ in keep:
        lib.umfpack_di_free_numeric(ctypes.byref(num_))
    lib.umfpack_di_free_symbolic(ctypes.byref(sym))
    return t, fill, np.linalg.norm(A @ x - b) / np.linalg.norm(b)


def _pardiso(A, b, reuse=False):
    import pypardiso

    Ar = A.tocsr()

    def run():
        ps = pypardiso.PyPardisoSolver(mtype=11)
        ps.factorize(Ar)
        return ps

    t, ps = _best(run)
    if reuse:  # numerical factorisation only (phase 22), the analysis of the same pattern reused
        ps.set_phase(22)
        t, _ = _best(lambda: ps._call_pardiso(Ar, np.zeros_like(b)))
        ps.set_phase(33)
        x = ps._call_pardiso(Ar, b)
    else:
        x = ps.solve(Ar, b)
    fill = int(ps.iparm[17]) if hasattr(ps, "iparm") else -1  # iparm(18): nonzeros in the factors
    return t, fill, np.linalg.norm(Ar @ x - b) / np.linalg.norm(b)


def compare(directory):
    solvers = [("SuperLU COLAMD (FEM)", lambda A, b: _superlu(A, b, "COLAMD")),
               ("SuperLU MMD_AT_PLUS_A", lambda A, b: _superlu(A, b, "MMD_AT_PLUS_A")),
               ("SuperLU RCM + NATURAL", lambda A, b: _superlu(A, b, "NATURAL", rcm=True))]
    try:
        import scikits.umfpack  # noqa: F401
        solvers.append(("UMFPACK (scikit-umfpack)", _umfpack))
    except ImportError as exc:
        print(f"# scikit-umfpack unavailable: {exc}", file=sys.stderr)
        if _libumfpack() is not None:
            solvers.append(("UMFPACK (system libumfpack, ctypes)", _umfpack_ctypes))
            solvers.append(("UMFPACK, analysis reused", lambda A, b: _umfpack_ctypes(A, b, reuse=True)))
    try:
        import pypardiso  # noqa: F401
        solvers.append(("PARDISO (pypardiso)", _pardiso))
        solvers.append(("PARDISO, analysis reused", lambda A, b: _pardiso(A, b, reuse=True)))
    except ImportError as exc:
        print(f"# PARDISO unavailable: {exc}", file=sys.stderr)
    print("| matrix | n | nnz(A) | solver | factorisation [s] | fill nnz(L+U) | residual |")
    print("|---|---:|---:|---|---:|---:|---:|")
    for path in sorted(glob.glob(os.path.join(directory, "*.npz"))):
        A = _load(path)
        b = np.random.default_rng(0).standard_normal(A.shape[0])
        name = os.path.basename(path)[:-4]
        for label, f in solvers:
            try:
                t, fill, res = f(A, b)
                print(f"| {name} | {A.shape[0]} | {A.nnz} | {label} | {t:.4f} | {fill} | {res:.1e} |", flush=True)
            except Exception as exc:  # a solver that fails on a matrix is a result too
                print(f"| {name} | {A.shape[0]} | {A.nnz} | {label} | failed: {type(exc).__name__}: {exc} | | |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=("dump", "compare"))
    ap.add_argument("--dir", default=DIR)
    args = ap.parse_args(argv)
    (dump if args.what == "dump" else compare)(args.dir)


if __name__ == "__main__":
    main()
