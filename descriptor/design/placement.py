"""Proportional pole placement, :func:`place` (``u = -K x + v``)."""

import numpy as np

from .._coerce import as_descriptor
from .._placement._cores import p_core
from .._placement._poles import fmt_poles, pole_floor, validate_poles
from .._placement._stabilize import stabilizing_gain
from ..exceptions import ArgumentError, InfeasiblePlacementError
from ..tolerance import rank_tolerance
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

__all__ = ["place"]


def _pd_advice(inf, n, unc):
    """What :func:`place_pd` can do instead of :func:`place` (the decisions of place_pd)."""
    q = inf.rank_EB
    if not inf.pd_index_one:
        return (
            f"; derivative feedback (place_pd) cannot either (rank [E, B] = {q} < n = {n} "
            "and rank [E, B, A S_EB] < n: no impulse-free closed loop)"
        )
    # not impulse controllable implies rank [E, B] < n (rank [E, A S, B] >= rank [E, B])
    kept = f", the uncontrollable {fmt_poles(unc)} included" if unc.size else ""
    return (
        f"; derivative feedback can: rank [E, B] = {q} < n = {n}, so place_pd assigns {q} "
        f"finite pole{'s' * (q != 1)} with an impulse-free closed loop (request {q}{kept}; "
        f"{n - q} mode{'s' * (n - q != 1)} stay{'s' * (n - q == 1)} non-dynamic at infinity)"
    )


def place(
    sys,
    poles=None,
    *,
    sdeg=None,
    method="auto",
    eigenvectors="robust",
    maxiter=30,
    weight=1.0,
    balance=True,
    atol=None,
    rtol=None,
):
    """Proportional state feedback ``u = -K x + v`` assigning the finite poles.

    Assigns the ``rank E`` finite poles of an R-controllable, impulse controllable
    descriptor system and makes the closed loop ``E x' = (A - B K) x + B v`` impulse-free
    (index <= 1) at the same time; the other ``n - rank E`` modes stay infinite and
    non-dynamic.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The system (continuous or discrete time; the algebra is the same).
    poles : array_like of complex
        ``rank E`` requested poles, a self-conjugate set (within a relative ``sqrt(eps)``:
        see Notes).  With uncontrollable finite eigenvalues, either include them (matched
        within a relative ``1e-6``) or give only the ``rank E - n_u`` others.  With
        ``sdeg``: optional targets of the moved eigenvalues only (default their reflections
        across the boundary).
    sdeg : float, optional
        "Stabilize only" (Varga 1995; DSTOOLS ``gsfstab``): move just the finite
        eigenvalues with ``Re lambda > sdeg`` (``|lambda| > sdeg`` in discrete time) and the
        impulsive modes, leave the others where they are, with a gain that is zero on the
        deflating subspace of the kept eigenvalues and of minimum norm at each elementary
        step (not over all stabilizing gains).  ``method``, ``eigenvectors``, ``maxiter``
        and ``weight`` do not apply.
    method : {"auto", "knv", "schur"}, optional
        ``"knv"``: robust eigenvector assignment (Kautsky-Nichols-Van Dooren on the
        pencil); ``"schur"``: Varga's Schur method (any multiplicity); ``"auto"`` (default):
        ``"knv"``, or ``"schur"`` when a pole is repeated more often than the rank of
        ``B`` modulo ``ker E`` or the eigenvector matrix is numerically singular.
    eigenvectors : {"robust", "any"}, optional
        ``"robust"`` (default) runs the KNV sweeps; ``"any"`` keeps generic admissible
        eigenvectors (faster, worse conditioned).
    maxiter : int, optional
        Maximum number of KNV sweeps (default 30).
    weight : float, optional
        Weight of ``log ||K||`` against the log of the largest eigenvalue condition number
        in the choice of the algebraic gain (default 1; 0 ignores the gain size).
    balance : bool, optional
        Compute the gain in balanced units (default True): the data are scaled by the
        diagonal scalings of the equations and states, a time factor and one factor per
        input that bring the magnitudes of their entries closest to 1 (least squares on
        their logarithms, exactly equivariant under a change of units), and the gain is
        mapped back.  The robust eigenvectors and the gain norms are Euclidean, so without
        it the gain depends on the units of the states, equations and inputs (the arm of
        the study with its equations scaled by 1e6 got a PD design 3e-6 componentwise from
        singular, against 0.64 in SI units); with it the units enter only through the local
        optimum that the robust eigenvectors reach (mostly the same gain to rounding; see
        :doc:`/theory`).  On data already in good units the balanced design is another
        local optimum, about as good.  The verdicts (feasibility,
        uncontrollable modes) are always decided on the data in their own units, and the
        balanced units are used only when they reach the same verdicts (a tiny entry may
        be rounding noise that balancing would magnify).  Not used with ``sdeg`` or with
        an ``atol``.
    atol, rtol : float, optional
        Tolerances of all rank decisions (see :mod:`descriptor.tolerance`); the data of
        the problem are ``A``, ``E`` and ``B``.  The closed loop is verified with the same
        ``atol, rtol`` on its own data.

    Returns
    -------
    PlacementDesign
        The gain ``K``, the verified closed loop and its diagnostics (achieved poles, their
        condition numbers, backward errors, index, ``modes="finite_and_dynamic"``).

    Raises
    ------
    InfeasiblePlacementError
        ``reason="not_impulse_controllable"`` (proportional feedback cannot remove the
        impulsive modes; see :func:`place_pd`), ``"not_r_controllable"`` (an uncontrollable
        eigenvalue is missing from the request; attribute ``uncontrollable``),
        ``"wrong_number_of_poles"`` (the message gives the number expected),
        ``"not_self_conjugate"``, or ``"verification_failed"`` (the computed closed loop
        failed the rank-decision check; no gains are returned).
    ArgumentError
        Bad options, or ``method="knv"`` with a pole of too high multiplicity.
    DimensionError, NonFiniteError
        Malformed poles.

    Warns
    -----
    IllConditionedWarning
        If the mean of the achieved poles matched to a requested value differs from it by
        more than ``sqrt(eps) * max |p| + f`` (an ill-conditioned placement; the mean
        is used because the computed eigenvalues of a requested multiple pole spread like
        ``eps^(1/k)`` even for exact gains); ``f = 100 n eps ||A||_1 / ||E||_1`` is the
        eigenvalue resolution of the problem (it scales with the time unit).

    Notes
    -----
    *Feasibility.*  With ``E = U diag(Sigma, 0) V'`` and ``S`` = the last columns of ``V``
    (``ker E``), a gain with ``G = K S`` gives an index-one closed loop iff
    ``A22 - B2 G`` is nonsingular (``A22 = U2' A S``, ``B2 = U2' B``), possible iff
    ``[A22, B2]`` has full row rank, i.e. iff the system is impulse controllable
    (``rank [E, A S, B] = n``).  Eliminating the algebraic variables then leaves a standard
    system of order ``rank E`` whose poles ``K`` places (Fletcher, Kautsky and Nichols
    1986; Dai 1989).  Uncontrollable finite modes (finite eigenvalues of ``[sE - A, B]``)
    are separated first by an orthogonal transformation and kept; the separation, the
    ranks and the impulse test are those of :func:`descriptor.controllability_report`
    (one implementation in :mod:`descriptor.pencil.controllability`), so the two never disagree.

    *Robust assignment* (``method="knv"``).  A closed-loop eigenvector for ``lambda`` lies
    in ``S(lambda) = {v : (A - lambda E) v in Im B}``, independently of ``K``.  One vector
    per pole is chosen by the KNV sweeps (Kautsky, Nichols and Van Dooren 1985) so that
    ``X = [V, S]`` is well-conditioned (Kautsky, Nichols and Chu 1989 study robust
    assignment for singular systems; the construction below, with the kernel of ``E`` as
    fixed columns and a searched algebraic gain, is this module's); with
    ``W = B^+ (A V - E V L)`` the gain is ``K = [W, G] X^{-1}``.  The free ``G`` fixes the
    left eigenvectors, the rows of ``Y^{-1}`` with ``Y = [E V, A S - B G]``; it is chosen by
    an orthogonal completion of
    ``A22 - B2 G`` and a one-parameter search that trades the largest eigenvalue condition
    number, the distance to a higher index ``||A - BK|| ||(A22 - B2 G)^{-1}||`` and
    ``||K||`` (weight ``weight``).

    *Schur method.*  ``G`` is fixed first (the completion with the scale nearest to the
    open loop), the finite part of the index-one pencil is separated orthogonally, and its
    poles are assigned one block at a time in the generalized real Schur form (Varga 1981,
    1995): any multiplicity, no eigenvector freedom used.

    *Verification.*  The closed loop ``(A - BK, E)`` is checked by the orthogonal
    finite/infinite split of the pencil layer (rank decisions, never thresholds on QZ):
    it must be regular with ``rank E`` finite poles and index <= 1.

    *Conjugate pairs.*  A pole with ``|Im p| <= sqrt(eps) |p| + f`` is taken as real; two
    poles within ``sqrt(eps) max(|p|, |q|) + f`` of being conjugate are made exactly
    conjugate; anything else is not self-conjugate.  The same relative rule decides equal
    poles (multiplicities) and, with ``1e-6`` for ``sqrt(eps)``, which requested poles keep
    an uncontrollable eigenvalue; ``f = 100 n eps ||A||_1 / ||E||_1`` is the eigenvalue
    resolution of the problem, so no decision depends on the time unit.

    References
    ----------
    J. Kautsky, N. K. Nichols, P. Van Dooren, "Robust pole assignment in linear state
    feedback", Int. J. Control 41 (1985) 1129-1155.
    J. Kautsky, N. K. Nichols, E. K.-W. Chu, "Robust pole assignment in singular control
    systems", Linear Algebra Appl. 121 (1989) 9-37.
    L. R. Fletcher, J. Kautsky, N. K. Nichols, "Eigenstructure assignment in descriptor
    systems", IEEE Trans. Autom. Control 31 (1986) 1138-1141.
    A. Varga, "A Schur method for pole assignment", IEEE Trans. Autom. Control 26 (1981)
    517-519; "On stabilization methods of descriptor systems", Systems Control Lett. 24
    (1995) 133-138.
    D. J. Higham, N. J. Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20 (1998) 493-512.

    Examples
    --------
    The regularity trap of the theory notes: ``E = [[0, 1], [0, 0]]``, ``A = I``,
    ``B = [0; 1]`` has ``rank E = 1``, so proportional feedback assigns one pole:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0.0], [1.0]], np.eye(2), 0, [[0.0, 1.0], [0.0, 0.0]])
    >>> d = ds.place(sys, [-2.0])
    >>> d.poles.real.round(10).tolist(), d.index, d.modes
    ([-2.0], 1, 'finite_and_dynamic')
    >>> try:
    ...     ds.place(sys, [-1.0, -2.0])
    ... except ds.InfeasiblePlacementError as exc:
    ...     print(exc.reason)
    wrong_number_of_poles
    """
    sys = as_descriptor(sys, "place")
    if sdeg is not None:
        return _stabilize(sys, poles, sdeg, atol, rtol)
    if poles is None:
        raise ArgumentError("place needs the poles to assign (or sdeg= to stabilize only)")
    weight = check_options(method, eigenvectors, maxiter, weight)
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    floor = pole_floor(A, E)
    p = validate_poles(poles, floor)
    n, m = B.shape
    verdicts = feasibility(A, E, B, atol, rtol, "place")
    tol, ctrl, inf, sc = verdicts
    unc = ctrl.uncontrollable / sc.time
    if not inf.impulse_controllable:
        raise InfeasiblePlacementError(
            "the system is not impulse controllable (rank [E, A S, B] < n, S a basis of "
            "ker E): no proportional feedback makes the closed loop impulse-free, so the "
            f"{inf.rank_E} finite and dynamic modes cannot all be assigned"
            + _pd_advice(inf, n, unc),
            reason="not_impulse_controllable",
            uncontrollable=unc,
        )
    to_place, auto_kept = poles_to_place(p, inf.rank_E, unc, "proportional feedback", floor)
    # the gains in the balanced units (same verdicts), the verification in the data's own
    dtol, dctrl, _, dsc = design_units(
        A, E, B, atol, rtol, verdicts, balance, to_place, ("rank_E", "impulse_controllable")
    )
    K1, used = p_core(
        dctrl.A, dctrl.E, dctrl.B, dsc.time * to_place, dtol, method, eigenvectors, maxiter, weight
    )
    K = dsc.gains(K1 @ dctrl.Z1.T, 0.0)[0]
    problem = DesignProblem(
        sys=sys,
        feedback="proportional",
        requested=p,
        uncontrollable=unc,
        auto_kept=auto_kept,
        n_finite=inf.rank_E,
        max_index=1 if inf.rank_E < n else 0,
        modes=mode_name(inf.rank_E, n, inf.rank_E),
        tol=tol,
        atol=atol,
        rtol=rtol,
        scaling=dsc,
    )
    return finish(problem, K, np.zeros((m, n)), used)


def _stabilize(sys, poles, sdeg, atol, rtol):
    """``place(sys, sdeg=...)``: the stabilize-only gain of
    :func:`descriptor._placement._stabilize.stabilizing_gain`, verified by :func:`finish`.

    Computed in the units of :class:`~descriptor.design._problem.Scaling` (the time unit of
    the rule of the pencil layer, the input matrix scaled by a power of two to the norm of
    the pencil; both exact), so that the rank decisions and the verdicts do not depend on
    the units of time and of the input; ``sdeg`` and the target poles are rates (or, in
    discrete time, radii of the scaled pencil) and are scaled with the time unit.
    """
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    sc = Scaling.of(A, E, B, atol)
    As, Es, Bs = sc.data(A, E, B)
    t = sc.time
    tol = rank_tolerance(As, Es, Bs, atol=atol, rtol=rtol)
    targets = None if poles is None else validate_poles(poles, pole_floor(A, E))
    discrete = sys.isdtime(strict=True)
    st = stabilizing_gain(As, Es, Bs, sdeg, tol, discrete=discrete, poles=targets, time=t)
    K, _ = sc.gains(st.K, np.zeros_like(st.K))
    r = st.kept.size + st.moved.size
    problem = DesignProblem(
        sys=sys,
        feedback="proportional",
        requested=np.concatenate([st.kept, st.targets]),
        uncontrollable=np.zeros(0, dtype=complex),
        auto_kept=False,
        n_finite=r,
        max_index=1 if r < n else 0,
        modes=mode_name(r, n, r),
        tol=tol,
        atol=atol,
        rtol=rtol,
        scaling=sc,
    )
    return finish(problem, K, np.zeros((m, n)), "stabilize")
