"""Kernels of the simulator's hot path on Python floats (not public).

The sliding-mode law, the reference and the plant's projection are evaluated at every
sample on vectors of a few entries, where numpy's per-call overhead costs more than the
arithmetic.  The functions here lambdify the model's sympy expressions once per model and
partition (cached) with :mod:`math` scalars and common subexpressions eliminated, taking
and returning flat lists of floats; their callers (:mod:`sliding.controller`,
:mod:`sliding.reference`, :mod:`sliding.plant`) do the little that is left on lists.
"""

import numpy as np
import sympy as sp

__all__ = []

#: The compiled kernels, keyed by (model, independent coordinates, kind).
_CACHE = {}


def psi_jacobian(robot):
    """``psiJ(q, c) -> [psi..., J row-major...]`` (flat list of floats)."""
    key = (robot._key, None, "psiJ")
    found = _CACHE.get(key)
    if found is None:
        sym = robot.symbolic
        exprs = [sp.Float(e) if e.is_Number else e for M in (sym.psi, sym.J) for e in sp.Matrix(M)]
        found = _CACHE[key] = sp.lambdify(
            [list(sym.q), list(sym.constants)], exprs, modules="math", cse=True
        )
    return found


def constraint_residuals(robot):
    """``residuals(Q, dQ) -> (psi, J q')``, each ``(N, m)``, for the rows of ``Q, dQ``.

    The position and velocity residuals of the constraint along a whole trajectory in one
    call: the model's ``psi`` and ``J q'`` lambdified once per model (numpy, common
    subexpressions eliminated) and evaluated on the columns of ``Q`` and ``dQ`` (what
    :func:`sliding.simulate` reports as ``psi``, ``Jdq`` and the drift metrics).
    """
    key = (robot._key, None, "residuals")
    found = _CACHE.get(key)
    if found is None:
        sym = robot.symbolic
        m = robot.m
        J, dq = sp.Matrix(sym.J), sp.Matrix(sym.dq)
        exprs = list(sp.Matrix(sym.psi)) + list(J * dq)
        fun = sp.lambdify(
            [list(sym.q), list(sym.dq), list(sym.constants)], exprs, modules="numpy", cse=True
        )
        cl = robot._cl

        def residuals(Q, dQ):
            out = np.empty((Q.shape[0], 2 * m))
            with np.errstate(all="ignore"):  # a diverged row gives NaN, reported as such
                vals = fun(list(Q.T), list(dQ.T), cl)
            for j, v in enumerate(vals):
                out[:, j] = v  # a constant entry broadcasts
            return out[:, :m], out[:, m:]

        found = _CACHE[key] = residuals
    return found


def reference_kernels(robot):
    """``(psiJ(q, c), point(q, dq1, ddq1, lam, c))`` returning flat lists of floats.

    ``psiJ`` gives ``[psi..., J row-major...]`` (Newton's method); ``point`` gives
    ``[J..., q'..., q''..., f...]`` with ``q' = L q1'``, ``q'' = L q1'' + L' q1'`` and
    ``f = J^T lambda``.  The model's expressions lambdified once per model and partition
    with :mod:`math` scalars (common subexpressions eliminated), so that the reference is
    evaluated on Python floats throughout.
    """
    key = (robot._key, robot.independent, "reference")
    found = _CACHE.get(key)
    if found is None:
        sym, red = robot.symbolic, robot.reduced_symbolic
        q, c = list(sym.q), list(sym.constants)
        k = red.L.shape[1]
        dq1 = [sp.Dummy(f"dq1_{i}") for i in range(k)]
        ddq1 = [sp.Dummy(f"ddq1_{i}") for i in range(k)]
        lam = [sp.Dummy(f"lam_{i}") for i in range(robot.m)]
        on = dict(zip(sym.dq, sp.Matrix(red.L) * sp.Matrix(dq1), strict=True))
        L, Ld = sp.Matrix(red.L), sp.Matrix(red.Ldot).xreplace(on)
        J = sp.Matrix(sym.J)
        dq = L * sp.Matrix(dq1)
        ddq = L * sp.Matrix(ddq1) + Ld * sp.Matrix(dq1)
        f = J.T * sp.Matrix(lam)

        def flat(*mats):
            return [sp.Float(e) if e.is_Number else e for M in mats for e in sp.Matrix(M)]

        psiJ = psi_jacobian(robot)
        point = sp.lambdify([q, dq1, ddq1, lam, c], flat(J, dq, ddq, f), modules="math", cse=True)
        found = _CACHE[key] = (psiJ, point)
    return found


def _law_expressions(robot, joint):
    """The symbolic pieces of the law (17)-(20) shared by :func:`sliding_law` and
    :func:`sliding_law_sat`: ``(args, blocks)`` with the kernel arguments (lists of
    symbols, the constants last) and a dict of the blocks as sympy matrices."""
    sym, red = robot.symbolic, robot.reduced_symbolic
    n, m = robot.n, robot.m
    k, cols = n - m, (robot.n if joint else robot.m)

    def syms(name, size):
        return [sp.Dummy(f"{name}{i}") for i in range(size)]

    q, dq, c = list(sym.q), list(sym.dq), list(sym.constants)
    lam, z, lam_d, f_d = syms("lam", m), syms("z", cols), syms("lamd", m), syms("fd", n)
    q1d, dq1d, ddq1d = syms("q1d", k), syms("dq1d", k), syms("ddq1d", k)
    l1, l2 = syms("L1_", k * k), syms("L2_", k * cols)
    L1, L2 = sp.Matrix(k, k, l1), sp.Matrix(k, cols, l2)
    i1 = list(robot.independent)
    J = sp.Matrix(sym.J)
    e_m = sp.Matrix([q[i] - v for i, v in zip(i1, q1d, strict=True)])
    de_m = sp.Matrix([dq[i] - v for i, v in zip(i1, dq1d, strict=True)])
    if joint:
        de_f = J.T * sp.Matrix(lam) - sp.Matrix(f_d)
    else:
        de_f = sp.Matrix(lam) - sp.Matrix(lam_d)
    dqr = sp.Matrix(dq1d) - L1 * e_m - L2 * sp.Matrix(z)
    ddqr = sp.Matrix(ddq1d) - L1 * de_m - L2 * de_f
    s1 = sp.Matrix([dq[i] for i in i1]) - dqr
    sub = dict(zip(red.dqr, dqr, strict=True))
    sub.update(zip(red.ddqr, ddqr, strict=True))
    Y1 = sp.Matrix(red.Y1).xreplace(sub)
    L = sp.Matrix(red.L)
    Ls = L * s1
    blocks = {
        "J": J, "L": L, "Y1": Y1, "sigma": Y1.T * Ls, "rest": -Ls - J.T * sp.Matrix(lam_d),
        "de_f": de_f, "s1": s1, "e_m": e_m, "de_m": de_m, "dqr": dqr, "ddqr": ddqr,
    }  # fmt: skip
    return [q, dq, lam, z, lam_d, f_d, q1d, dq1d, ddq1d, l1, l2, c], blocks


def _flat(mats):
    return [sp.Float(e) if e.is_Number else e for M in mats for e in M]


def _offsets(mats):
    offsets = [0]
    for M in mats:
        offsets.append(offsets[-1] + len(M))
    return tuple(offsets)


def sliding_law(robot, joint):
    """The law's smooth part as one function returning a flat list of Python floats.

    ``law(q, dq, lam, z, lam_d, f_d, q1_d, q1_d', q1_d'', Lambda1, Lambda2, c)`` (the
    gains row-major) returns, concatenated, ``J`` (row-major), ``L``, ``Y1`` (18),
    ``sigma = Y1^T L s1``, ``-L s1 - J^T lambda_d``, ``e_f'`` (16), ``s1`` (19), ``e_m``
    (15), ``e_m'``, ``qr1'`` and ``qr1''`` (17): everything of (17)-(20) but the switching
    term, whose ``sat``/``sgn`` is applied to ``sigma`` outside (then ``u = Y1 (hat alpha +
    phi) - L s1 - J^T lambda_d``).  The model's expressions with the reference velocity
    substituted, lambdified once per model, partition and reading with :mod:`math`
    scalars and common subexpressions eliminated: one call per evaluation of the law.
    """
    key = (robot._key, robot.independent, joint)
    found = _CACHE.get(key)
    if found is not None:
        return found
    args, b = _law_expressions(robot, joint)
    names = ("J", "L", "Y1", "sigma", "rest", "de_f", "s1", "e_m", "de_m", "dqr", "ddqr")
    mats = [b[name] for name in names]
    fun = sp.lambdify(args, _flat(mats), modules="math", cse=True)
    found = _CACHE[key] = (fun, _offsets(mats))
    return found


def sliding_law_sat(robot, joint):
    """The whole law with the saturation (24), torque included, in one function.

    ``law(q, dq, lam, z, lam_d, f_d, q1_d, q1_d', q1_d'', Lambda1, Lambda2, -bar alpha,
    1 / epsilon, hat alpha, c)`` returns, concatenated, ``u`` (20), ``e_f'`` (16), ``s1``
    (19), ``e_m`` (15) and ``J`` (row-major): ``u = Y1 (hat alpha + phi) - L s1 - J^T
    lambda_d`` with ``phi_i = -bar alpha_i sat(sigma_i / epsilon_i)``, where ``sat(x) =
    x`` for ``|x| <= 1`` (NaN stays NaN) and ``sign(x)`` beyond.  What the simulator calls
    at every sample (one kernel call instead of :func:`sliding_law` and the switching term
    on lists); lambdified once per model, partition and reading as :func:`sliding_law`.
    """
    key = (robot._key, robot.independent, joint, "sat")
    found = _CACHE.get(key)
    if found is not None:
        return found
    args, b = _law_expressions(robot, joint)
    r = robot.r
    nb = [sp.Dummy(f"nb{i}") for i in range(r)]
    ie = [sp.Dummy(f"ie{i}") for i in range(r)]
    an = [sp.Dummy(f"an{i}") for i in range(r)]
    sat = []
    for sig, inv in zip(b["sigma"], ie, strict=True):
        x = sig * inv
        sat.append(sp.Piecewise((1.0, x > 1), (-1.0, x < -1), (x, True)))
    w = sp.Matrix([a + nbi * si for a, nbi, si in zip(an, nb, sat, strict=True)])
    u = b["Y1"] * w + b["rest"]
    mats = [u, b["de_f"], b["s1"], b["e_m"], b["J"]]
    fun = sp.lambdify([*args[:-1], nb, ie, an, args[-1]], _flat(mats), modules="math", cse=True)
    found = _CACHE[key] = (fun, _offsets(mats))
    return found


def check_J2_rows(robot, J):
    """The robot's test of ``J2`` (:class:`~sliding.exceptions.SingularPartitionError`) on
    the rows ``J`` (lists); for one constraint without building an array."""
    if robot.m == 1:
        row = J[0]
        tol = max(robot._tol_abs, robot._tol_rel * max(max(map(abs, row)), robot._J_scale))
        if abs(row[robot._i2l[0]]) > tol:
            return
    robot._check_J2(np.array(J))


#: Largest robot (joints) whose constrained dynamics are compiled as one solved kernel.
_SOLVED_MAX_N = 3


def plant_solution(robot):
    """``solve(q, dq, u, alpha, c, w) -> [q''..., lambda...]`` or ``None`` (large robots).

    The Baumgarte-stabilised KKT system of :mod:`sliding.plant`, ``D q'' - J^T lambda =
    u - B q' - G`` and ``J q'' = -J' q' - 2 w J q' - w^2 psi``, solved by block elimination
    in one lambdified function: ``X = D^-1 [b, J^T]`` by Gaussian elimination without
    pivoting (backward stable for the positive definite ``D``), then the Schur complement
    ``S = J D^-1 J^T`` (positive definite for a full-rank ``J``), ``lambda = S^-1 (c - J
    X_b)`` and ``q'' = X_b + X_J lambda``.  The elimination is generated on placeholder
    entries and the model's expressions are substituted, so common subexpressions are
    shared (one call per right-hand-side evaluation instead of the KKT kernel and a
    pivoted solve).  An exactly singular system raises ``ZeroDivisionError`` (the caller
    falls back to the pivoted solve and its typed error).  Only for robots of at most
    :data:`_SOLVED_MAX_N` joints (the generated code grows as ``n^3``).

    References
    ----------
    G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Johns Hopkins, 2013,
    Sec. 4.2 (Gaussian elimination without pivoting for positive definite systems) and
    Sec. 11.5 / saddle-point systems (the Schur complement).
    """
    if robot.n > _SOLVED_MAX_N:
        return None
    key = (robot._key, None, "solved")
    found = _CACHE.get(key)
    if found is not None:
        return found
    sym = robot.symbolic
    n, m = robot.n, robot.m
    q, dq, p, c = list(sym.q), list(sym.dq), list(sym.parameters), list(sym.constants)
    u = [sp.Dummy(f"u{i}") for i in range(n)]
    w = sp.Dummy("w")
    dqv = sp.Matrix(dq)
    J = sp.Matrix(sym.J)
    b = sp.Matrix(u) - (sp.Matrix(sym.B) * dqv + sp.Matrix(sym.G))
    cv = -sp.Matrix(sym.Jdot) * dqv - 2 * w * J * dqv - w**2 * sp.Matrix(sym.psi)
    # the elimination on placeholders (D symmetric)
    dph = {(i, j): sp.Dummy(f"d{i}{j}") for i in range(n) for j in range(i, n)}
    Dp = sp.Matrix(n, n, lambda i, j: dph[(min(i, j), max(i, j))])
    Jp = sp.Matrix(m, n, lambda i, j: sp.Dummy(f"j{i}{j}"))
    bp = sp.Matrix([sp.Dummy(f"b{i}") for i in range(n)])
    cp = sp.Matrix([sp.Dummy(f"c{i}") for i in range(m)])
    X = Dp.LUsolve(sp.Matrix.hstack(bp, Jp.T))
    Xb, XJ = X[:, 0], X[:, 1:]
    S = Jp * XJ
    rhs = cp - Jp * Xb
    lam = sp.Matrix([rhs[0] / S[0, 0]]) if m == 1 else S.LUsolve(rhs)
    acc = Xb + XJ * lam
    D = sp.Matrix(sym.D)
    sub = {dph[k]: D[k] for k in dph}
    sub.update({Jp[i, j]: J[i, j] for i in range(m) for j in range(n)})
    sub.update({bp[i]: b[i] for i in range(n)})
    sub.update({cp[i]: cv[i] for i in range(m)})
    exprs = [e.xreplace(sub) for e in list(acc) + list(lam)]
    exprs = [sp.Float(e) if e.is_Number else e for e in exprs]
    found = _CACHE[key] = sp.lambdify([q, dq, u, p, c, w], exprs, modules="math", cse=True)
    return found
