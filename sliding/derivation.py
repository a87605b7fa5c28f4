"""The symbolic derivation of a constrained robot's model (sympy), and its compilation.

``_derive`` turns the energy (or the inertia matrix and the potential), the kinematics and
the constraint of a robot into the expressions of its model (a :class:`SymbolicModel`):
``D(q)``, ``B(q, q')`` from the Christoffel symbols, ``G(q)``, ``psi(q)``, ``J(q)``,
``J'(q, q')`` and the regressor ``Y`` (Property 1 of the paper, checked).  ``_reduce``
adds the partition into independent and dependent coordinates, ``L(q)``, ``L'`` and the
reduced regressor ``Y1`` (a :class:`ReducedSymbolicModel`).  The compile functions turn the
expressions into numeric functions (``sympy.lambdify`` with ``cse=True``, scalar functions
bound to :mod:`math`).  :class:`sliding.ConstrainedRobot` calls them once per symbolic
description (see :mod:`sliding.model` for the caching and the sign convention).
"""

import math
from dataclasses import dataclass

import sympy as sp

from .exceptions import ModelError, ParameterLinearityError

__all__ = ["SymbolicModel", "ReducedSymbolicModel"]


@dataclass(frozen=True, eq=False)
class SymbolicModel:
    """The symbolic expressions of a constrained robot (constants kept as symbols).

    Attributes
    ----------
    q, dq : tuple of sympy.Symbol
        Joint coordinates and joint velocities.
    parameters : tuple of sympy.Symbol
        The parameters ``alpha`` in which the dynamics are linear.
    constants : tuple of sympy.Symbol
        Symbols with numeric values (lengths, gravity, radius, ...), see
        :attr:`ConstrainedRobot.constants`.
    T, V : sympy.Expr
        Kinetic and potential energy.
    D : sympy.ImmutableMatrix, (n, n)
        Inertia matrix ``d^2 T / dq'^2``.
    B : sympy.ImmutableMatrix, (n, n)
        Coriolis/centrifugal matrix from the Christoffel symbols of the first kind,
        ``B_kj = sum_i c_ijk q'_i``, ``c_ijk = (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) / 2``.
    G : sympy.ImmutableMatrix, (n, 1)
        Gravity vector ``dV/dq``.
    H : sympy.ImmutableMatrix or None
        Forward kinematics ``p = H(q)`` when it was given.
    psi : sympy.ImmutableMatrix, (m, 1)
        Constraint ``psi(q) = phi(H(q))``.
    J, Jdot : sympy.ImmutableMatrix, (m, n)
        ``d psi / dq`` and its time derivative ``sum_k dJ/dq_k q'_k``.
    v, a : tuple of sympy.Dummy
        Arguments of the regressor.
    Y : sympy.ImmutableMatrix, (n, r)
        Regressor with ``D a + B(q, q') v + G = Y alpha``; with ``v = q'`` and ``a = q''``
        it is the regressor of (2).
    """

    q: tuple
    dq: tuple
    parameters: tuple
    constants: tuple
    T: sp.Expr
    V: sp.Expr
    D: sp.ImmutableMatrix
    B: sp.ImmutableMatrix
    G: sp.ImmutableMatrix
    H: object
    psi: sp.ImmutableMatrix
    J: sp.ImmutableMatrix
    Jdot: sp.ImmutableMatrix
    v: tuple
    a: tuple
    Y: sp.ImmutableMatrix

    @property
    def n(self):
        return len(self.q)

    @property
    def m(self):
        return self.psi.shape[0]

    @property
    def h(self):
        """``B(q, q') q' + G(q)`` (the velocity and gravity terms of (1))."""
        return sp.ImmutableMatrix(self.B * sp.Matrix(self.dq) + self.G)

    def __repr__(self):
        return (
            f"SymbolicModel(n={self.n}, m={self.m}, q={self.q}, parameters={self.parameters}, "
            f"constants={self.constants})"
        )


@dataclass(frozen=True, eq=False)
class ReducedSymbolicModel:
    """Symbolic reduced model (14) for a given partition of the coordinates.

    Attributes
    ----------
    independent, dependent : tuple of int
        Indices of ``q1`` and ``q2`` in ``q``.
    L : sympy.ImmutableMatrix, (n, n - m)
        ``P [I; -J2^-1 J1]`` as a function of the full ``q`` (on the manifold it equals
        ``[I; d sigma / d q1]`` of (11), reordered).
    Ldot : sympy.ImmutableMatrix, (n, n - m)
        ``sum_k dL/dq_k q'_k``.
    A : sympy.ImmutableMatrix
        ``L^T D L`` (Property 4).
    B1 : sympy.ImmutableMatrix, (n, n - m)
        ``D L' + B L``.
    dqr, ddqr : tuple of sympy.Dummy
        Arguments ``qr1'`` and ``qr1''`` of the reduced regressor.
    Y1 : sympy.ImmutableMatrix, (n, r)
        ``D L qr1'' + B1 qr1' + G = Y1 alpha`` (Property 3 and (18)).
    """

    independent: tuple
    dependent: tuple
    L: sp.ImmutableMatrix
    Ldot: sp.ImmutableMatrix
    A: sp.ImmutableMatrix
    B1: sp.ImmutableMatrix
    dqr: tuple
    ddqr: tuple
    Y1: sp.ImmutableMatrix

    def __repr__(self):
        return f"ReducedSymbolicModel(independent={self.independent}, dependent={self.dependent})"


# --------------------------------------------------------------------------- derivation


def _as_symbols(seq, name):
    try:
        items = tuple(seq)
    except TypeError:
        raise ModelError(f"{name} must be a sequence of sympy symbols, got {seq!r}") from None
    for s in items:
        if not isinstance(s, sp.Symbol):
            raise ModelError(f"{name} must contain sympy symbols only, got {s!r}")
    if len(set(items)) != len(items):
        raise ModelError(f"{name} contains repeated symbols: {items}")
    return items


def _as_column(exprs, name):
    if isinstance(exprs, sp.MatrixBase):
        exprs = list(exprs)
    elif isinstance(exprs, sp.Expr | int | float):
        exprs = [exprs]
    try:
        col = sp.ImmutableMatrix([sp.sympify(e) for e in exprs])
    except (TypeError, sp.SympifyError):
        raise ModelError(f"{name} must be a sequence of sympy expressions") from None
    return col


def _check_linear(expr, params, term):
    """Raise unless ``expr`` is linear and homogeneous in ``params``."""
    e = sp.expand(expr)
    at_zero = e.xreplace({p: 0 for p in params})
    if at_zero != 0 and sp.simplify(at_zero) != 0:
        raise ParameterLinearityError(
            f"{term} has a part that does not depend on the parameters {params}: "
            f"{at_zero}; the dynamics must be Y(q, q', q'') alpha with no remainder "
            "(declare a parameter for that part)",
            term=term,
        )
    pset = set(params)
    for p in params:
        d = sp.diff(e, p)
        if d.free_symbols & pset and (sp.simplify(d).free_symbols & pset):
            raise ParameterLinearityError(
                f"{term} is not linear in the parameter {p}: d/d{p} = {d} still depends on "
                "the parameters",
                term=term,
                parameter=str(p),
            )


def _christoffel(D, q, dq):
    n = len(q)
    dD = [D.diff(qi) for qi in q]
    B = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            B[k, j] = sum(
                sp.Rational(1, 2) * (dD[i][k, j] + dD[j][k, i] - dD[k][i, j]) * dq[i]
                for i in range(n)
            )
    return sp.ImmutableMatrix(B)


def _simplify_small(expr, max_ops=200):
    """``trigsimp`` when the expression is small, has powers of trigonometric terms (such as
    ``x^2 + y^2`` of a planar tip) and the result is simpler (cheaper compiled kernels)."""
    trig_powers = any(
        p.base.has(sp.sin, sp.cos) for p in expr.atoms(sp.Pow) if not p.exp.is_negative
    )
    if not trig_powers or sp.count_ops(expr) > max_ops:
        return expr
    simpler = sp.trigsimp(expr)
    return simpler if sp.count_ops(simpler) < sp.count_ops(expr) else expr


def _derive(q, dq, params, consts, T, D, V, psi, H):
    n = len(q)
    psi = sp.ImmutableMatrix(psi.applyfunc(_simplify_small))
    qv, dqv = sp.Matrix(q), sp.Matrix(dq)
    if T is not None:
        T = sp.sympify(T)
        D = sp.ImmutableMatrix(sp.hessian(T, dq))
        if D.free_symbols & set(dq):
            raise ModelError(
                "the kinetic energy must be a quadratic form in the velocities "
                "(its Hessian in q' depends on q')"
            )
        residual = sp.expand(T - (dqv.T * D * dqv)[0, 0] / 2)
        if residual != 0 and sp.simplify(residual) != 0:
            raise ModelError(
                "the kinetic energy must be a quadratic form in the velocities "
                f"(T - q'^T D q' / 2 = {residual})"
            )
    else:
        D = sp.ImmutableMatrix(D)
        if D.shape != (n, n):
            raise ModelError(f"the inertia matrix must be {n}x{n}, got shape {D.shape}")
        asym = (D - D.T).applyfunc(sp.simplify)
        if any(e != 0 for e in asym):
            raise ModelError("the inertia matrix must be symmetric")
        if D.free_symbols & set(dq):
            raise ModelError("the inertia matrix must not depend on the velocities")
        T = (dqv.T * D * dqv)[0, 0] / 2
    V = sp.sympify(V)
    if V.free_symbols & set(dq):
        raise ModelError("the potential energy must not depend on the velocities")
    G = sp.ImmutableMatrix(sp.Matrix([V]).jacobian(qv).T)
    for i in range(n):
        for j in range(i, n):
            _check_linear(D[i, j], params, f"D[{i}, {j}]")
        _check_linear(G[i], params, f"G[{i}]")
    B = _christoffel(D, q, dq)
    J = sp.ImmutableMatrix(psi.jacobian(qv))
    Jdot = sp.ImmutableMatrix(
        sum((J.diff(qk) * dqk for qk, dqk in zip(q, dq, strict=True)), sp.zeros(*J.shape))
    )
    v = tuple(sp.Dummy(f"v{i + 1}") for i in range(n))
    a = tuple(sp.Dummy(f"a{i + 1}") for i in range(n))
    W = D * sp.Matrix(a) + B * sp.Matrix(v) + G
    Y = sp.ImmutableMatrix(W.jacobian(sp.Matrix(params)))
    return SymbolicModel(
        q=q,
        dq=dq,
        parameters=params,
        constants=consts,
        T=T,
        V=V,
        D=D,
        B=B,
        G=G,
        H=H,
        psi=psi,
        J=J,
        Jdot=Jdot,
        v=v,
        a=a,
        Y=Y,
    )


def _row(mat):
    return sp.ImmutableMatrix(1, len(mat), list(mat))


#: Scalar elementary functions from :mod:`math` (the compiled functions are always called
#: with Python floats; numpy's ufuncs cost ~10x more per scalar call).  Everything else,
#: the arrays included, comes from numpy.
_MATH_NAMESPACE = {
    k: getattr(math, k)
    for k in (
        "sin", "cos", "tan", "exp", "log", "sqrt", "asin", "acos", "atan", "atan2",
        "sinh", "cosh", "tanh",
    )
}  # fmt: skip


def _float_entries(expr):
    """Number entries as sympy Floats, so that constant matrices evaluate to float arrays."""
    if isinstance(expr, tuple):
        return tuple(_float_entries(e) for e in expr)
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr.applyfunc(lambda e: sp.Float(e) if e.is_Number else e))
    return expr


def _lambdify(args, expr):
    return sp.lambdify(args, _float_entries(expr), modules=[_MATH_NAMESPACE, "numpy"], cse=True)


def _rest_jacobians(sym, lam):
    """``(dG/dq, d(J^T lambda)/dq)``: the only Jacobians of the residual at rest.

    At ``q' = 0`` and ``q'' = 0`` the residual ``F = D q'' + B q' + G - J^T lambda`` has
    ``dF/dq = dG/dq - d(J^T lambda)/dq`` (the terms ``dD/dq q''`` and ``dB/dq q'`` vanish)
    and ``dF/dq' = 0`` (``B(q, q') q'`` is quadratic in ``q'``); the same holds for the
    reduced residual with ``q' = L q1'``.  ``dG/dq`` is the Hessian of ``V`` and
    ``d(J^T lambda)/dq = sum_i lambda_i d^2 psi_i / dq^2``: small expressions whatever the
    size of the arm (:func:`sliding.linearization.linearize` needs nothing else).
    """
    qv = sp.Matrix(sym.q)
    dG = sp.ImmutableMatrix(sp.Matrix(sym.G).jacobian(qv))
    Hf = sp.ImmutableMatrix((sp.Matrix(sym.J).T * sp.Matrix(lam)).jacobian(qv))
    return dG, Hf


def _compile(sym):
    """Lambdify the numeric functions (constants passed as the last argument).

    The functions take Python lists of floats (``ndarray.tolist()``) and return numpy
    arrays; vectors are returned as ``(1, k)`` rows.  ``kkt(q, dq, u, alpha, c, w)`` returns
    the matrix (row-major) and right-hand side of the stabilised acceleration-level system
    as one flat list (the simulator's kernel, one call per right-hand-side evaluation).
    ``rest(q, lam, alpha, c)`` returns ``(dG/dq, d(J^T lambda)/dq)`` (the linearization at
    rest, see :func:`_rest_jacobians`).
    """
    q, dq, p, c = list(sym.q), list(sym.dq), list(sym.parameters), list(sym.constants)
    v, a = list(sym.v), list(sym.a)
    h = sym.B * sp.Matrix(sym.dq) + sym.G
    jdq = sym.Jdot * sp.Matrix(sym.dq)
    n, m = sym.n, sym.m
    u = list(sp.symbols(f"_u0:{n}", cls=sp.Dummy))
    w = sp.Dummy("w")
    lam = list(sp.symbols(f"_lam0:{m}", cls=sp.Dummy))
    K = sp.zeros(n + m, n + m)
    K[:n, :n] = sym.D
    K[:n, n:] = -sym.J.T
    K[n:, :n] = sym.J
    rhs = list(sp.Matrix(u) - h) + list(-jdq - 2 * w * sym.J * sp.Matrix(sym.dq) - w**2 * sym.psi)
    funcs = {
        # flat list [K row-major..., rhs...]: one array construction per call
        "kkt": sp.lambdify(
            [q, dq, u, p, c, w],
            [sp.Float(e) if e.is_Number else e for e in list(K) + rhs],
            modules=[_MATH_NAMESPACE, "numpy"],
            cse=True,
        ),
        "plant": _lambdify([q, dq, p, c], (sym.D, _row(h), sym.J, _row(jdq), _row(sym.psi))),
        "kin": _lambdify([q, dq, c], (sym.J, sym.Jdot)),
        "Y": _lambdify([q, dq, v, a, c], sym.Y),
        "psiJ": _lambdify([q, c], (_row(sym.psi), sym.J)),
        "D": _lambdify([q, p, c], sym.D),
        "B": _lambdify([q, dq, p, c], sym.B),
        "G": _lambdify([q, p, c], _row(sym.G)),
        "energy": _lambdify([q, dq, p, c], (sym.T, sym.V)),
        "rest": _lambdify([q, lam, p, c], _rest_jacobians(sym, lam)),
    }
    if sym.H is not None:
        funcs["H"] = _lambdify([q, c], _row(sym.H))
    return funcs


def _reduce(sym, independent, dependent):
    """Symbolic ``L``, ``L'``, ``A``, ``B1`` and ``Y1`` for a partition of the coordinates."""
    n, m = sym.n, sym.m
    J = sp.Matrix(sym.J)
    J1 = J[:, list(independent)]
    J2 = J[:, list(dependent)]
    X = -J2.LUsolve(J1)
    if m <= 2:
        X = X.applyfunc(sp.cancel)
    L = sp.zeros(n, n - m)
    for k, i in enumerate(independent):
        L[i, k] = 1
    for k, i in enumerate(dependent):
        L[i, :] = X[k, :]
    L = sp.ImmutableMatrix(L)
    Ldot = sp.ImmutableMatrix(
        sum((L.diff(qk) * dqk for qk, dqk in zip(sym.q, sym.dq, strict=True)), sp.zeros(*L.shape))
    )
    D, B = sp.Matrix(sym.D), sp.Matrix(sym.B)
    A = sp.ImmutableMatrix(L.T * D * L)
    B1 = sp.ImmutableMatrix(D * Ldot + B * L)
    k = n - m
    dqr = tuple(sp.Dummy(f"dqr{i + 1}") for i in range(k))
    ddqr = tuple(sp.Dummy(f"ddqr{i + 1}") for i in range(k))
    W = D * L * sp.Matrix(ddqr) + B1 * sp.Matrix(dqr) + sym.G
    Y1 = sp.ImmutableMatrix(W.jacobian(sp.Matrix(sym.parameters)))
    return ReducedSymbolicModel(
        independent=tuple(independent),
        dependent=tuple(dependent),
        L=L,
        Ldot=Ldot,
        A=A,
        B1=B1,
        dqr=dqr,
        ddqr=ddqr,
        Y1=Y1,
    )


def _compile_reduced(sym, red):
    """Partition-dependent kernels: ``lkin(q, dq, c) -> (J, J', L, L')``,
    ``lkin1(q, dq1, c) -> (J, L, L')`` with ``q' = L q1'`` substituted (the reference) and
    ``ctrl(q, dq, dqr, ddqr, c) -> (J, L, Y1)`` (the controller)."""
    dq1 = [sp.Dummy(f"dq1_{i}") for i in range(red.L.shape[1])]
    on = dict(zip(sym.dq, sp.Matrix(red.L) * sp.Matrix(dq1), strict=True))
    lkin = _lambdify(
        [list(sym.q), list(sym.dq), list(sym.constants)], (sym.J, sym.Jdot, red.L, red.Ldot)
    )
    lkin1 = _lambdify(
        [list(sym.q), dq1, list(sym.constants)], (sym.J, red.L, red.Ldot.xreplace(on))
    )
    ctrl = _lambdify(
        [list(sym.q), list(sym.dq), list(red.dqr), list(red.ddqr), list(sym.constants)],
        (sym.J, red.L, red.Y1),
    )
    return lkin, lkin1, ctrl
