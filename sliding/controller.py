"""The sliding-mode force/motion control law of the paper, and the controller interface.

Controller interface
--------------------
The simulator :func:`sliding.plant.simulate` drives any object with this interface
(:class:`Controller`, a :class:`typing.Protocol`):

``n_states : int``
    Number of internal states ``z`` of the controller (integrators).
``feedthrough : frozenset of str``
    Which *current* plant signals the output uses: ``"force"`` (the measured multiplier
    ``lambda``) and/or ``"acceleration"`` (``q''``).  They close an algebraic loop with the
    plant; see :func:`~sliding.plant.simulate` for how the loop is realized.
``initial_state(t0, q0, dq0) -> z0``
    The controller state at the start.
``output(t, q, dq, lam, z, ddq=None) -> u``
    The joint torques (also ``__call__``).
``state_derivative(t, q, dq, lam, z, ddq=None) -> z'``
    The derivative of the controller state.
``diagnostics(t, q, dq, lam, z, ddq=None) -> dict`` (optional)
    Extra signals to record (for this controller: ``s``, ``e_m``, ``e_f``).
``update(t, q, dq, lam, z, ddq=None) -> (u, z', diagnostics)`` (optional)
    All three from one evaluation; the sampled simulator prefers it.

``output`` must be a function of its arguments only (the simulator may call it more than
once at the same instant, e.g. while solving the algebraic loop); the controller's memory
belongs in ``z``.

The sliding-mode law
--------------------
With ``e_m = q1 - q1_d`` (15), the accumulated force error ``e_f`` (16), the reference
velocity ``qr1' = q1_d' - Lambda1 e_m - Lambda2 e_f`` (17), the sliding surface
``s1 = q1' - qr1'`` (19), the reduced regressor ``Y1(q, q', qr1', qr1'')`` (18) and the
matrix ``L`` of (11), the torque is (20)

.. math::

    u = Y_1 (\\hat\\alpha + \\varphi) - L s_1 - J^T \\lambda_d, \\qquad
    \\varphi_i = -\\bar\\alpha_i\\,\\mathrm{sat}\\big((s_1^T L^T Y_1)_i / \\epsilon_i\\big)

(24) with the boundary layer of the paper's remark (``sgn`` as an option).  The paper has
``hat alpha = 0`` (the default); a nominal ``hat alpha`` is the usual extension, with the
bounds ``bar alpha_i > |alpha_i - hat alpha_i|``.  Substituting into (14) gives
``D L s1' = Y1 (phi - tilde alpha) - B1 s1 - L s1 + J^T (lambda - lambda_d)``
(``tilde alpha = alpha - hat alpha``; erratum 4: ``+`` on the force term), so with
``A = L^T D L`` and Properties 4 and 5

.. math::

    \\dot V = \\tfrac{d}{dt} \\tfrac12 s_1^T A s_1
       = -s_1^T L^T L s_1
         - \\sum_i \\big(\\bar\\alpha_i |\\sigma_i| + \\tilde\\alpha_i \\sigma_i\\big)
       \\le -s_1^T L^T L s_1, \\qquad \\sigma = Y_1^T L s_1

outside the boundary layer (errata 5, 6: the paper's sign of ``phi`` is right, the final
bound has a minus sign).

The damping term ``-L s1`` carries the paper's implicit gain of 1 (in SI units,
1 N m s/rad on a joint torque): it is not invariant under a change of units.  The same
arm written in millimetres (lengths, gravity and the parameters ``alpha``, ``bar alpha``
rescaled accordingly) gets relatively 1e6 times less damping, and its tracking error
changes slightly (0.030500 rad against 0.030460 on the paper's task, measured by a
review); the law has no parameter for this gain yet, so compare designs in SI units.

Two readings of the force error (erratum 8)
-------------------------------------------
``force_error="multiplier"`` (default) uses ``e_f = int (lambda - lambda_d) dt`` in
``R^m`` with ``Lambda2`` of shape ``(n - m, m)``.  ``force_error="joint"`` is (16) as
printed: ``e_f = int (f - f_d) dt`` in joint space, ``f = J(q)^T lambda``,
``f_d = J(q_d)^T lambda_d``, with ``Lambda2`` of shape ``(n - m, n)``.  Since
``f - f_d ~ J^T (lambda - lambda_d)`` only ``Lambda2 J^T`` (an ``(n - m) x m`` gain) acts
in the joint reading: in the paper's example ``J = [0, -2 l1 l2 sin q2*]``, so the joint
reading with ``Lambda2 = [., 1]`` is the multiplier reading with
``Lambda2 = -2 l1 l2 sin q2* = -1.576`` -- the opposite *sign*.

The multiplier reading is the default because (i) it is dimensionally the natural one
(``q1`` has ``n - m`` and ``lambda`` has ``m`` components; the joint-space force lives in
the ``m``-dimensional range of ``J^T`` anyway, and ``L^T f = 0``), and (ii) on the paper's
example with the paper's ``Lambda2 = 1`` it is the reading whose slow sliding mode is
stable: on ``s1 = 0`` the force error obeys ``e_m' + Lambda1 e_m + Lambda2 e_f = 0`` with
``e_f' = lambda - lambda_d`` a function of the position; the closed loop linearized at the
final set point (:func:`sliding.paper.slow_mode`) has a slow real eigenvalue of the sign
of ``-Lambda2_eff d lambda / d q1``, negative for the multiplier reading and positive
(a slow divergence) for the joint reading.  A scalar ``Lambda2`` means
``Lambda2 * ones``.

The algebraic loop (erratum 15): ``qr1''`` contains ``e_f' = f - f_d``, so the output
depends on the *current* measured force; ``feedthrough = {"force"}`` tells the simulator.

References
----------
Force/Motion Control of Constrained Robots Using Sliding Mode, Sections III-IV
(/work/shared/papers/sliding-mode-constrained-robots.md), with the errata of
/work/shared/notes/robot-paper-errata.md.  J.-J. E. Slotine and W. Li, *Applied
Nonlinear Control*, 1991, Sec. 7.2 (boundary layer).
"""

import math
from dataclasses import dataclass
from operator import mul
from typing import Protocol, runtime_checkable

import numpy as np

from ._kernels import check_J2_rows, sliding_law, sliding_law_sat
from ._numerics import as_positive, as_real, as_square_or_scalar, as_vector
from .exceptions import ArgumentError, DimensionError
from .reference import check_reference

__all__ = ["Controller", "SlidingModeController", "ControlEvaluation"]


@runtime_checkable
class Controller(Protocol):
    """Interface of a controller that :func:`sliding.plant.simulate` can drive."""

    n_states: int
    feedthrough: frozenset

    def initial_state(self, t0, q0, dq0): ...

    def output(self, t, q, dq, lam, z, ddq=None): ...

    def state_derivative(self, t, q, dq, lam, z, ddq=None): ...


@dataclass(frozen=True, eq=False)
class ControlEvaluation:
    """All intermediate signals of one evaluation of the sliding-mode law.

    Attributes
    ----------
    u : ndarray, (n,)
        Joint torques (20).
    s : ndarray, (n - m,)
        Sliding surface ``s1`` (19).
    e_m, de_m : ndarray, (n - m,)
        Motion error (15) and its derivative.
    e_f, de_f : ndarray
        Accumulated force error (16) (the controller state) and its derivative, in the
        chosen reading (``n`` joint-space components or ``m`` multiplier components).
    dqr, ddqr : ndarray, (n - m,)
        Reference velocity (17) and its derivative.
    Y1 : ndarray, (n, r)
        Reduced regressor (18).
    sigma : ndarray, (r,)
        ``(s1^T L^T Y1)_i``, the arguments of the switching functions.
    phi : ndarray, (r,)
        Switching function (24).
    L : ndarray, (n, n - m)
    """

    u: np.ndarray
    s: np.ndarray
    e_m: np.ndarray
    de_m: np.ndarray
    e_f: np.ndarray
    de_f: np.ndarray
    dqr: np.ndarray
    ddqr: np.ndarray
    Y1: np.ndarray
    sigma: np.ndarray
    phi: np.ndarray
    L: np.ndarray

    def __repr__(self):
        return (
            f"ControlEvaluation(u={np.round(self.u, 6).tolist()}, "
            f"s={np.round(self.s, 6).tolist()}, phi={np.round(self.phi, 6).tolist()})"
        )


class _FromUpdate:
    """``output``, ``state_derivative`` and ``__call__`` of a controller from its
    ``update(t, q, dq, lam, z, ddq) -> (u, z', diagnostics)``."""

    def output(self, t, q, dq, lam, z, ddq=None):
        """Joint torques ``u``."""
        return self.update(t, q, dq, lam, z, ddq)[0]

    def __call__(self, t, q, dq, lam, z, ddq=None):
        """Joint torques ``u`` (:meth:`output`)."""
        return self.output(t, q, dq, lam, z, ddq)

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        """Derivative ``z'`` of the controller state."""
        return self.update(t, q, dq, lam, z, ddq)[1]


class _LastEvaluation(_FromUpdate):
    """Memo of the last ``_compute(t, q, dq, lam, z)`` of a controller, the ``update`` of
    the controllers built on it.

    The simulator asks for ``output``, ``state_derivative`` and the diagnostics at the same
    arguments (and the exact loop solver repeats arguments): one evaluation serves them
    all.  The key is made of the bytes of the arrays, so a changed entry is a new key.
    """

    _last_key = None
    _last = None

    def _evaluate(self, t, q, dq, lam, z):
        key = (t, q.tobytes(), dq.tobytes(), None if lam is None else np.asarray(lam).tobytes(),
               z.tobytes())  # fmt: skip
        if key == self._last_key:
            return self._last
        out = self._compute(t, q, dq, lam, z)
        self._last_key, self._last = key, out
        return out

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, z', diagnostics)`` from one (memoized) evaluation."""
        return self._evaluate(t, q, dq, lam, np.asarray(z, dtype=float))


class SlidingModeController(_LastEvaluation):
    """The sliding-mode force/motion controller (17), (19), (20), (24).

    Parameters
    ----------
    robot : ConstrainedRobot
        The controller's model: kinematics, constraint and regressor structure (its
        parameter values are not used; the law uses only the bounds and ``alpha_nominal``).
        Its partition defines ``q1``.
    reference : Reference
        Desired motion and multiplier.
    Lambda1 : float or (n - m, n - m) array
        Motion gain (scalar: ``Lambda1 * I``).  On the surface ``s1 = 0`` with
        ``Lambda2 = 0`` the motion error obeys ``e_m' = -Lambda1 e_m``: ``-Lambda1`` must be
        Hurwitz for tracking (not checked, so that unstable choices can be studied).
    Lambda2 : float or array
        Force gain, ``(n - m, n)`` for ``force_error="joint"``, ``(n - m, m)`` for
        ``"multiplier"`` (scalar: ``Lambda2 * ones``).
    alpha_bound : sequence of float, length r
        Parameter bounds ``bar alpha_i > |alpha_i - hat alpha_i|`` (positive).
    epsilon : float or sequence of float, optional
        Boundary-layer thicknesses ``epsilon_i`` (positive; default 0.05).
    switching : {"sat", "sgn"}, optional
        ``sat(sigma / epsilon)`` (default) or the discontinuous ``sgn(sigma)`` of (24).
    force_error : {"multiplier", "joint"}, optional
        Reading of (16), see the module notes (default ``"multiplier"``).
    alpha_nominal : sequence of float, optional
        Nominal parameters ``hat alpha`` (default zero, the paper's law).

    Raises
    ------
    ArgumentError
        ``robot`` is not a :class:`~sliding.model.ConstrainedRobot`, ``reference`` not a
        :class:`~sliding.reference.Reference`; negative bounds, nonpositive thicknesses,
        unknown options.
    DimensionError
        Gains or bounds of the wrong shape, a reference of a robot of another size.
    NonFiniteError
        Gains, bounds or thicknesses with NaN or Inf.

    Notes
    -----
    The law and its Lyapunov argument are in the module notes.  With
    ``bar alpha_i > |alpha_i - hat alpha_i|`` the switching term dominates the parameter
    error outside the boundary layer, so ``V = s1^T A s1 / 2`` decreases and ``s1`` reaches
    the layer ``|sigma_i| <= epsilon_i`` in finite time (with ``"sat"``: ultimate
    boundedness, erratum 14; with ``"sgn"``: sliding on ``s1 = 0`` with chattering under
    sampling).  The output depends on the current multiplier (``feedthrough = {"force"}``,
    erratum 15).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section III, (15)-(25), with the errata listed on the errata page of the documentation.
    J.-J. E. Slotine, W. Li, *Applied Nonlinear Control*, Prentice Hall, 1991, Ch. 7
    (sliding surfaces, the boundary layer ``sat(s / epsilon)``) and Ch. 9 (the robot's
    linear parametrization and skew-symmetry).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper
    >>> robot = paper.robot()
    >>> ctrl = paper.controller(robot)
    >>> q0, dq0 = robot.operating_point, np.zeros(2)
    >>> u = ctrl(0.0, q0, dq0, np.zeros(1), ctrl.initial_state(0.0, q0, dq0))
    >>> u.shape, ctrl.feedthrough == frozenset({"force"})
    ((2,), True)
    """

    def __init__(
        self,
        robot,
        reference,
        *,
        Lambda1,
        Lambda2,
        alpha_bound,
        epsilon=0.05,
        switching="sat",
        force_error="multiplier",
        alpha_nominal=None,
    ):
        check_reference(robot, reference)
        n, m, r = robot.n, robot.m, robot.r
        k = n - m
        if switching not in ("sat", "sgn"):
            raise ArgumentError(f"switching must be 'sat' or 'sgn', got {switching!r}")
        if force_error not in ("joint", "multiplier"):
            raise ArgumentError(f"force_error must be 'joint' or 'multiplier', got {force_error!r}")
        self.robot = robot
        self.reference = reference
        self.switching = switching
        self.force_error = force_error
        self.Lambda1 = as_square_or_scalar(Lambda1, k, "Lambda1")
        cols = n if force_error == "joint" else m
        if np.ndim(Lambda2) == 0:
            L2 = float(Lambda2) * np.ones((k, cols))
        else:
            L2 = Lambda2
        self.Lambda2 = as_square_or_scalar(L2, k, "Lambda2", cols=cols)
        self.alpha_bound = as_vector(alpha_bound, r, "alpha_bound")
        if np.any(self.alpha_bound < 0):
            raise ArgumentError("alpha_bound must be nonnegative")
        eps = np.full(r, as_positive(epsilon, "epsilon")) if np.ndim(epsilon) == 0 else epsilon
        self.epsilon = as_vector(eps, r, "epsilon")
        if switching == "sat" and np.any(self.epsilon <= 0):
            raise ArgumentError("epsilon must be positive")
        self.alpha_nominal = (
            np.zeros(r) if alpha_nominal is None else as_vector(alpha_nominal, r, "alpha_nominal")
        )
        self.n_states = cols
        self.feedthrough = frozenset({"force"})
        self._i1 = robot._i1
        self._joint = force_error == "joint"
        self._sat = switching == "sat"
        self._neg_bound = -self.alpha_bound
        self._inv_eps = 1.0 / self.epsilon if self._sat else None
        # the lean evaluation's copies (Python floats) and the model's kernel
        self._k = k
        self._L1f, self._L2f = self.Lambda1.ravel().tolist(), self.Lambda2.ravel().tolist()
        self._neg_bound_l = self._neg_bound.tolist()
        self._inv_eps_l = self._inv_eps.tolist() if self._sat else [1.0] * r
        self._alpha_nominal_l = self.alpha_nominal.tolist()
        # the kernels, compiled at first use (once per model): sliding_law_sat for the
        # torque with "sat", sliding_law for "sgn" and for all signals (evaluate)
        self._kernel = self._fused = None

    # ------------------------------------------------------------------ interface

    def initial_state(self, t0, q0, dq0):
        """``e_f(0) = 0`` (erratum 11: the accumulated force error starts at zero)."""
        return np.zeros(self.n_states)

    def _reference_lists(self, t):
        """``(lambda_d, f_d, q1_d, q1_d', q1_d'')`` as lists (lean for a Reference)."""
        ref = self.reference
        lean = getattr(ref, "_lists", None)
        if lean is not None:
            _, _, _, lam, f, q1, dq1, ddq1 = lean(float(t))
            return lam, f, q1, dq1, ddq1
        p = ref(t)
        return p.lam.tolist(), p.f.tolist(), p.q1.tolist(), p.dq1.tolist(), p.ddq1.tolist()

    def _law_flat(self, t, ql, dql, laml, zl):
        """The kernel's flat output and its block offsets (``J2`` checked)."""
        robot = self.robot
        lam_d, f_d, rq1, rdq1, rddq1 = self._reference_lists(t)
        if self._kernel is None:
            self._kernel = sliding_law(robot, self._joint)
        fun, o = self._kernel
        try:
            flat = fun(ql, dql, laml, zl, lam_d, f_d, rq1, rdq1, rddq1, self._L1f, self._L2f,
                       robot._cl)  # fmt: skip
        except ZeroDivisionError:
            robot._check_J2(robot._k_psiJ(np.array(ql))[1])
            raise  # pragma: no cover - _check_J2 raises first
        n = robot.n
        check_J2_rows(robot, [flat[i * n : (i + 1) * n] for i in range(robot.m)])
        return flat, o

    def _compute_lists(self, t, ql, dql, laml, zl):
        """The law (17)-(20), (24) on Python floats (lists in, lists out).

        On the small vectors of these robots numpy's per-call overhead costs more than the
        arithmetic: the smooth part is one lambdified kernel
        (:func:`sliding._kernels.sliding_law`), the switching term is applied here.
        """
        robot = self.robot
        n, k, r = robot.n, self._k, robot.r
        flat, o = self._law_flat(t, ql, dql, laml, zl)
        phi, u = self._switching(flat, o)
        if self._sat:  # the torque of update, to the last bit (its kernel sums in its order)
            u = self._update_lists(t, ql, dql, laml, zl)[0]
        Y1f, sigma = flat[o[2] : o[3]], flat[o[3] : o[4]]
        s1, e_m, de_m = flat[o[6] : o[7]], flat[o[7] : o[8]], flat[o[8] : o[9]]
        dqr, ddqr, de_f = flat[o[9] : o[10]], flat[o[10] : o[11]], flat[o[5] : o[6]]
        L = [flat[o[1] + i * k : o[1] + (i + 1) * k] for i in range(n)]
        Y1 = [Y1f[i * r : (i + 1) * r] for i in range(n)]
        return u, s1, e_m, de_m, de_f, dqr, ddqr, Y1, sigma, phi, L

    def _switching(self, flat, o):
        """``(phi, u)`` from the kernel's output: (24) and ``u = Y1 (hat alpha + phi) +
        (-L s1 - J^T lambda_d)`` (20)."""
        r = self.robot.r
        Y1f, sigma, rest = flat[o[2] : o[3]], flat[o[3] : o[4]], flat[o[4] : o[5]]
        nb = self._neg_bound_l
        if self._sat:  # -bar alpha_i sat(sigma_i / epsilon_i); NaN stays NaN
            xs = [x * ie for x, ie in zip(sigma, self._inv_eps_l, strict=True)]
            phi = [
                b * (1.0 if x > 1.0 else (-1.0 if x < -1.0 else x))
                for b, x in zip(nb, xs, strict=True)
            ]
        else:
            phi = [
                b * ((x > 0.0) - (x < 0.0)) if x == x else math.nan
                for b, x in zip(nb, sigma, strict=True)
            ]
        w = [a + b for a, b in zip(self._alpha_nominal_l, phi, strict=True)]
        u = [rest[i] + sum(map(mul, Y1f[i * r : (i + 1) * r], w)) for i in range(len(rest))]
        return phi, u

    def _compute(self, t, q, dq, lam, z):
        lam = np.asarray(lam, dtype=float)
        out = self._compute_lists(t, q.tolist(), dq.tolist(), lam.tolist(), z.tolist())
        return tuple(np.array(v, dtype=float) for v in out)

    def _signals(self, t, q, dq, lam, z):
        """``(t, q, dq, lam, z)`` checked: ``t`` a real number, the others array_like of
        lengths ``n, n, m, n_states`` (float arrays; NaN passes, as in numpy, so that the
        simulator's divergence checks see it)."""
        n, m = self.robot.n, self.robot.m
        out = [as_real(t, "t", finite=False)]
        for value, size, name in ((q, n, "q"), (dq, n, "dq"), (lam, m, "lam"),
                                  (z, self.n_states, "z")):  # fmt: skip
            if type(value) is not np.ndarray or value.shape != (size,) or value.dtype != float:
                try:
                    value = np.asarray(value, dtype=float)
                except (TypeError, ValueError):
                    raise ArgumentError(
                        f"{name} must be a real vector of length {size}, got {value!r}"
                    ) from None
                if value.ndim == 0 and size == 1:
                    value = value.reshape(1)
                if value.shape != (size,):
                    raise DimensionError(
                        f"{name} must be a vector of length {size} for {self.robot.name} "
                        f"(n = {n}, m = {m}, n_states = {self.n_states}), got shape "
                        f"{value.shape}"
                    )
            out.append(value)
        return out

    def output(self, t, q, dq, lam, z, ddq=None):
        """Joint torques ``u`` (20) from the measured ``q, q', lambda`` and the state ``e_f``.

        ``q, dq`` of length ``n``, ``lam`` of length ``m``, ``z`` of length
        :attr:`n_states` (array_like); :class:`~sliding.exceptions.DimensionError` for
        other lengths, :class:`~sliding.exceptions.ArgumentError` for a ``t`` or data that
        are not real numbers.
        """
        return self.update(t, q, dq, lam, z)[0]

    __call__ = output

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        """``e_f' = f - f_d`` (joint reading) or ``lambda - lambda_d`` (multiplier reading)."""
        return self.update(t, q, dq, lam, z)[1]

    def evaluate(self, t, q, dq, lam, z):
        """All intermediate signals as a :class:`ControlEvaluation` (validated inputs)."""
        n, m = self.robot.n, self.robot.m
        t = as_real(t, "t")
        q = as_vector(q, n, "q")
        dq = as_vector(dq, n, "dq")
        lam = as_vector(lam, m, "lam")
        z = as_vector(z, self.n_states, "z")
        u, s, e_m, de_m, de_f, dqr, ddqr, Y1, sigma, phi, L = self._evaluate(t, q, dq, lam, z)
        return ControlEvaluation(
            u=u,
            s=s,
            e_m=e_m,
            de_m=de_m,
            e_f=z.copy(),
            de_f=de_f,
            dqr=dqr,
            ddqr=ddqr,
            Y1=Y1,
            sigma=sigma,
            phi=phi,
            L=L,
        )

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, e_f', diagnostics)`` from one evaluation (what the simulator calls).

        Inputs as :meth:`output` (array_like, lengths checked).
        """
        t, q, dq, lam, z = self._signals(t, q, dq, lam, z)
        u, dz, diag = self._update_lists(t, q.tolist(), dq.tolist(), lam.tolist(), z.tolist())
        return np.array(u), np.array(dz), diag

    def _update_lists(self, t, ql, dql, laml, zl):
        """:meth:`update` on lists of floats (the simulator's list interface).

        With ``switching="sat"`` one kernel gives the torque
        (:func:`~sliding._kernels.sliding_law_sat`); with ``"sgn"`` the switching term is
        applied to the smooth part on lists (:meth:`_switching`).
        """
        if not self._sat:
            flat, o = self._law_flat(t, ql, dql, laml, zl)
            u = self._switching(flat, o)[1]
            diag = {"s": flat[o[6] : o[7]], "e_m": flat[o[7] : o[8]], "e_f": zl}
            return u, flat[o[5] : o[6]], diag
        robot = self.robot
        lam_d, f_d, rq1, rdq1, rddq1 = self._reference_lists(t)
        if self._fused is None:
            self._fused = sliding_law_sat(robot, self._joint)
            self._fused_args = (self._L1f, self._L2f, self._neg_bound_l, self._inv_eps_l,
                                self._alpha_nominal_l, robot._cl)  # fmt: skip
        fun, o = self._fused
        try:
            flat = fun(ql, dql, laml, zl, lam_d, f_d, rq1, rdq1, rddq1, *self._fused_args)
        except ZeroDivisionError:
            robot._check_J2(robot._k_psiJ(np.array(ql))[1])
            raise  # pragma: no cover - _check_J2 raises first
        n = robot.n
        J = flat[o[4] :]
        check_J2_rows(robot, [J[i * n : (i + 1) * n] for i in range(robot.m)])
        diag = {"s": flat[o[2] : o[3]], "e_m": flat[o[3] : o[4]], "e_f": zl}
        return flat[: o[1]], flat[o[1] : o[2]], diag

    def diagnostics(self, t, q, dq, lam, z, ddq=None):
        """Signals recorded by the simulator: ``s`` (19), ``e_m`` (15), ``e_f`` (16)."""
        ev = self._evaluate(t, q, dq, lam, z)
        return {"s": ev[1], "e_m": ev[2], "e_f": np.array(z, dtype=float)}

    def __repr__(self):
        return (
            f"SlidingModeController(switching={self.switching!r}, "
            f"force_error={self.force_error!r}, alpha_bound={self.alpha_bound.tolist()}, "
            f"epsilon={self.epsilon.tolist()})"
        )
