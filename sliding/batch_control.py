"""Batched controllers: one control law evaluated for many samples at once.

The laws of :class:`~sliding.controller.SlidingModeController` (``sat`` or ``sgn``
switching, multiplier reading of the force error),
:class:`~sliding.force_loop.ForceLoopSlidingController` and :class:`~sliding.pd.PDController`
(``derivatives="filter"``, sampled; ``"exact"``, continuous) written on arrays of shape
``(entries, samples)``, every parameter possibly different per sample, for the engine of
:mod:`sliding.batch`.  :func:`batch_controller` builds one from per-sample controllers of
the same law (what :mod:`sliding.study` does with the controllers of its designs).

Interface (what :func:`sliding.batch.simulate_batch` calls): ``samples``, ``n_states``,
``reference``, ``lam0_measured`` (the first force reading, or ``None`` for zero),
``initial_state(q0, dq0) -> z0 (n_states, S)`` and
``update(ref, k, q, dq, lam, z, kernels, c) -> (u, z')`` at the sample instant ``k`` of
the reference table ``ref``.

References
----------
"Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper), Section
III (the sliding-mode law).  N. H. McClamroch, D. Wang, IEEE Trans. Autom. Control 33
(1988) 419-426 (the force channel ``J^T``).  K. J. Astrom, T. Hagglund, *PID Controllers*,
2nd ed., ISA, 1995 (the filtered derivative).
"""

import numpy as np

from .batch import _Elimination, _matrix_param, _mv, _tmv, _vector_param
from .batch import sum_ as sum_j
from .exceptions import ArgumentError, DimensionError
from .model import require_robot

__all__ = [
    "BatchSlidingModeController",
    "BatchForceLoopController",
    "BatchPDController",
    "BatchPDExactController",
    "batch_controller",
]


def _pd_gains(Kp, Kd, n, k, m, S):
    """``Kp`` per sample and the blocks of ``Kd`` on ``(q1, q1', lambda)``."""
    N = 2 * k + m
    Kp = _matrix_param(Kp, (n, N), S, "Kp")
    Kd = _matrix_param(Kd, (n, N), S, "Kd")
    return Kp, (Kd[:, :k], Kd[:, k : 2 * k], Kd[:, 2 * k :])


class BatchSlidingModeController:
    """The sliding-mode law of :class:`~sliding.controller.SlidingModeController` for many
    samples at once (multiplier reading of the force error).

    Parameters
    ----------
    robot : ConstrainedRobot
    reference : Reference
        Shared by all samples.
    samples : int
    Lambda1 : (k, k) array or (S, k, k) array, or a scalar
    Lambda2 : (k, m) array or (S, k, m) array, or a scalar
    alpha_bound, epsilon, alpha_nominal : scalar, (r,) or (S, r)
        As in the per-sample law (``alpha_nominal`` default zero).
    switching : {"sat", "sgn"}

    Raises
    ------
    ArgumentError
        Unknown ``switching``, negative bounds, nonpositive ``epsilon``.
    DimensionError, NonFiniteError
        Parameters of the wrong shape or with NaN or Inf.

    Notes
    -----
    The law, (17)-(24) of the paper, is :mod:`sliding.controller`'s; ``z = e_f``
    (``n_states = m``), ``e_f' = lambda - lambda_d``.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section III.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.batch_control import BatchSlidingModeController
    >>> robot = paper.robot()
    >>> c = BatchSlidingModeController(robot, paper.reference(robot), 4, Lambda1=30.0,
    ...     Lambda2=1.0, alpha_bound=paper.ALPHA_BOUND, epsilon=[[0.05] * 3] * 4)
    >>> c.samples, c.n_states
    (4, 1)
    """

    feedthrough = frozenset({"force"})

    def __init__(self, robot, reference, samples, *, Lambda1, Lambda2, alpha_bound,
                 epsilon=0.05, alpha_nominal=0.0, switching="sat"):  # fmt: skip
        self.robot = require_robot(robot)
        self.reference = reference
        S = self.samples = int(samples)
        n, m, r = robot.n, robot.m, robot.r
        k = n - m
        if switching not in ("sat", "sgn"):
            raise ArgumentError(f"switching must be 'sat' or 'sgn', got {switching!r}")
        self._sat = switching == "sat"
        self.Lambda1 = (
            float(Lambda1) * np.eye(k)
            if np.ndim(Lambda1) == 0
            else _matrix_param(Lambda1, (k, k), S, "Lambda1")
        )
        self.Lambda2 = (
            float(Lambda2) * np.ones((k, m))
            if np.ndim(Lambda2) == 0
            else _matrix_param(Lambda2, (k, m), S, "Lambda2")
        )
        self.alpha_bound = _vector_param(alpha_bound, r, S, "alpha_bound")
        if np.any(self.alpha_bound < 0):
            raise ArgumentError("alpha_bound must be nonnegative")
        eps = _vector_param(epsilon, r, S, "epsilon")
        if self._sat and np.any(eps <= 0):
            raise ArgumentError("epsilon must be positive")
        self._inv_eps = 1.0 / eps if self._sat else None
        self.alpha_nominal = _vector_param(alpha_nominal, r, S, "alpha_nominal")
        self.n_states = m
        self.lam0_measured = None  # the sampled default: zero (erratum 11)

    def initial_state(self, q0, dq0):
        return np.zeros((self.n_states, self.samples))

    def _law(self, ref, k, q, dq, lam, e_f, kern, c):
        i1 = self.robot._i1
        dq1 = dq[i1]
        e_m = q[i1] - ref.q1[:, k, None]
        de_m = dq1 - ref.dq1[:, k, None]
        lam_d = ref.lam[:, k, None]
        de_f = lam - lam_d
        dqr = ref.dq1[:, k, None] - _mv(self.Lambda1, e_m) - _mv(self.Lambda2, e_f)
        ddqr = ref.ddq1[:, k, None] - _mv(self.Lambda1, de_m) - _mv(self.Lambda2, de_f)
        s = dq1 - dqr
        n, m, r = self.robot.n, self.robot.m, self.robot.r
        out = kern["ctrl"](q.shape[1], q, dq, dqr, ddqr, c)
        J = out[: m * n].reshape(m, n, -1)
        L = out[m * n : m * n + n * len(i1)].reshape(n, len(i1), -1)
        Y1 = out[m * n + n * len(i1) :].reshape(n, r, -1)
        Ls = _mv(L, s)
        sigma = _tmv(Y1, Ls)
        if self._sat:
            phi = -self.alpha_bound * np.clip(sigma * self._inv_eps, -1.0, 1.0)
        else:
            phi = -self.alpha_bound * np.sign(sigma)
        u = (
            _mv(Y1, self.alpha_nominal + phi)
            - Ls
            - _tmv(J, np.broadcast_to(lam_d, (m, q.shape[1])))
        )
        return u, de_f, J

    def update(self, ref, k, q, dq, lam, z, kern, c):
        """``(u, z')`` of all samples at instant ``k`` (arrays ``(entries, S)``)."""
        u, de_f, _ = self._law(ref, k, q, dq, lam, z, kern, c)
        return u, de_f


class BatchForceLoopController:
    """:class:`~sliding.force_loop.ForceLoopSlidingController` for many samples:
    ``u = u_smc + J^T (k_f xi)``, ``xi' = lambda - lambda_d``.

    Parameters
    ----------
    smc : BatchSlidingModeController
        The motion part (``Lambda2 = 0`` for the decoupled law).
    k_f : scalar, (m,) or (S, m)
        Integral gains of the force loop (1/s, positive).

    Raises
    ------
    ArgumentError
        ``smc`` not a :class:`BatchSlidingModeController`; ``k_f`` not positive.
    DimensionError, NonFiniteError
        ``k_f`` of the wrong shape or with NaN or Inf.

    References
    ----------
    N. H. McClamroch, D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426 (the ``J^T``
    channel of the contact force).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.batch_control import BatchSlidingModeController, BatchForceLoopController
    >>> robot = paper.robot()
    >>> smc = BatchSlidingModeController(robot, paper.reference(robot), 2, Lambda1=30.0,
    ...     Lambda2=0.0, alpha_bound=paper.ALPHA_BOUND)
    >>> BatchForceLoopController(smc, k_f=[[50.0], [80.0]]).n_states
    2
    """

    feedthrough = frozenset({"force"})

    def __init__(self, smc, *, k_f):
        if not isinstance(smc, BatchSlidingModeController):
            raise ArgumentError(
                f"smc must be a BatchSlidingModeController, got {type(smc).__name__}"
            )
        self.smc = smc
        self.robot, self.reference, self.samples = smc.robot, smc.reference, smc.samples
        m = self.robot.m
        self.k_f = _vector_param(k_f, m, self.samples, "k_f")
        if np.any(self.k_f <= 0):
            raise ArgumentError(f"k_f must be positive, got {k_f!r}")
        self.n_states = smc.n_states + m
        self.lam0_measured = None

    def initial_state(self, q0, dq0):
        return np.zeros((self.n_states, self.samples))

    def update(self, ref, k, q, dq, lam, z, kern, c):
        ns = self.smc.n_states
        u, dzs, J = self.smc._law(ref, k, q, dq, lam, z[:ns], kern, c)
        u = u + _tmv(J, self.k_f * z[ns:])
        return u, np.concatenate((dzs, lam - ref.lam[:, k, None]))


class BatchPDController:
    """:class:`~sliding.pd.PDController` with ``derivatives="filter"`` for many samples.

    ``u = u_ff - Kp x - Kd_q e_v - Kd_lambda lambda'_est [- Kd_v (q1''_est - q1_d'')]`` with
    the dirty-derivative estimates ``(y - w) / tau``, ``tau w' = y - w``, and the
    inverse-dynamics feedforward ``u_ff = Y(q_d, q_d', q_d', q_d'') alpha_hat - J(q_d)^T
    lambda_d`` (the regressor form of ``D q_d'' + h - J^T lambda_d``).

    Parameters
    ----------
    robot : ConstrainedRobot
    reference : Reference
    samples : int
    Kp, Kd : (n, 2k + m) or (S, n, 2k + m)
        The gains (:func:`sliding.design_pd`).
    filter_tau : scalar or (S,)
        Filter time constants (s, positive).
    alpha_hat : scalar, (r,) or (S, r)
        The feedforward's parameters.
    lam0 : scalar, (m,) or (S, m), optional
        Initial filter state and first force reading (default ``lambda_d(0)``).

    Raises
    ------
    ArgumentError
        A nonpositive ``filter_tau``.
    DimensionError, NonFiniteError
        Parameters of the wrong shape or with NaN or Inf.

    References
    ----------
    K. J. Astrom, T. Hagglund, *PID Controllers*, 2nd ed., ISA, 1995 (the filtered
    derivative).  A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, SIAM J. Matrix Anal.
    Appl. 13 (1992) 46-67 (the PD gains).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_pd
    >>> from sliding.batch_control import BatchPDController
    >>> robot = paper.robot()
    >>> pd = design_pd(robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> c = BatchPDController(robot, paper.reference(robot), 3, Kp=pd.Kp, Kd=pd.Kd,
    ...                       filter_tau=[0.02, 0.04, 0.08], alpha_hat=paper.ALPHA_TRUE)
    >>> c.n_states
    1
    """

    feedthrough = frozenset({"force"})
    feedforward = True

    def __init__(self, robot, reference, samples, *, Kp, Kd, filter_tau, alpha_hat, lam0=None):
        self.robot = require_robot(robot)
        self.reference = reference
        S = self.samples = int(samples)
        n, m, r = robot.n, robot.m, robot.r
        k = n - m
        self.Kp, (self._Kd_q, self._Kd_v, self._Kd_l) = _pd_gains(Kp, Kd, n, k, m, S)
        self._use_acc = bool(np.any(self._Kd_v))
        tau = np.asarray(filter_tau, dtype=float)
        tau = np.full((1, 1), float(tau)) if tau.ndim == 0 else tau.reshape(1, -1)
        if tau.shape[1] not in (1, S):
            raise DimensionError(f"filter_tau must be a scalar or {S} values, got {tau.shape}")
        if not np.all(np.isfinite(tau)) or np.any(tau <= 0):
            raise ArgumentError(f"filter_tau must be positive, got {filter_tau!r}")
        self._inv_tau = 1.0 / tau
        self.alpha_hat = _vector_param(alpha_hat, r, S, "alpha_hat")
        lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
        self.lam0_measured = (
            np.broadcast_to(lam_d0[:, None], (m, S)).copy()
            if lam0 is None
            else np.broadcast_to(_vector_param(lam0, m, S, "lam0"), (m, S)).copy()
        )
        self.n_states = m + (k if self._use_acc else 0)

    def initial_state(self, q0, dq0):
        z = [self.lam0_measured]
        if self._use_acc:
            z.append(np.broadcast_to(dq0[self.robot._i1], (len(self.robot._i1), self.samples)))
        return np.concatenate(z).copy()

    def update(self, ref, k, q, dq, lam, z, kern, c):
        i1, m = self.robot._i1, self.robot.m
        e_q = q[i1] - ref.q1[:, k, None]
        e_v = dq[i1] - ref.dq1[:, k, None]
        u_ff = ref.feedforward(k, self.alpha_hat)
        dlam = (lam - z[:m]) * self._inv_tau
        x = np.concatenate((e_q, e_v, lam - ref.lam[:, k, None]))
        u = u_ff - _mv(self.Kp, x) - _mv(self._Kd_q, e_v) - _mv(self._Kd_l, dlam)
        if not self._use_acc:
            return u, dlam
        ddq1 = (dq[i1] - z[m:]) * self._inv_tau
        u = u - _mv(self._Kd_v, ddq1 - ref.ddq1[:, k, None])
        return u, np.concatenate((dlam, ddq1))


def batch_controller(controllers):
    """One batched controller from per-sample controllers of the same law, or ``None``.

    Parameters
    ----------
    controllers : sequence
        :class:`~sliding.controller.SlidingModeController` (multiplier reading),
        :class:`~sliding.force_loop.ForceLoopSlidingController` around one, or
        :class:`~sliding.pd.PDController` with ``derivatives="filter"`` or ``"exact"``
        (without disturbance); all with the same
        robot and reference object and the same options (switching, Kd structure).

    Returns
    -------
    BatchSlidingModeController, BatchForceLoopController, BatchPDController,
    BatchPDExactController or None
        ``None`` when the law has no batched version (the caller simulates the samples one
        by one).

    Raises
    ------
    ArgumentError
        An empty sequence.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section III (the law that is stacked); :mod:`sliding.pd` (the PD realizations).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.batch_control import batch_controller
    >>> robot = paper.robot()
    >>> ref = paper.reference(robot)
    >>> ctrls = [paper.controller(robot, epsilon=e) for e in (0.05, 0.1)]
    >>> for c in ctrls:
    ...     c.reference = ref
    >>> type(batch_controller(ctrls)).__name__
    'BatchSlidingModeController'
    """
    from .controller import SlidingModeController
    from .force_loop import ForceLoopSlidingController
    from .pd import PDController

    ctrls = list(controllers)
    if not ctrls:
        raise ArgumentError("batch_controller needs at least one controller")
    first = ctrls[0]
    if any(type(c) is not type(first) for c in ctrls):
        return None
    if any(c.robot is not first.robot or c.reference is not first.reference for c in ctrls):
        return None
    S = len(ctrls)
    if type(first) is SlidingModeController:
        if first._joint or any(c.switching != first.switching for c in ctrls):
            return None
        return BatchSlidingModeController(
            first.robot, first.reference, S,
            Lambda1=np.array([c.Lambda1 for c in ctrls]),
            Lambda2=np.array([c.Lambda2 for c in ctrls]),
            alpha_bound=np.array([c.alpha_bound for c in ctrls]),
            epsilon=np.array([c.epsilon for c in ctrls]),
            alpha_nominal=np.array([c.alpha_nominal for c in ctrls]),
            switching=first.switching,
        )  # fmt: skip
    if type(first) is ForceLoopSlidingController:
        smc = batch_controller([c.smc for c in ctrls])
        if not isinstance(smc, BatchSlidingModeController):
            return None
        return BatchForceLoopController(smc, k_f=np.array([c.k_f for c in ctrls]))
    if type(first) is PDController and all(c.derivatives == "exact" for c in ctrls):
        if any(c._dist is not None or c._lam0 is not None for c in ctrls):
            return None
        if len({c.w for c in ctrls}) != 1:
            return None
        return BatchPDExactController(
            first.robot, first.reference, S,
            Kp=np.array([c.Kp for c in ctrls]), Kd=np.array([c.Kd for c in ctrls]),
            alpha_hat=np.array([c.alpha_hat for c in ctrls]),
            plant_alpha=np.array([c.plant_alpha for c in ctrls]), baumgarte=first.w,
        )  # fmt: skip
    if type(first) is PDController:
        if any(c.derivatives != "filter" for c in ctrls):
            return None
        if len({c._use_acc for c in ctrls}) != 1:
            return None
        lam0 = None if all(c._lam0 is None for c in ctrls) else None
        if any(c._lam0 is not None for c in ctrls):
            ref0 = np.asarray(first.reference(0.0).lam, dtype=float)
            lam0 = np.array([ref0 if c._lam0 is None else c._lam0 for c in ctrls])
        return BatchPDController(
            first.robot, first.reference, S,
            Kp=np.array([c.Kp for c in ctrls]), Kd=np.array([c.Kd for c in ctrls]),
            filter_tau=np.array([c.tau for c in ctrls]),
            alpha_hat=np.array([c.alpha_hat for c in ctrls]), lam0=lam0,
        )  # fmt: skip
    return None


class BatchPDExactController:
    """:class:`~sliding.pd.PDController` with ``derivatives="exact"`` for many samples: the
    continuous-time realization with ideal measurement of ``q''`` and ``lambda'``.

    At every evaluation the derivative loop is solved with the plant's own equations
    (what ideal sensors reveal): with ``D, h, J, gamma`` of the plant,
    ``[[D + Kd_v S1, Kd_lambda], [J, 0]] [q''; lambda'] = [r + J^T lambda_c - h; gamma]``
    and ``u = r - Kd_v q1'' - Kd_lambda lambda'``, ``r = u_ff - Kp x - Kd_q e_v + Kd_v
    q1_d''`` (module notes of :mod:`sliding.pd`); the state is ``lambda_c``
    (``z' = lambda'``, ``z(0) = lambda_d(0)``).  The engine integrates it with the plant
    (``continuous = True``); the loop is solved by block elimination on the samples
    (``A = D + Kd_v S1`` eliminated without pivoting, then the Schur complement
    ``J A^-1 Kd_lambda``).

    Parameters
    ----------
    robot : ConstrainedRobot
    reference : Reference
    samples : int
    Kp, Kd : (n, 2k + m) or (S, n, 2k + m)
    alpha_hat : scalar, (r,) or (S, r)
        The feedforward's parameters.
    plant_alpha : (r,) or (S, r)
        The plants' true parameters (checked against the simulation's ``alpha``).
    baumgarte : float
        The plant's Baumgarte frequency (checked against the simulation's).

    Raises
    ------
    DimensionError, NonFiniteError
        Parameters of the wrong shape or with NaN or Inf.

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67 (PD feedback of descriptor systems).

    Examples
    --------
    >>> from sliding import paper, design_pd
    >>> from sliding.batch_control import BatchPDExactController
    >>> robot = paper.robot()
    >>> pd = design_pd(robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> c = BatchPDExactController(robot, paper.reference(robot), 2, Kp=pd.Kp, Kd=pd.Kd,
    ...     alpha_hat=paper.ALPHA_TRUE, plant_alpha=[paper.ALPHA_TRUE] * 2)
    >>> c.continuous, c.n_states
    (True, 1)
    """

    feedthrough = frozenset()
    continuous = True
    feedforward = True

    def __init__(self, robot, reference, samples, *, Kp, Kd, alpha_hat, plant_alpha,
                 baumgarte=20.0):  # fmt: skip
        self.robot = require_robot(robot)
        self.reference = reference
        S = self.samples = int(samples)
        n, m, r = robot.n, robot.m, robot.r
        k = n - m
        self.Kp, (self._Kd_q, self._Kd_v, self._Kd_l) = _pd_gains(Kp, Kd, n, k, m, S)
        self.alpha_hat = _vector_param(alpha_hat, r, S, "alpha_hat")
        self.plant_alpha = _vector_param(plant_alpha, r, S, "plant_alpha")
        self.baumgarte = float(baumgarte)
        self.n_states = m
        self.lam0_measured = None

    def initial_state(self, q0, dq0):
        lam_d0 = np.asarray(self.reference(0.0).lam, dtype=float)
        return np.broadcast_to(lam_d0[:, None], (self.robot.m, self.samples)).copy()

    def update_continuous(self, ref, i, q, dq, z, kv):
        """``(u, z')`` at the reference point ``i`` from the plant's kernel values ``kv``
        (the KKT entries of :mod:`sliding.batch` at ``(q, q')``)."""
        robot = self.robot
        n, m = robot.n, robot.m
        i1 = robot._i1
        k = len(i1)
        Nk = n + m
        S = q.shape[1]
        e_q = q[i1] - ref.q1[:, i, None]
        e_v = dq[i1] - ref.dq1[:, i, None]
        u_ff = ref.feedforward(i, self.alpha_hat)
        lam_c = z[:m]
        x = np.concatenate((e_q, e_v, lam_c - ref.lam[:, i, None]))
        r = (
            u_ff
            - _mv(self.Kp, x)
            - _mv(self._Kd_q, e_v)
            + _mv(self._Kd_v, np.broadcast_to(ref.ddq1[:, i, None], (k, S)))
        )
        Kv = self._Kd_v if self._Kd_v.ndim == 3 else self._Kd_v[:, :, None]
        Kl = self._Kd_l if self._Kd_l.ndim == 3 else self._Kd_l[:, :, None]
        A = [[kv[a * Nk + b] for b in range(n)] for a in range(n)]
        for j in range(k):
            for a in range(n):
                A[a][i1[j]] = A[a][i1[j]] + Kv[a, j]
        J = [[kv[(n + a) * Nk + b] for b in range(n)] for a in range(m)]
        EA = _Elimination(A)
        # r + J^T lambda_c - h, with -h the kernel's b0
        r1 = [r[a] + sum_j(J[i][a] * lam_c[i] for i in range(m)) + kv[Nk * Nk + a]
              for a in range(n)]  # fmt: skip
        xr = EA.solve(r1)
        XK = [EA.solve([Kl[a, i] for a in range(n)]) for i in range(m)]  # A^-1 Kd_lambda
        C = _Elimination(
            [[sum_j(J[i][b] * XK[c][b] for b in range(n)) for c in range(m)] for i in range(m)]
        )
        gam = [kv[Nk * Nk + n + i] for i in range(m)]
        dl = C.solve([sum_j(J[i][b] * xr[b] for b in range(n)) - gam[i] for i in range(m)])
        dlam = np.array(dl)
        ddq = np.array([xr[b] - sum_j(XK[i][b] * dl[i] for i in range(m)) for b in range(n)])
        u = r - _mv(self._Kd_v, ddq[i1]) - _mv(self._Kd_l, dlam)
        return u, dlam
