"""Proportional-plus-derivative pole placement, :func:`place_pd`
(``u = -Kp x - Kd x' + v``), and the design object of given gains,
:func:`pd_design_from_gains`."""

import numpy as np

from .._coerce import as_descriptor
from .._placement._completion import derivative_gain_index_one, derivative_gain_structural
from .._placement._cores import p_core, pd_core
from .._placement._poles import pole_floor, validate_poles
from .._placement._stabilize import stabilizing_gain
from .._validation import as_matrix, nonnegative_number
from ..exceptions import ArgumentError, InfeasiblePlacementError
from ..tolerance import numerical_rank, rank_tolerance
from ._problem import (
    DesignProblem,
    Scaling,
    check_options,
    design_units,
    feasibility,
    finish,
    mode_name,
    poles_to_place,
)

__all__ = ["place_pd", "pd_design_from_gains"]


def place_pd(
    sys,
    poles=None,
    *,
    sdeg=None,
    method="auto",
    kd="search",
    eigenvectors="robust",
    maxiter=30,
    weight=1.0,
    singularity_weight=1.0,
    balance=True,
    atol=None,
    rtol=None,
):
    """Proportional-plus-derivative feedback ``u = -Kp x - Kd x' + v`` assigning the poles.

    For a C-controllable system all ``n`` closed-loop poles are finite, at the requested
    locations, with ``E + B Kd`` nonsingular (so the closed loop is regular by
    construction).  When ``rank [E, B] = q < n``, the most PD feedback allows: an
    impulse-free closed loop with ``q`` assigned finite poles, possible iff
    ``rank [E, B, A S_EB] = n`` with ``S_EB`` a basis of ``{x : E x in Im B}``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The system (continuous or discrete time).
    poles : array_like of complex
        ``n`` (or ``q = rank [E, B]`` when ``q < n``) requested poles, a self-conjugate
        set; uncontrollable finite eigenvalues as in :func:`place`.  With ``sdeg``:
        optional targets of the moved eigenvalues only.
    sdeg : float, optional
        "Stabilize only", as ``place(sys, sdeg=...)``: when the system is impulse
        controllable, ``Kd = 0`` and ``Kp`` is the stabilize-only gain of :func:`place`
        (the open loop's eigenvalues with ``Re lambda <= sdeg``, ``|lambda| <= sdeg`` in
        discrete time, stay where they are); otherwise ``Kd`` is the derivative gain of
        the design (``E + B Kd`` nonsingular when ``rank [E, B] = n``, rank ``q`` with an
        impulse-free ``(E + B Kd, A, B)`` when ``q < n``) and ``Kp`` moves the eigenvalues
        of ``(E + B Kd, A)`` beyond ``sdeg`` (those that ``Kd`` brought from infinity
        included).  ``method``, ``kd``, ``eigenvectors``, ``maxiter``, ``weight`` and
        ``singularity_weight`` do not apply.
    method : {"auto", "knv", "schur"}, optional
        As in :func:`place` (``"auto"`` falls back to the Schur method for poles repeated
        more often than ``rank B``).
    kd : {"search", "min_norm"} or array_like, optional
        Choice of the derivative gain.  ``"search"`` (default): the free scale of
        ``(E + B Kd) V`` is searched for robustness to relative perturbations of the data
        and for small gains, on ``log max kappa_i + singularity_weight log rho +
        weight log(||Kp|| tau + ||Kd||)`` with ``tau = ||E||_2 / ||A||_2`` the problem's
        own time scale (see Notes); ``"min_norm"``: on the gain term alone
        (this tends to cancel ``E`` and is fragile; see Notes).  An ``m x n`` array: that
        ``Kd`` is used, and ``Kp`` assigns the ``rank(E + B Kd)`` finite poles of
        ``(E + B Kd, A, B)`` by :func:`place`'s algorithm.  The Schur method uses the
        structural choice described in the Notes whatever the value.
    eigenvectors, maxiter, weight, balance, atol, rtol
        As in :func:`place` (``balance``: the gains computed in balanced units, so that
        the units of the states, equations, time and inputs enter only through the local
        optimum of the search; not used with ``sdeg``).
    singularity_weight : float, optional
        Weight (default 1, ``>= 0``) of ``log rho``, the reciprocal componentwise distance of
        ``E + B Kd`` to singularity, in ``kd="search"``.  0 drops the term; then, with the
        default ``weight``, the search is free to trade robustness for a smaller gain.

    Returns
    -------
    PDDesign
        ``Kp``, ``Kd``, the verified closed loop and its diagnostics, with
        ``modes="all_n"`` (all ``n`` finite), ``"rank_EB"`` or ``"finite_and_dynamic"``.

    Raises
    ------
    InfeasiblePlacementError
        ``reason="rank_EB_deficient"`` (``n`` poles requested but ``rank [E, B] < n``;
        the message says how many can be assigned), ``"not_impulse_controllable"``
        (``rank [E, B] < n`` and ``rank [E, B, A S_EB] < n``: no PD feedback gives an
        impulse-free closed loop with ``rank [E, B]`` poles), ``"not_r_controllable"``,
        ``"wrong_number_of_poles"``, ``"not_self_conjugate"``, ``"verification_failed"``.
    ArgumentError, DimensionError, NonFiniteError
        Bad options or a malformed ``kd``.

    Warns
    -----
    IllConditionedWarning
        As in :func:`place`.

    Notes
    -----
    *Invariants.*  ``[s(E + BKd) - (A - BKp), B] = [sE - A, B] [[I, 0], [sKd + Kp, I]]``
    and ``[E + BKd, B] = [E, B] [[I, 0], [Kd, I]]``: uncontrollable finite modes never
    move and ``rank(E + BKd) <= rank [E, B]`` bounds the number of finite poles.

    *The regularity trap.*  Gains that satisfy the eigenvector equations
    ``(A - BKp) V = (E + BKd) V L`` with a singular ``E + BKd`` give a singular pencil
    (``E = [[0, 1], [0, 0]]``, ``A = I``, ``B = [0; 1]``, ``Kd = 0``).  Here ``Kd`` is fixed
    by the infinite structure before ``Kp``, and every returned closed loop is verified by
    the pencil layer's rank decisions (regularity, number of finite poles, index).

    *C-controllable, robust* (``method="knv"``).  The admissible eigenvectors
    ``{v : (A - lambda E) v in Im B}`` do not depend on ``Kd``; the KNV sweeps choose a
    well-conditioned ``V``, ``W = B^+ (A V - E V L)``, and for any ``Z``

    .. math::

        K_d = Z V^{-1},\\quad K_p = (W - Z L) V^{-1},\\quad (E + BK_d) V = E V + B Z =: Y.

    The rows of ``Y^{-1}`` are the left eigenvectors (``y^H (E + BKd) v = 1``).
    The rows of ``Y`` in the complement of ``Im B`` are fixed (``U2' E V``, full row rank
    iff ``rank [E, B] = n``); the others are set orthogonal to them, ``sigma Omega N'``
    (``N`` the null space of the fixed rows, ``Omega`` the rotation nearest to the open
    loop), which makes ``Y`` as well-conditioned as its fixed rows allow, and ``sigma``
    (with or without the open-loop component along the fixed rows) is searched on

    .. math::

        \\log \\max_i \\kappa_i + w_s \\log \\rho + w \\log(\\tau \\|K_p\\| + \\|K_d\\|)

    (``w_s = singularity_weight``, ``w = weight``, ``tau = ||E||_2 / ||A||_2`` on the
    controllable part, or ``1 / max |p|`` when ``A = 0``).  ``Kd`` has the units of ``Kp``
    times seconds: weighting ``Kp`` by the problem's own time scale makes every term
    invariant under a change of the time unit (``A -> a A``, ``poles -> a poles`` give
    ``a Kp`` and the same ``Kd``) and of the input unit, so the chosen design does not
    depend on the units.  The robustness terms measure the
    sensitivity of the closed loop to *componentwise relative perturbations of the plant
    data* (``|dA| <= eta |A|``, ``|dE| <= eta |E|``, ``|dB| <= eta |B|``, gains fixed;
    parameter errors of a physical model), which perturb ``A_K`` and ``E_K`` by at most
    ``eta W_A`` and ``eta W_E``, ``W_A = |A| + |B||Kp|``, ``W_E = |E| + |B||Kd|``:
    ``kappa_i = |y_i|' (W_A + |lambda_i| W_E) |v_i| / |y_i^H E_K v_i|`` is the first-order
    sensitivity of pole ``i``, and ``1 / rho``, ``rho = rho(|E_K^{-1}| W_E)`` (spectral
    radius), bounds from below the relative perturbation that makes ``E + BKd``
    singular (Demmel 1992; within a factor ``(3 + 2 sqrt 2) n``, Rump 1999), i.e. sends a
    closed-loop pole through infinity into the other half plane.  Kautsky, Nichols and
    Chu (1989) ask of a robust singular design both insensitive poles and a
    well-conditioned ``E + BKd`` (a closed loop far from losing finite poles), as do
    Bunse-Gerstner, Mehrmann and Nichols (1992) of their regularizing derivative
    feedbacks; the two terms are a componentwise, units-invariant form of those two
    requirements (the measures and their weighting are this module's choice).

    *Why componentwise.*  A ``Kd`` that nearly cancels ``E`` (``E + BKd`` small in the
    directions of the motion: acceleration feedback cancelling inertia) needs only a small
    ``Kp`` for fast poles, so a gain term favours it; condition numbers relative to the
    closed-loop matrices (``||A_K|| + |lambda| ||E_K||``) do not see the cancellation,
    since they scale with the small ``E_K``, and neither do normwise measures of
    ``E + BKd``, which depend on the units of the states.  Such a design is fragile: a
    small relative error of the parameters sends the pole that ``E_K``'s near singularity
    puts far out through infinity.  ``W_E`` keeps ``|E|`` however small ``E + BKd`` is, so
    both terms grow like ``1 / sigma`` as ``sigma -> 0`` while the gain falls like
    ``sigma``; with both terms the search leaves the cancelling region (each term alone,
    with ``weight = 1``, balances the gain term to first order), at the price of larger
    gains (the measured effect on random systems and on the robot arm of the study is in
    :doc:`/design_notes`).

    *C-controllable, Schur method.*  ``Kd`` is the same completion with ``V = I`` (rows of
    ``E + BKd`` orthogonal to the fixed rows ``U2' E``, scale nearest to the open loop
    clipped to their singular values, so ``cond(E + BKd) = cond(U2' E)``), then Varga's
    generalized Schur method assigns all ``n`` poles of ``(A, E + BKd, B)``.

    *rank [E, B] = q < n.*  Any ``ker(E + BKd)`` lies in ``S_EB``.  For an
    ``(n - q)``-dimensional ``N`` in ``S_EB``, ``Kd = -B^+ E`` on ``N`` plus a completion on
    its complement gives ``rank(E + BKd) = q`` and ``ker(E + BKd) = N``; then
    ``(E + BKd, A, B)`` is impulse controllable iff ``A N + Im [E, B] = R^n``, which some
    ``N`` achieves iff ``rank [E, B, A S_EB] = n`` (this derivation; compare
    Bunse-Gerstner, Mehrmann and Nichols 1992, where the regularizing derivative feedback
    is built from the same null spaces).  ``N`` is chosen from the dominant right singular
    vectors of ``P' A S_EB`` (``P`` a basis of ``Im [E, B]^perp``), and :func:`place`'s
    algorithm assigns the ``q`` finite poles.

    *Output.*  ``y = (C - D Kp) x - D Kd x' + D v``: when ``D Kd = 0`` the closed loop is
    ``(E + BKd, A - BKp, B, C - DKp, D)``; otherwise it is realized exactly with the states
    ``(x, z)``, ``z = x'``: ``E_a = diag(I, 0)``, ``A_a = [[0, I], [A - BKp, -(E + BKd)]]``,
    ``B_a = [0; B]``, ``C_a = [C - DKp, -DKd]``, ``D_a = D``.

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems
    by derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67.
    J. Kautsky, N. K. Nichols, P. Van Dooren, Int. J. Control 41 (1985) 1129-1155.
    J. Kautsky, N. K. Nichols, E. K.-W. Chu, Linear Algebra Appl. 121 (1989) 9-37.
    A. Varga, IEEE Trans. Autom. Control 26 (1981) 517-519; Systems Control Lett. 24
    (1995) 133-138.

    Examples
    --------
    The regularity trap closed by derivative feedback: both poles finite and assigned.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0.0], [1.0]], np.eye(2), 0, [[0.0, 1.0], [0.0, 0.0]])
    >>> d = ds.place_pd(sys, [-1.0, -2.0])
    >>> sorted(d.poles.real.round(8).tolist()), d.modes, d.rank_E_cl
    ([-2.0, -1.0], 'all_n', 2)
    """
    sys = as_descriptor(sys, "place_pd")
    if sdeg is not None:
        return _stabilize_pd(sys, poles, sdeg, atol, rtol)
    if poles is None:
        raise ArgumentError("place_pd needs the poles to assign (or sdeg= to stabilize only)")
    weight = check_options(method, eigenvectors, maxiter, weight)
    singularity_weight = nonnegative_number(singularity_weight, "singularity_weight")
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    floor = pole_floor(A, E)
    p = validate_poles(poles, floor)
    n, m = B.shape
    if kd is None or isinstance(kd, (bool, np.bool_)):
        raise ArgumentError(f"kd must be 'search', 'min_norm' or an m x n array, got {kd!r}")
    if not isinstance(kd, str):
        Kd_user = as_matrix(kd, "kd", shape=(m, n))
        E_K = E + B @ Kd_user
        verdicts = feasibility(A, E_K, B, atol, rtol)
        tol, ctrl, inf, sc = verdicts
        unc = ctrl.uncontrollable / sc.time
        if not inf.impulse_controllable:
            raise InfeasiblePlacementError(
                "with the given kd, (E + B kd, A, B) is not impulse controllable: no "
                "proportional gain makes the closed loop impulse-free",
                reason="not_impulse_controllable",
                uncontrollable=unc,
            )
        to_place, auto_kept = poles_to_place(p, inf.rank_E, unc, "PD feedback with this kd", floor)
        dtol, dctrl, _, dsc = design_units(
            A, E_K, B, atol, rtol, verdicts, balance, to_place, ("rank_EB",)
        )
        K1, used = p_core(
            dctrl.A, dctrl.E, dctrl.B, dsc.time * to_place, dtol, method, eigenvectors, maxiter,
            weight,
        )  # fmt: skip
        Kp = dsc.gains(K1 @ dctrl.Z1.T, 0.0)[0]
        mode = mode_name(inf.rank_E, n, numerical_rank(E, tol))
        problem = DesignProblem(
            sys=sys,
            feedback="pd",
            requested=p,
            uncontrollable=unc,
            auto_kept=auto_kept,
            n_finite=inf.rank_E,
            max_index=1 if inf.rank_E < n else 0,
            modes=mode,
            tol=tol,
            atol=atol,
            rtol=rtol,
            scaling=dsc,
        )
        return finish(problem, Kp, Kd_user, used)
    if kd not in ("search", "min_norm"):
        raise ArgumentError(f"kd must be 'search', 'min_norm' or an m x n array, got {kd!r}")
    verdicts = feasibility(A, E, B, atol, rtol, "place_pd")
    tol, ctrl, inf, sc = verdicts
    unc = ctrl.uncontrollable / sc.time
    q = inf.rank_EB
    if q < n and p.size == n:
        raise InfeasiblePlacementError(
            f"rank [E, B] = {q} < n = {n}: PD feedback leaves {n - q} modes infinite, so at "
            f"most {q} finite poles can be assigned"
            + (
                f"; request {q} poles for an impulse-free closed loop"
                if inf.pd_index_one
                else " and, since rank [E, B, A S_EB] < n, not even that impulse-free"
            ),
            reason="rank_EB_deficient",
            uncontrollable=unc,
        )
    if q < n and not inf.pd_index_one:
        raise InfeasiblePlacementError(
            f"rank [E, B] = {q} < n and rank [E, B, A S_EB] < n (S_EB a basis of "
            "{x : E x in Im B}): no PD feedback makes the closed loop impulse-free with "
            f"{q} finite poles",
            reason="not_impulse_controllable",
            uncontrollable=unc,
        )
    to_place, auto_kept = poles_to_place(p, q, unc, "PD feedback", floor)
    # the gains in the balanced units (same verdicts), the verification in the data's own
    dtol, dctrl, _, dsc = design_units(
        A, E, B, atol, rtol, verdicts, balance, to_place, ("rank_EB",)
    )
    to_place = dsc.time * to_place
    if q == n:
        Kp1, Kd1, used = pd_core(
            dctrl.A,
            dctrl.E,
            dctrl.B,
            to_place,
            dtol,
            method,
            kd,
            eigenvectors,
            maxiter,
            weight,
            singularity_weight,
        )
    else:
        out = derivative_gain_index_one(dctrl.A, dctrl.E, dctrl.B, dtol)
        if out is None:
            raise InfeasiblePlacementError(
                "internal rank decisions are inconsistent on the controllable part "
                "(rank [E, B, A S_EB] < n there)",
                reason="verification_failed",
            )
        Kd1 = out[0]
        Kp1, used = p_core(
            dctrl.A,
            dctrl.E + dctrl.B @ Kd1,
            dctrl.B,
            to_place,
            dtol,
            method,
            eigenvectors,
            maxiter,
            weight,
        )
    Kp, Kd = dsc.gains(Kp1 @ dctrl.Z1.T, Kd1 @ dctrl.Z1.T)
    mode = mode_name(q, n, inf.rank_E)
    problem = DesignProblem(
        sys=sys,
        feedback="pd",
        requested=p,
        uncontrollable=unc,
        auto_kept=auto_kept,
        n_finite=q,
        max_index=0 if q == n else 1,
        modes=mode,
        tol=tol,
        atol=atol,
        rtol=rtol,
        scaling=dsc,
    )
    return finish(problem, Kp, Kd, used)


def _stabilize_pd(sys, poles, sdeg, atol, rtol):
    """``place_pd(sys, sdeg=...)``: a derivative gain only where proportional feedback
    cannot make the closed loop impulse-free, then the stabilize-only gain of
    :func:`descriptor._placement._stabilize.stabilizing_gain` on ``(E + B Kd, A, B)``,
    verified by :func:`finish`.  The rank decisions are made on the data in the units of
    :class:`Scaling` (powers of two: exact), so they do not depend on the units."""
    if isinstance(sdeg, (bool, np.bool_)) or not isinstance(sdeg, (int, float, np.number)):
        raise ArgumentError(f"sdeg must be a real number, got {sdeg!r}")
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    tol, ctrl, inf, sc = feasibility(A, E, B, atol, rtol, "place_pd")
    if inf.impulse_controllable:
        Kd1 = np.zeros((m, ctrl.A.shape[0]))
    elif inf.rank_EB == n:
        Kd1 = derivative_gain_structural(ctrl.A, ctrl.E, ctrl.B, tol)
    elif inf.pd_index_one:
        out = derivative_gain_index_one(ctrl.A, ctrl.E, ctrl.B, tol)
        Kd1 = None if out is None else out[0]
    else:
        raise InfeasiblePlacementError(
            f"rank [E, B] = {inf.rank_EB} < n and rank [E, B, A S_EB] < n: no PD feedback "
            "makes the closed loop impulse-free",
            reason="not_impulse_controllable",
            uncontrollable=ctrl.uncontrollable / sc.time,
        )
    if Kd1 is None:
        raise InfeasiblePlacementError(
            "internal rank decisions are inconsistent on the controllable part",
            reason="verification_failed",
        )
    Kd = sc.gains(0.0, Kd1 @ ctrl.Z1.T)[1]
    As, E_K, Bs = sc.data(A, E + B @ Kd, B)
    targets = None if poles is None else validate_poles(poles, pole_floor(A, E))
    # sdeg and the targets scale with the time unit of the data (in discrete time too: a
    # radius of the eigenvalues of (E_K, time A) is time times that of (E_K, A))
    discrete = sys.isdtime(strict=True)
    st = stabilizing_gain(As, E_K, Bs, sdeg, tol, discrete=discrete, poles=targets, time=sc.time)
    Kp = sc.gains(st.K, 0.0)[0]
    r = st.kept.size + st.moved.size
    problem = DesignProblem(
        sys=sys,
        feedback="pd",
        requested=np.concatenate([st.kept, st.targets]),
        uncontrollable=np.zeros(0, dtype=complex),
        auto_kept=False,
        n_finite=r,
        max_index=1 if r < n else 0,
        modes=mode_name(r, n, numerical_rank(E, tol)),
        tol=tol,
        atol=atol,
        rtol=rtol,
        scaling=sc,
    )
    return finish(problem, Kp, Kd, "stabilize")


def pd_design_from_gains(sys, Kp, Kd, poles, *, atol=None, rtol=None):
    """The :class:`PDDesign` of given gains: closed loop, achieved poles and diagnostics.

    For gains computed elsewhere (a structured design, a hand calculation, another
    toolbox), the same verification and diagnostics as :func:`place_pd`: the closed loop
    ``(E + B Kd) x' = (A - B Kp) x + B v`` as a :class:`DescriptorStateSpace`, its finite
    poles matched to ``poles``, eigenvalue condition numbers, eigen-residual, rank,
    condition number and componentwise distance to singularity of ``E + B Kd``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The open-loop system.
    Kp, Kd : (m, n) array_like
        Proportional and derivative gains (``u = -Kp x - Kd x' + v``).
    poles : array_like of complex
        The poles the gains are meant to assign (a self-conjugate set); the achieved finite
        poles are matched to them and ``pole_error`` is the largest distance.
    atol, rtol : float, optional
        Tolerances of the rank decisions on the closed loop (see :mod:`descriptor.tolerance`).

    Returns
    -------
    PDDesign
        With ``method="given"``.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        Gains of the wrong shape or with bad entries.
    ArgumentError
        ``sys`` is not a system, or ``poles`` is not a self-conjugate set.
    InfeasiblePlacementError
        ``reason="verification_failed"``: the closed loop does not have ``len(poles)``
        finite poles, or has index above 1 when some poles are infinite.

    Notes
    -----
    The closed loop is analysed by the pencil layer's rank decisions, never by
    thresholding QZ eigenvalues; the diagnostics are those of :class:`PDDesign`.

    References
    ----------
    N. J. Higham and D. J. Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20 (1998) 493-512 (the condition
    numbers).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])  # G(s) = s
    >>> d = ds.place_pd(sys, [-1, -2])
    >>> again = ds.pd_design_from_gains(sys, d.Kp, d.Kd, [-1, -2])
    >>> again.method, bool(again.pole_error < 1e-12), again.modes
    ('given', True, 'all_n')
    """
    sys = as_descriptor(sys, "pd_design_from_gains")
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    p = validate_poles(poles, pole_floor(A, E))
    n, m = B.shape
    Kp = as_matrix(Kp, "Kp", shape=(m, n))
    Kd = as_matrix(Kd, "Kd", shape=(m, n))
    # the design problem's threshold, in the units of Scaling (independent of B's unit)
    sc = Scaling.of(A, E, B, atol)
    tol = rank_tolerance(*sc.data(A, E, B), atol=atol, rtol=rtol)
    rank_E = numerical_rank(E, tol)
    problem = DesignProblem(
        sys=sys,
        feedback="pd",
        requested=p,
        uncontrollable=np.zeros(0, dtype=complex),
        auto_kept=False,
        n_finite=p.size,
        max_index=0 if p.size == n else 1,
        modes=mode_name(p.size, n, rank_E),
        tol=tol,
        atol=atol,
        rtol=rtol,
        scaling=sc,
    )
    return finish(problem, Kp, Kd, "given")
