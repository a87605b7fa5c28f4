"""Many sampled closed loops simulated together: one plant per sample, stepped as arrays.

A Monte Carlo sweep simulates the same robot, reference and controller law on many plants
(other true parameters ``alpha``, other controller parameters).  The controllers are
sampled with a zero-order hold, so between two samples every plant is a smooth ODE with a
constant torque: all of them can be stepped *together*, the state of sample ``s`` being
column ``s`` of arrays of shape ``(entries, samples)``.

The plant (rigid contact, as :func:`sliding.plant.simulate`)
------------------------------------------------------------
With ``S`` samples, the Baumgarte-stabilised KKT system of :mod:`sliding.plant`

.. math::

    \\begin{bmatrix} D & -J^T \\\\ J & 0 \\end{bmatrix}
    \\begin{bmatrix} \\ddot q \\\\ \\lambda \\end{bmatrix} =
    \\begin{bmatrix} u + \\tau_f - B\\dot q - G \\\\
        -\\dot J \\dot q - 2\\omega J \\dot q - \\omega^2 \\psi \\end{bmatrix}

is assembled for all samples by one vectorized kernel (the model's sympy expressions
lambdified for numpy arrays with common subexpressions, the parameters ``alpha`` and, if
wanted, the constants per sample) and solved by block elimination on arrays over the
samples (``D a = b + J^T lambda``, then the Schur complement ``J D^-1 J^T``; Gaussian
elimination without pivoting, backward stable for the positive definite ``D``).  Every
operation is elementwise over the samples, in a fixed order (no BLAS reduction): a
sample's numbers do not depend on the other samples of the batch, bit for bit.
Optional joint friction per sample,
``tau_f = -b_v q' - b_c tanh(q' / v_c)`` (viscous and a smooth Coulomb term), and an
optional first-order force sensor ``lambda_m' = (lambda - lambda_m) / tau`` (per-sample
``tau``) are integrated with the plant (the filter by exponential quadrature, exact
for a force quadratic over each step, stable for every ``h / tau``).  The contact is the
rigid, bilateral constraint, or, with ``contact_stiffness``, the compliant one-sided
contact of :mod:`sliding.contact` with its own stiffness and damping per sample
(:mod:`sliding.batch_contact`: the same force law, no projection, each sample's
Runge-Kutta steps chosen from its own contact mode).

Time stepping
-------------
At ``t_k = k Ts`` the controllers read ``q, q'`` and the force ``lambda(t_k^-)`` produced
by the previous torque (or the sensor state), compute ``u_k`` and their state derivative
(forward Euler for the controller states), exactly as the sampled mode of
:func:`sliding.plant.simulate`; the plants are then integrated over ``[t_k, t_k+1]`` by
the classical fourth-order Runge-Kutta method with ``substeps`` equal steps, and
projected back onto the manifold (one ``D``-weighted Newton correction of ``q`` and the
minimum-norm correction of ``q'``).  The step is fixed, so the engine estimates its own
error by step halving: ``error_estimate=True`` repeats the run with ``2 substeps`` and
reports, per sample, the largest difference of the tracking error (about 16/15 of the
error of the coarse run for a fourth-order method; Hairer, Norsett and Wanner, Sec. II.4).
With the default one step per millisecond the paper's sampled closed loops agree with the
adaptive per-sample runs (``dopri5``, ``rtol = 1e-8``) to about 1e-13 rad over 5 s; the
continuous exact PD (four steps per millisecond by default) agrees with ``LSODA`` to about
5e-7 rad (its error is dominated by the step across the jump of the reference
acceleration at ``t = pi / 1.26``, first order in the step there).

Batched controllers
-------------------
:mod:`sliding.batch_control` has the batched laws (the paper's sliding-mode law, the
force-loop variant and the filtered PD, all sampled, and the continuous "exact" PD) and
:func:`~sliding.batch_control.batch_controller`, which stacks per-sample controllers of one
law into a batched one.  Every parameter may differ between the samples; robot and
reference are shared, and the reference is computed once per instant for all samples.
Several batched controllers can be simulated as one batch (the plant work is shared).
A continuous-time controller (``continuous = True``) is evaluated at every Runge-Kutta
stage instead of being held, with the step ``sample_time / substeps`` and the output
recorded every ``sample_time``.

A sample whose state, torque or multiplier becomes non-finite or leaves the divergence
limit of :func:`sliding.plant.simulate` is marked failed (with the time) and frozen; the
others go on.

References
----------
E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd
ed., Springer, 1993, Sec. II.1 (the Runge-Kutta method) and II.4 (error estimation by
step halving, Richardson extrapolation).  J. Baumgarte, "Stabilization of constraints and
integrals of motion in dynamical systems", Comput. Methods Appl. Mech. Eng. 1 (1972) 1-16.
"Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
Section IV (the plant and the sampled controller).
"""

import math
import time
from dataclasses import dataclass

import numpy as np
import sympy as sp

from descriptor.tolerance import default_rtol

from ._integration import FORCE_LIMIT_FACTOR
from ._numerics import as_positive, as_vector
from .exceptions import ArgumentError, DimensionError, NonFiniteError
from .model import require_robot

__all__ = [
    "BATCH_METRICS",
    "BatchResult",
    "simulate_batch",
]

#: The scalar metrics of every sample (the definitions of :mod:`sliding.results`, reduced
#: over the joints as the sweep does).
BATCH_METRICS = (
    "max_tracking_error_rad",
    "rms_tracking_error_rad",
    "final_force_error",
    "max_force_error",
    "rms_force_error",
    "control_energy",
    "chattering",
    "max_constraint_drift",
)

#: Vectorized kernels, keyed by (model key, independent coordinates).
_KERNELS = {}


# --------------------------------------------------------------------------- kernels


class _Kernel:
    """Entries of expressions evaluated on arrays of samples, as one ``(entries, S)`` array.

    The expressions are lambdified once for numpy (common subexpressions eliminated);
    entries that are numbers are filled once, the others per call.
    """

    def __init__(self, args, exprs):
        exprs = [sp.sympify(e) for e in exprs]
        self.size = len(exprs)
        self._const = [(j, float(e)) for j, e in enumerate(exprs) if e.is_Number]
        self._var = [j for j, e in enumerate(exprs) if not e.is_Number]
        f = sp.lambdify(args, [exprs[j] for j in self._var], modules="numpy", cse=True)
        self._f = f

    def values(self, *args):
        """The entries as a list (numbers as floats, the others as arrays over samples)."""
        out = [0.0] * self.size
        for j, v in self._const:
            out[j] = v
        for j, v in zip(self._var, self._f(*args), strict=True):
            out[j] = v
        return out

    def __call__(self, S, *args):
        out = np.empty((self.size, S))
        for j, v in self._const:
            out[j] = v
        for j, v in zip(self._var, self._f(*args), strict=True):
            out[j] = v
        return out


def _kernels(robot):
    key = (robot._key, robot.independent)
    kern = _KERNELS.get(key)
    if kern is not None:
        return kern
    sym, red = robot.symbolic, robot.reduced_symbolic
    n, m = sym.n, sym.m
    q, dq, p, c = list(sym.q), list(sym.dq), list(sym.parameters), list(sym.constants)
    w = sp.Dummy("w")
    h = sym.B * sp.Matrix(sym.dq) + sym.G
    jdq = sym.Jdot * sp.Matrix(sym.dq)
    K = sp.zeros(n + m, n + m)
    K[:n, :n] = sym.D
    K[:n, n:] = -sym.J.T
    K[n:, :n] = sym.J
    b0 = list(-h) + list(-jdq - 2 * w * sym.J * sp.Matrix(sym.dq) - w**2 * sym.psi)
    kern = {
        "kkt": _Kernel([q, dq, p, c, w], list(K) + b0),
        "free": _Kernel([q, dq, p, c], list(sym.D) + list(h) + list(sym.psi) + list(sym.J)),
        "psiJ": _Kernel([q, c], list(sym.psi) + list(sym.J)),
        "D": _Kernel([q, p, c], list(sym.D)),
        "ctrl": _Kernel(
            [q, dq, list(red.dqr), list(red.ddqr), c], list(sym.J) + list(red.L) + list(red.Y1)
        ),
        "ff": _Kernel([q, dq, list(sym.v), list(sym.a), c], list(sym.Y) + list(sym.J)),
    }
    _KERNELS[key] = kern
    return kern


# --------------------------------------------------------------------------- helpers


def _check_inertia(kern, S, q0, alpha, c, n):
    """Raise :class:`ArgumentError` naming the samples whose ``D(q0)`` is not positive
    definite (the test of :meth:`~sliding.model.ConstrainedRobot.check_inertia`, once
    before the run, all samples at once)."""
    q = np.asarray(q0, dtype=float).reshape(n, -1)
    D = kern["D"](S, q, alpha, c).reshape(n, n, S).transpose(2, 0, 1)
    ev = np.linalg.eigvalsh(0.5 * (D + D.transpose(0, 2, 1)))
    scale = np.abs(ev).max(axis=1)
    bad = np.flatnonzero(~(ev[:, 0] > default_rtol(n) * scale))
    if bad.size:
        k = int(bad[0])
        a = alpha[:, k if alpha.shape[1] > 1 else 0]
        more = "" if bad.size <= 10 else f" (and {bad.size - 10} more)"
        raise ArgumentError(
            f"alpha is not a physical parameter set for sample(s) {bad[:10].tolist()}{more}: "
            f"the inertia matrix D(q0) is not positive definite (sample {k}: alpha = "
            f"{a.tolist()}, smallest eigenvalue {ev[k, 0]:.3g}, ||D||_2 = {scale[k]:.3g}); "
            "masses and inertias must be positive"
        )


def _mv(M, v):
    """``M v`` per sample: ``M`` of shape ``(a, b)`` (shared) or ``(a, b, S)``, ``v (b, S)``.

    Written as elementwise products summed in a fixed order (no BLAS call), so that the
    result of a sample does not depend on how many samples share the batch.
    """
    if M.ndim == 2:
        M = M[:, :, None]
    acc = M[:, 0] * v[0]
    for j in range(1, M.shape[1]):
        acc = acc + M[:, j] * v[j]
    return acc


def _tmv(M, v):
    """``M^T v`` per sample (the sum over the first axis of ``M``), in a fixed order."""
    if M.ndim == 2:
        M = M[:, :, None]
    acc = M[0] * v[0]
    for i in range(1, M.shape[0]):
        acc = acc + M[i] * v[i]
    return acc


def _rows_sum(x):
    """``x.sum(0)`` in a fixed order (row by row)."""
    acc = x[0]
    for i in range(1, x.shape[0]):
        acc = acc + x[i]
    return acc


def _vector_param(value, length, S, name):
    """A parameter vector of ``length`` entries: scalar, ``(length,)`` shared or
    ``(S, length)`` per sample; returned as ``(length, S)`` (or ``(length, 1)`` shared)."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        a = np.full((length, 1), float(a))
    elif a.shape == (length,):
        a = a.reshape(length, 1)
    elif a.shape == (S, length):
        a = a.T.copy()
    else:
        raise DimensionError(
            f"{name} must be a scalar, a vector of length {length} or an array of shape "
            f"({S}, {length}) (one row per sample), got shape {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    return a


def _matrix_param(value, shape, S, name):
    """A matrix parameter: ``shape`` shared or ``(S, *shape)`` per sample (then returned
    as ``(*shape, S)``)."""
    a = np.asarray(value, dtype=float)
    if a.shape == tuple(shape):
        out = a.copy()
    elif a.shape == (S, *shape):
        out = np.moveaxis(a, 0, -1).copy()
    else:
        raise DimensionError(
            f"{name} must have shape {tuple(shape)} (shared) or {(S, *shape)} (per sample), "
            f"got {a.shape}"
        )
    if not np.all(np.isfinite(out)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    return out


class _ReferenceTable:
    """The reference at the sample instants ``k Ts``, ``k = 0..N`` (shared by the samples).

    With ``feedforward`` the inverse-dynamics feedforward ``Y(q_d, q_d', q_d', q_d'')``
    and ``J(q_d)^T lambda_d`` are tabulated once (robot constants shared by the samples),
    or evaluated per instant for every sample from the model's kernel when the constants
    differ per sample (``constants`` a list of ``(S,)`` arrays: other link lengths);
    :meth:`feedforward` gives ``Y alpha_hat - J^T lambda_d`` either way.
    """

    def __init__(self, reference, robot, Ts, N, feedforward=False, kern=None, constants=None):
        pts = [reference(k * Ts) for k in range(N + 1)]
        self.q1 = np.array([p.q1 for p in pts]).T
        self.dq1 = np.array([p.dq1 for p in pts]).T
        self.ddq1 = np.array([p.ddq1 for p in pts]).T
        self.q = np.array([p.q for p in pts]).T
        self.lam = np.array([p.lam for p in pts]).T
        self.Y = self.JTlam = None
        self._c = self._ff = None
        self._n, self._r = robot.n, robot.r
        if feedforward and _per_sample(constants):
            self.dq = np.array([p.dq for p in pts]).T
            self.ddq = np.array([p.ddq for p in pts]).T
            self._c, self._ff = list(constants), kern["ff"]
        elif feedforward:  # D(q_d) q_d'' + h(q_d, q_d') = Y(q_d, q_d', q_d', q_d'') alpha
            self.Y = np.array([robot._k_Y(p.q, p.dq, p.dq, p.ddq) for p in pts])
            self.JTlam = np.array([p.lam @ robot._k_psiJ(p.q)[1] for p in pts]).T

    def part(self, sl):
        """The table for the samples ``sl`` of a stacked batch (same points)."""
        if self._c is None:
            return self
        view = object.__new__(_ReferenceTable)
        view.__dict__.update(self.__dict__)
        view._c = [v[sl] for v in self._c]
        return view

    def feedforward(self, i, alpha_hat):
        """``Y(q_d, q_d', q_d', q_d'') alpha_hat - J(q_d)^T lambda_d`` at point ``i``,
        ``(n, S)`` (or ``(n, 1)`` for shared constants and parameters)."""
        if self._c is None:
            return _mv(self.Y[i], alpha_hat) - self.JTlam[:, i, None]
        n, r = self._n, self._r
        S = self._c[0].size
        qd, vd, ad = list(self.q[:, i]), list(self.dq[:, i]), list(self.ddq[:, i])
        out = self._ff(S, qd, vd, vd, ad, self._c)
        Y = out[: n * r].reshape(n, r, S)
        J = out[n * r :].reshape(-1, n, S)
        return _mv(Y, alpha_hat) - _tmv(J, self.lam[:, i, None])


def _per_sample(c):
    """Constants given per sample (a list of arrays), not the robot's shared floats."""
    return c is not None and len(c) > 0 and isinstance(c[0], np.ndarray)


# --------------------------------------------------------------------------- result


@dataclass(frozen=True, eq=False)
class BatchResult:
    """What :func:`simulate_batch` returns.

    Attributes
    ----------
    metrics : dict of str to ndarray (S,)
        :data:`BATCH_METRICS` per sample (NaN for a failed sample).
    failed : ndarray of bool, (S,)
    failure_time : ndarray, (S,)
        When a failed sample left the limits (NaN otherwise).
    error_estimate : ndarray (S,) or None
        Step-halving estimate: the largest difference of the tracking error (rad) between
        this run and one with twice the substeps (``error_estimate=True`` only).
    t : ndarray (N + 1,)
    q, lam, u : ndarray (S, N + 1, ·) or None
        Time series (``record=True`` only): joints, ``lambda(t_k^+)``, torques.
    q_d, lam_d : ndarray (N + 1, ·)
        The reference at the sample instants.
    info : dict
        ``samples``, ``substeps``, ``sample_time``, ``wall_time``.
    """

    metrics: dict
    failed: np.ndarray
    failure_time: np.ndarray
    error_estimate: object
    t: np.ndarray
    q: object
    lam: object
    u: object
    q_d: np.ndarray
    lam_d: np.ndarray
    info: dict

    def __repr__(self):
        return (
            f"BatchResult(samples={self.failed.size}, failed={int(self.failed.sum())}, "
            f"substeps={self.info['substeps']}, wall_time={self.info['wall_time']:.3g} s)"
        )


# --------------------------------------------------------------------------- engine


class _Elimination:
    """Gaussian elimination without pivoting of a small matrix whose entries are arrays
    over the samples (``A[i][j]`` of shape ``(S,)``): ``L U`` once, then solves.

    Used for the inertia matrix ``D`` (symmetric positive definite for a physical plant:
    elimination without pivoting is backward stable, Higham 2002, Sec. 10.1) and the
    Schur complement ``J D^-1 J^T``; a zero pivot gives Inf/NaN, which the divergence
    checks catch for that sample alone.
    """

    def __init__(self, A):
        k = len(A)
        U = [list(row) for row in A]
        Lm = [[None] * k for _ in range(k)]
        inv = [None] * k
        for j in range(k):
            inv[j] = 1.0 / U[j][j]
            for i in range(j + 1, k):
                lij = U[i][j] * inv[j]
                Lm[i][j] = lij
                for c in range(j + 1, k):
                    U[i][c] = U[i][c] - lij * U[j][c]
        self.k, self.U, self.L, self.inv = k, U, Lm, inv

    def solve(self, b):
        k, U, Lm, inv = self.k, self.U, self.L, self.inv
        y = list(b)
        for i in range(1, k):
            for j in range(i):
                y[i] = y[i] - Lm[i][j] * y[j]
        x = [None] * k
        for i in range(k - 1, -1, -1):
            acc = y[i]
            for c in range(i + 1, k):
                acc = acc - U[i][c] * x[c]
            x[i] = acc * inv[i]
        return x


class _KKT:
    """The factored KKT matrix ``[[D, -J^T], [J, 0]]`` of all samples (block elimination:
    ``D a = b + J^T lambda``, ``(J D^-1 J^T) lambda = gamma - J D^-1 b``)."""

    def __init__(self, kk, n, m):
        N = n + m
        self.n, self.m = n, m
        self.D = _Elimination([[kk[i * N + j] for j in range(n)] for i in range(n)])
        self.J = [[kk[(n + i) * N + j] for j in range(n)] for i in range(m)]
        self.b0 = kk[N * N :]
        self.XJ = [self.D.solve(self.J[i]) for i in range(m)]  # columns of D^-1 J^T
        C = [[sum_(self.J[i][j] * self.XJ[c][j] for j in range(n)) for c in range(m)]
             for i in range(m)]  # fmt: skip
        self.C = _Elimination(C)

    def solve(self, force):
        """``(q'', lambda)`` as lists of ``(S,)`` arrays for the joint force ``force``
        (``(n, S)``: torque plus friction)."""
        n, m = self.n, self.m
        b0 = self.b0
        xb = self.D.solve([b0[j] + force[j] for j in range(n)])
        rc = [b0[n + i] - sum_(self.J[i][j] * xb[j] for j in range(n)) for i in range(m)]
        lam = self.C.solve(rc)
        a = [xb[j] + sum_(self.XJ[i][j] * lam[i] for i in range(m)) for j in range(n)]
        return a, lam


def sum_(terms):
    """Sum of a non-empty iterable of arrays (without the 0 + of :func:`sum`)."""
    it = iter(terms)
    acc = next(it)
    for t in it:
        acc = acc + t
    return acc


class _BatchPlant:
    def __init__(self, robot, alpha, c, w, visc, coul, v_c, kern, S):
        self.n, self.m = robot.n, robot.m
        self.alpha, self.c, self.w = alpha, c, w
        self.visc, self.coul, self.v_c = visc, coul, v_c
        self._fric = visc is not None or coul is not None
        self.kern, self.S = kern, S
        self.n_solves = 0

    def factor(self, q, dq):
        return _KKT(self.kern["kkt"].values(q, dq, self.alpha, self.c, self.w), self.n, self.m)

    def force(self, u, dq):
        if not self._fric:
            return u
        f = u
        if self.visc is not None:
            f = f - self.visc * dq
        if self.coul is not None:
            f = f - self.coul * np.tanh(dq / self.v_c)
        return f

    def solve(self, kkt, u, dq):
        self.n_solves += 1
        a, lam = kkt.solve(self.force(u, dq))
        return np.array(a), np.array(lam)

    def rhs(self, q, dq, u):
        return self.solve(self.factor(q, dq), u, dq)

    def track(self, kkt):
        """Contact modes (none: the rigid contact is bilateral)."""

    def project(self, q, dq, tol=1e-12):
        """``D``-weighted correction of ``(q, q')`` onto ``psi = 0``, ``J q' = 0`` (one
        Newton step, then the velocity), skipped while every sample's residuals are below
        ``tol`` (relative, as :func:`sliding.plant.simulate`); returns ``psi`` at the new
        ``q`` too."""
        n, m, S = self.n, self.m, self.S
        pj = self.kern["psiJ"](S, q, self.c)
        psi, J = pj[:m], pj[m:].reshape(m, n, S)
        Jdq = _mv(J, dq)
        qs = 1.0 + np.abs(q).max(0)
        vs = (1.0 + np.abs(dq).max(0)) * (1.0 + np.abs(J).max(axis=(0, 1)))
        if np.all(np.abs(psi).max(0) <= tol * qs) and np.all(np.abs(Jdq).max(0) <= tol * vs):
            return q, dq, psi
        D = self.kern["D"](S, q, self.alpha, self.c).reshape(n, n, S)
        E = _Elimination([[D[i, j] for j in range(n)] for i in range(n)])
        DiJt = np.array([E.solve(J[i]) for i in range(m)])  # (m, n, S): rows of (D^-1 J^T)^T
        C = _Elimination([[_rows_sum(J[i] * DiJt[c]) for c in range(m)] for i in range(m)])
        mu = np.array(C.solve(list(psi)))
        q = q - _tmv(DiJt, mu)
        pj = self.kern["psiJ"](S, q, self.c)
        psi, J = pj[:m], pj[m:].reshape(m, n, S)
        C = _Elimination([[_rows_sum(J[i] * DiJt[c]) for c in range(m)] for i in range(m)])
        Jdq = _mv(J, dq)
        nu = np.array(C.solve(list(Jdq)))
        dq = dq - _tmv(DiJt, nu)
        return q, dq, psi


class _Stacked:
    """Several batched (sampled) controllers simulated as one batch, samples in order."""

    continuous = False

    def __init__(self, parts):
        self.parts = list(parts)
        first = self.parts[0]
        if any(p.reference is not first.reference for p in self.parts):
            raise ArgumentError("stacked batched controllers must share their reference")
        if any(getattr(p, "continuous", False) for p in self.parts):
            raise ArgumentError("a continuous-time controller cannot be stacked with others")
        self.reference = first.reference
        self.robot = first.robot
        self.samples = sum(p.samples for p in self.parts)
        self.n_states = max(p.n_states for p in self.parts)
        self.feedforward = any(getattr(p, "feedforward", False) for p in self.parts)
        self._slices, a = [], 0
        for p in self.parts:
            self._slices.append(slice(a, a + p.samples))
            a += p.samples
        m = self.robot.m
        lam0 = [
            np.zeros((m, p.samples)) if p.lam0_measured is None else p.lam0_measured
            for p in self.parts
        ]
        self.lam0_measured = np.concatenate(lam0, axis=1)

    def initial_state(self, q0, dq0):
        z = np.zeros((self.n_states, self.samples))
        for p, sl in zip(self.parts, self._slices, strict=True):
            z[: p.n_states, sl] = p.initial_state(q0, dq0)
        return z

    def update(self, ref, k, q, dq, lam, z, kern, c):
        u = np.empty_like(q)
        dz = np.zeros_like(z)
        for p, sl in zip(self.parts, self._slices, strict=True):
            cs = [v[sl] for v in c] if _per_sample(c) else c
            u[:, sl], dz[: p.n_states, sl] = p.update(
                ref.part(sl), k, q[:, sl], dq[:, sl], lam[:, sl], z[: p.n_states, sl], kern, cs
            )
        return u, dz


def _substeps(value, S, continuous):
    """``substeps`` validated: a positive int, or (sampled controllers) ``S`` of them."""
    if value is None:
        return 4 if continuous else 1
    if np.ndim(value) == 1 and not continuous:
        a = np.asarray(value)
        if a.shape == (S,) and a.dtype.kind in "iu" and np.all(a >= 1):
            return a.astype(int)
    elif not isinstance(value, bool) and isinstance(value, int | np.integer) and value >= 1:
        return int(value)
    raise ArgumentError(
        f"substeps must be a positive int (or, sampled, one per sample), got {value!r}"
    )


def _per_joint(value, n, S, name):
    if value is None:
        return None
    a = _vector_param(value, n, S, name)
    if np.any(a < 0):
        raise ArgumentError(f"{name} must be nonnegative")
    return a


def _lag_weights(h, tau):
    """Weights ``(e, w0, wm, w1)`` of one step ``h`` of the force sensor ``tau f' = lambda - f``.

    ``f(t + h) = e f(t) + w0 lambda(t) + wm lambda(t + h/2) + w1 lambda(t + h)``: the exact
    solution for ``lambda`` quadratic through its three Runge-Kutta nodes (an exponential
    integrator: stable and accurate for every ``h / tau``, so a short lag needs no
    shorter step).  With ``a = h / tau``, ``e = exp(-a)`` and the moments ``mu_k = int_0^1
    a exp(-a (1 - s)) s^k ds`` (a series for ``a <= 1``; ``mu_k = 1 - k mu_(k-1) / a``
    above), the weights are the moments of the Lagrange polynomials of the nodes ``0, 1/2,
    1``: ``w0 = mu0 - 3 mu1 + 2 mu2``, ``wm = 4 mu1 - 4 mu2``, ``w1 = 2 mu2 - mu1``
    (``e + w0 + wm + w1 = 1``: a constant force is read exactly).

    References
    ----------
    M. Hochbruck, A. Ostermann, "Exponential integrators", Acta Numerica 19 (2010)
    209-286, Sec. 2 (exponential quadrature).
    """
    a = np.asarray(h, dtype=float).reshape(1, -1) / tau
    e = np.exp(-a)
    small = a <= 1.0
    mu = []
    for k in range(3):
        # series: mu_k = a sum_j (-a)^j k! / (k + j + 1)!
        term = a * math.factorial(k) / math.factorial(k + 1)
        ser = term.copy()
        for j in range(1, 24):
            term = term * (-a) / (k + j + 1)
            ser = ser + term
        with np.errstate(divide="ignore", invalid="ignore"):
            rec = 1.0 - e if k == 0 else 1.0 - k * mu[-1] / a
        mu.append(np.where(small, ser, rec))
    m0, m1, m2 = mu
    return e, m0 - 3.0 * m1 + 2.0 * m2, 4.0 * m1 - 4.0 * m2, 2.0 * m2 - m1


def _run(robot, ctrl, ref, kern, alpha, c, q0, dq0, lam0, N, Ts, substeps, w, fric, tau,
         projection, limit, contact, record):  # fmt: skip
    n, m, S = robot.n, robot.m, ctrl.samples
    cont = bool(getattr(ctrl, "continuous", False))
    plant = _BatchPlant(robot, alpha, c, w, *fric, kern, S)
    if contact is not None:  # the compliant contact: same friction, no multiplier to solve
        from .batch_contact import CompliantBatchPlant

        plant = CompliantBatchPlant(kern["free"], alpha, c, *contact, plant.force, n, m, S)
    # substeps: an int, or one per sample (S,): sample s takes substeps[s] steps of
    # Ts / substeps[s] and holds its state through the others' remaining steps
    per = np.ndim(substeps) == 1
    h = Ts / (np.asarray(substeps, dtype=float) if per else substeps)
    steps = np.asarray(substeps) if per else None
    substeps = int(np.max(substeps))
    q = (q0 if q0.ndim == 2 else np.broadcast_to(q0[:, None], (n, S))).copy()
    dq = np.broadcast_to(dq0[:, None], (n, S)).copy()
    z = ctrl.initial_state(q0, dq0).astype(float)
    zq, zdq, zz = q.copy(), dq.copy(), z.copy()
    lam_meas = lam0.copy()
    filt = lam0.copy() if tau is not None else None
    lag_w = None if tau is None else _lag_weights(h, tau)
    failed = np.zeros(S, dtype=bool)
    t_fail = np.full(S, np.nan)
    i1 = robot._i1
    # metric accumulators
    max_e = np.zeros((n, S))
    sum_e2 = np.zeros((n, S))
    max_f = np.zeros((m, S))
    sum_f2 = np.zeros((m, S))
    energy = np.zeros(S)
    chat = np.zeros((n, S))
    drift = np.zeros(S)
    u_prev = None
    series = {"q": [], "lam": [], "u": [], "e": []}
    big = FORCE_LIMIT_FACTOR * limit if limit is not None else None

    def continuous_stage(qs, vs, zs, i):
        kv = kern["kkt"].values(qs, vs, alpha, c, w)
        us, dzs = ctrl.update_continuous(ref, i, qs, vs, zs, kv)
        a_, l_ = plant.solve(_KKT(kv, n, m), us, vs)
        return a_, l_, dzs, us

    for k in range(N + 1):
        t = k * Ts
        kr = 2 * k * substeps if cont else k  # the row of the reference table
        if k and projection:
            q, dq, psi = plant.project(q, dq)
        else:
            psi = kern["psiJ"](S, q, c)[:m]
        if cont:
            a, lam_plus, dz, u = continuous_stage(q, dq, z, kr)
        else:
            kkt = plant.factor(q, dq)
            plant.track(kkt)
            if k:
                lam_meas = plant.solve(kkt, u_prev, dq)[1] if tau is None else filt
            u, dz = ctrl.update(ref, k, q, dq, lam_meas, z, kern, c)
            a, lam_plus = plant.solve(kkt, u, dq)
        # divergence: torques and multipliers (and the states, below)
        bad = ~np.isfinite(u).all(0) | ~np.isfinite(lam_plus).all(0)
        if big is not None:
            bad |= (np.abs(u).max(0) > big) | (np.abs(lam_plus).max(0) > big)
        bad &= ~failed
        if bad.any():
            failed |= bad
            t_fail[bad] = t
        e = q - ref.q[:, kr, None]
        ef = lam_plus - ref.lam[:, kr, None]
        np.maximum(max_e, np.abs(e), out=max_e)
        sum_e2 += e * e
        np.maximum(max_f, np.abs(ef), out=max_f)
        sum_f2 += ef * ef
        np.maximum(drift, np.abs(psi).max(0), out=drift)
        if u_prev is not None:
            chat += np.abs(u - u_prev)
        if record:
            series["q"].append(q.copy())
            series["lam"].append(lam_plus.copy())
            series["u"].append(u.copy())
        series["e"].append(e[i1].copy())
        if k == N or failed.all():
            break
        energy += Ts * _rows_sum(u * u)
        # fourth-order Runge-Kutta (torque held, or the continuous law at every stage)
        for j in range(substeps):
            i = 2 * (k * substeps + j)
            if j:
                if cont:
                    a, lam, dz, _ = continuous_stage(q, dq, z, i)
                else:
                    kkt = plant.factor(q, dq)
                    plant.track(kkt)
                    a, lam = plant.solve(kkt, u, dq)
            else:
                lam = lam_plus
            k1v, k1z = a, dz
            q2, v2 = q + 0.5 * h * dq, dq + 0.5 * h * k1v
            if cont:
                a2, l2, d2, _ = continuous_stage(q2, v2, z + 0.5 * h * k1z, i + 1)
                q3, v3 = q + 0.5 * h * v2, dq + 0.5 * h * a2
                a3, l3, d3, _ = continuous_stage(q3, v3, z + 0.5 * h * d2, i + 1)
                q4, v4 = q + h * v3, dq + h * a3
                a4, l4, d4, _ = continuous_stage(q4, v4, z + h * d3, i + 2)
                z = z + (h / 6.0) * (k1z + 2.0 * d2 + 2.0 * d3 + d4)
            else:
                a2, l2 = plant.rhs(q2, v2, u)
                q3, v3 = q + 0.5 * h * v2, dq + 0.5 * h * a2
                a3, l3 = plant.rhs(q3, v3, u)
                q4, v4 = q + h * v3, dq + h * a3
                a4, l4 = plant.rhs(q4, v4, u)
            done = None if steps is None or j < steps.min() else j >= steps
            if tau is not None:  # exact for lambda quadratic through the RK4 stages
                f_new = lag_w[0] * filt + lag_w[1] * lam + lag_w[2] * (0.5 * (l2 + l3))
                f_new = f_new + lag_w[3] * l4
                filt = f_new if done is None else np.where(done, filt, f_new)
            q_new = q + (h / 6.0) * (dq + 2.0 * v2 + 2.0 * v3 + v4)
            dq_new = dq + (h / 6.0) * (k1v + 2.0 * a2 + 2.0 * a3 + a4)
            if done is None:
                q, dq = q_new, dq_new
            else:
                q, dq = np.where(done, q, q_new), np.where(done, dq, dq_new)
        if not cont:
            z = z + Ts * dz  # forward Euler of the sampled controller's states
        bad = ~(np.isfinite(q).all(0) & np.isfinite(dq).all(0) & np.isfinite(z).all(0))
        if limit is not None:
            bad |= (np.abs(q).max(0) > limit) | (np.abs(dq).max(0) > limit)
        bad |= failed
        if bad.any():
            new = bad & ~failed
            failed |= new
            t_fail[new] = t + Ts
            # freeze the failed samples at a harmless state: the others go on
            q[:, bad], dq[:, bad], z[:, bad] = zq[:, bad], zdq[:, bad], zz[:, bad]
            if filt is not None:
                filt[:, bad] = lam0[:, bad]
            u[:, bad] = 0.0
        u_prev = u
    cnt = N + 1
    metrics = {
        "max_tracking_error_rad": max_e.max(0),
        "rms_tracking_error_rad": np.sqrt(_rows_sum(sum_e2 / cnt)),
        "final_force_error": np.abs(ef).max(0),
        "max_force_error": max_f.max(0),
        "rms_force_error": np.sqrt(_rows_sum(sum_f2 / cnt)),
        "control_energy": energy,
        "chattering": _rows_sum(chat),
        "max_constraint_drift": drift,
    }
    if contact is not None:
        metrics["contact_switches"] = plant.switches
        metrics["contact_losses"] = plant.losses
    for v in metrics.values():
        v[failed] = np.nan
    return metrics, failed, t_fail, series, plant.n_solves


def simulate_batch(
    robot,
    controller,
    *,
    t_final,
    alpha=None,
    constants=None,
    q0=None,
    dq0=None,
    sample_time=1e-3,
    lam0_measured=None,
    substeps=None,
    baumgarte=20.0,
    projection=True,
    friction_viscous=None,
    friction_coulomb=None,
    coulomb_velocity=1e-2,
    sensor_tau=None,
    contact_stiffness=None,
    contact_damping=None,
    divergence_limit=1e6,
    record=False,
    error_estimate=False,
):
    """Simulate ``controller.samples`` sampled closed loops together (see the module notes).

    Parameters
    ----------
    robot : ConstrainedRobot
    controller : batched controller, or a sequence of them
        From :mod:`sliding.batch_control` (see :func:`~sliding.batch_control.batch_controller`);
        a sequence is simulated as one batch, its samples in order (the controllers share
        the reference; their laws may differ).
    t_final : float
        Length (s), a multiple of ``sample_time``.
    alpha : (r,) or (S, r), optional
        True parameters of the plants (default ``robot.nominal``).
    constants : (c,) or (S, c), optional
        Values of the model's constants (:attr:`ConstrainedRobot.constants`, in that
        order), shared or per sample (default the robot's): other link lengths per
        sample.  The plants *and* the controllers use them (the kinematics are known to
        every design: the controllers' kernels and the PD's inverse-dynamics feedforward
        are evaluated with each sample's constants); the reference table is shared, so the
        joint reference must not depend on them (it does not for the paper's circle,
        ``q2_d = q2*`` for every length).
    q0, dq0 : (n,), optional
        Initial state, shared (default the operating point at rest); with the compliant
        contact ``q0`` may be off the surface and given per sample, ``(S, n)``
        (:meth:`sliding.contact.Compliant.pressed_configuration`: a preloaded start).
    sample_time : float
        Controller period (s; zero-order hold).
    lam0_measured : (m,) or (S, m), optional
        The first force reading (default: the controller's, zero for the sliding-mode laws,
        ``lambda_d(0)`` for the PD).
    substeps : int or (S,) ints, optional
        Runge-Kutta steps per sample period (default 1 for a sampled controller, 4 for a
        continuous one: its reference enters at every stage, and a reference whose
        acceleration jumps between two grid points, as the paper's at ``t = pi / 1.26``,
        costs the fixed step its order there); one per sample for sampled controllers
        (sample ``s`` takes ``substeps[s]`` steps of ``Ts / substeps[s]``).  With the
        compliant contact every sample takes at least the steps of
        :func:`sliding.batch_contact.contact_substeps` for its own contact mode, so its
        result does not depend on the other samples (``info["substeps_per_sample"]``;
        ``info["substeps"]`` is the largest).
    baumgarte : float
        Baumgarte frequency (rad/s).
    projection : bool
        Project onto the manifold after every sample period.
    friction_viscous, friction_coulomb : scalar, (n,) or (S, n), optional
        Joint friction ``-b_v q' - b_c tanh(q' / v_c)`` (N m s/rad, N m; default none).
    coulomb_velocity : float
        ``v_c`` of the smooth Coulomb term (rad/s).
    sensor_tau : scalar or (S,), optional
        Time constant of a first-order force sensor (s; default: an ideal reading of
        ``lambda(t_k^-)``).  Its filter is integrated exactly for the force quadratic
        through each step's Runge-Kutta nodes (exponential quadrature), so a lag shorter
        than the step needs no extra steps.
    contact_stiffness, contact_damping : scalar, (m,) or (S, m), optional
        The compliant one-sided contact of :mod:`sliding.contact` instead of the rigid
        constraint (:mod:`sliding.batch_contact`): ``k > 0`` and ``d >= 0`` per constraint
        and sample, in the units of :class:`~sliding.contact.Compliant` (default: rigid;
        damping 0).  Sampled controllers only; no projection.  The metrics then also have
        ``contact_switches`` and ``contact_losses`` per sample.
    divergence_limit : float or None
        As :func:`sliding.plant.simulate`; a sample beyond it fails, the others go on.
    record : bool
        Keep the time series of ``q``, ``lambda``, ``u``.
    error_estimate : bool
        Also run with ``2 * substeps`` and report the step-halving error estimate.

    Returns
    -------
    BatchResult

    Raises
    ------
    ArgumentError
        Bad options (``t_final`` not a multiple of ``sample_time``, ``substeps < 1``, a
        controller without the batched interface, negative friction, nonpositive
        ``sensor_tau``, a nonpositive contact stiffness or negative damping, a contact
        with a continuous-time controller); an ``alpha`` that is not a physical parameter
        set for some sample (``D(q0)`` not positive definite, as
        :meth:`~sliding.model.ConstrainedRobot.check_inertia`; the message lists them).
    DimensionError, NonFiniteError
        Arrays of the wrong shape or with NaN or Inf.
    OffManifoldError
        ``q0``, ``dq0`` off the manifold.

    Notes
    -----
    Per sample the recorded signals and the metrics are those of the sampled mode of
    :func:`sliding.plant.simulate` (``lambda(t_k^+)``, ``q`` after the projection) and
    :mod:`sliding.results` (RMS with the uniform weights of a uniform grid, energy
    ``sum Ts |u_k|^2`` over ``k < N``, chattering the total variation of ``u``).  Each
    sample's numbers depend only on its own data, not on the other samples of the batch
    (every operation is elementwise over the samples).

    References
    ----------
    E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*,
    Springer, 1993, Sec. II.1, II.4.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper
    >>> from sliding.batch import simulate_batch
    >>> from sliding.batch_control import batch_controller
    >>> robot = paper.robot()
    >>> ref = paper.reference(robot)
    >>> ctrls = [paper.controller(robot) for _ in range(3)]
    >>> for c in ctrls:
    ...     c.reference = ref
    >>> alphas = np.array(paper.ALPHA_TRUE) * np.array([[1.0], [1.1], [0.9]])
    >>> res = simulate_batch(robot, batch_controller(ctrls), t_final=0.5, alpha=alphas,
    ...                      q0=paper.Q0)
    >>> bool(np.all(res.metrics["max_tracking_error_rad"] < 0.06)), res.failed.tolist()
    (True, [False, False, False])
    """
    t0 = time.perf_counter()
    require_robot(robot)
    if isinstance(controller, list | tuple):
        controller = controller[0] if len(controller) == 1 else _Stacked(controller)
    step = "update_continuous" if getattr(controller, "continuous", False) else "update"
    if not all(hasattr(controller, a) for a in ("samples", step, "initial_state")):
        raise ArgumentError(
            "controller must be a batched controller (see sliding.batch_control), "
            f"got {type(controller).__name__}"
        )
    n, m, r, S = robot.n, robot.m, robot.r, controller.samples
    t_final = as_positive(t_final, "t_final")
    Ts = as_positive(sample_time, "sample_time")
    N = int(round(t_final / Ts))
    if N < 1 or abs(N * Ts - t_final) > 1e-9 * t_final:
        raise ArgumentError("t_final must be a positive multiple of sample_time")
    substeps = _substeps(substeps, S, getattr(controller, "continuous", False))
    alpha = _vector_param(robot._alpha(None) if alpha is None else alpha, r, S, "alpha")
    if constants is None:
        c = robot._cl
    else:
        c = _vector_param(constants, len(robot._cl), S, "constants")
        c = [np.array(np.broadcast_to(v, (S,))) for v in c]  # per sample, even if shared
    q0 = robot.operating_point if q0 is None else q0
    dq0 = np.zeros(n) if dq0 is None else as_vector(dq0, n, "dq0")
    if contact_stiffness is None:
        q0 = as_vector(q0, n, "q0")
        robot.check_on_manifold(q0, dq0)
    else:  # off the surface allowed, one configuration per sample allowed
        q0 = np.ascontiguousarray(np.broadcast_to(_vector_param(q0, n, S, "q0"), (n, S)))
    if lam0_measured is None:
        lam0 = controller.lam0_measured
        lam0 = np.zeros((m, S)) if lam0 is None else np.asarray(lam0, dtype=float)
    else:
        lam0 = np.broadcast_to(_vector_param(lam0_measured, m, S, "lam0_measured"), (m, S))
    lam0 = np.array(lam0, dtype=float)
    visc = _per_joint(friction_viscous, n, S, "friction_viscous")
    coul = _per_joint(friction_coulomb, n, S, "friction_coulomb")
    v_c = as_positive(coulomb_velocity, "coulomb_velocity")
    tau = None
    if sensor_tau is not None:
        tau = np.asarray(sensor_tau, dtype=float).reshape(1, -1)
        if tau.shape[1] not in (1, S) or not np.all(np.isfinite(tau)) or np.any(tau <= 0):
            raise ArgumentError(f"sensor_tau must be positive (a scalar or {S} values)")
    w = as_positive(baumgarte, "baumgarte", allow_zero=True)
    limit = None if divergence_limit is None else as_positive(divergence_limit, "divergence_limit")
    kern = _kernels(robot)
    _check_inertia(kern, S, q0, alpha, c, n)
    ff = getattr(controller, "feedforward", False)
    cont = bool(getattr(controller, "continuous", False))
    contact, rate = None, None
    if contact_stiffness is not None:
        from .batch_contact import contact_setup

        if cont:
            raise ArgumentError("the compliant contact needs a sampled controller")
        contact, rate, own = contact_setup(
            contact_stiffness, contact_damping, kern["free"], alpha, c, q0, dq0, Ts, m, S
        )
        projection = False
        substeps = np.maximum(substeps, own)  # per sample its own (see batch_contact)
    elif contact_damping is not None:
        raise ArgumentError("contact_damping needs contact_stiffness")
    if cont:
        if tau is not None:
            raise ArgumentError("a continuous-time controller reads no force sensor here")
        if not np.allclose(controller.plant_alpha, alpha, rtol=1e-12, atol=0.0) or (
            controller.baumgarte != w
        ):
            raise ArgumentError(
                "the exact PD realization uses the plant's own equations: its plant_alpha "
                "and baumgarte must be the simulation's alpha and baumgarte"
            )
        projection = False  # the continuous mode of sliding.plant.simulate has none

    def table(steps):
        tk = dict(feedforward=ff, kern=kern, constants=c)
        if cont:  # the reference at every Runge-Kutta stage: a grid of half steps
            return _ReferenceTable(
                controller.reference, robot, Ts / (2 * steps), 2 * N * steps, **tk
            )
        return _ReferenceTable(controller.reference, robot, Ts, N, **tk)

    ref = table(int(np.max(substeps)))
    fric = (visc, coul, v_c)
    run = (robot, controller, ref, kern, alpha, c, q0, dq0, lam0, N, Ts)
    opts = (w, fric, tau, bool(projection), limit, contact)
    with np.errstate(all="ignore"):
        metrics, failed, t_fail, series, n_solves = _run(*run, substeps, *opts, record)
        est = None
        if error_estimate:
            run2 = (robot, controller, table(2 * int(np.max(substeps))) if cont else ref, *run[3:])
            _, failed2, _, series2, _ = _run(*run2, 2 * substeps, *opts, False)
            if len(series["e"]) == len(series2["e"]):
                diff = np.abs(np.array(series["e"]) - np.array(series2["e"]))
                est = diff.max(axis=(0, 1))
            else:  # every sample failed in one of the runs
                est = np.full(S, np.nan)
            est[failed | failed2] = np.nan
    ts = np.arange(N + 1) * Ts
    n_steps = int(np.max(substeps))

    def stack(name):
        return np.array(series[name]).transpose(2, 0, 1) if record else None

    return BatchResult(
        metrics=metrics,
        failed=failed,
        failure_time=t_fail,
        error_estimate=est,
        t=ts,
        q=stack("q"),
        lam=stack("lam"),
        u=stack("u"),
        q_d=ref.q[:, :: 2 * n_steps].T.copy() if cont else ref.q.T.copy(),
        lam_d=ref.lam[:, :: 2 * n_steps].T.copy() if cont else ref.lam.T.copy(),
        info={
            "samples": S,
            "substeps": n_steps,
            "substeps_per_sample": np.broadcast_to(substeps, (S,)).astype(int),
            "sample_time": Ts,
            "n_solves": n_solves,
            "wall_time": time.perf_counter() - t0,
            "method": f"RK4, {n_steps} steps per sample period"
            + ("" if np.ndim(substeps) == 0 else " at most (per sample)"),
            "contact": "rigid" if contact is None else "compliant",
            "contact_rate_max": None if rate is None else float(np.max(rate)),
        },
    )
