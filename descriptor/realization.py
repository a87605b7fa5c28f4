"""Minimal and irreducible realizations of descriptor systems.

:func:`minimal_realization` removes from ``E x' = A x + B u, y = C x + D u`` the finite and
infinite uncontrollable and unobservable eigenvalues and the non-dynamic modes, keeping the
transfer matrix ``G(s) = C (sE - A)^{-1} B + D`` exactly (polynomial part included);
:func:`irreducible_realization` stops before the non-dynamic modes.  The method
``DescriptorStateSpace.minreal`` calls the first, so ``control.minimal_realization(dsys)``
works on a descriptor system.

Every rank decision is visible: with ``report=True`` a :class:`MinimalRealizationReport`
lists the states each stage removed and every decision (threshold, smallest singular value
kept, largest dropped); a decision that a threshold within the margins of
:class:`~descriptor.pencil.realization.RankDecision` would flip raises an
:class:`~descriptor.exceptions.IllConditionedWarning` naming the stage and the states
concerned.  Every stage is verified before the result is returned: the transfer matrix of
the reduced system is compared with that of the input at fixed points, against a
first-order bound of the effect of the dropped singular values.
"""

import warnings
from dataclasses import dataclass

import numpy as np

from ._coerce import as_descriptor
from .exceptions import ArgumentError, IllConditionedWarning, IllPosedError
from .pencil.realization import (
    irreducible_reduction,
    remove_nondynamic_modes,
    state_space_reduction,
    transfer_values,
)
from .pencil.regularity import check_regular
from .system import DescriptorStateSpace
from .tolerance import EPS, rank_tolerance

__all__ = [
    "MinimalRealizationReport",
    "minimal_realization",
    "irreducible_realization",
]

#: Safety factor of the residual check over its first-order bound.
CHECK_FACTOR = 100.0

#: Check points (in the scaled problem, where ``||A||_1 ~ ||E||_1``): fixed, in the upper
#: half plane, moduli 0.83 and 1.7, away from the real and imaginary axes.
CHECK_POINTS = np.array([0.83 * np.exp(0.31j * np.pi), 1.7 * np.exp(0.58j * np.pi)])

#: Check points for ``E = g I`` (state space): real, so the LU factorizations are real (a
#: quarter of the flops of a complex one), on the positive real axis (away from the poles
#: of a stable system) and well inside the disc ``|s| <= 1`` that holds the eigenvalues
#: of the scaled problem (``||se E||_1 = ||A||_1``): far out, the resolvent of a staircase
#: form decays along the staircase and the check stops seeing its deep states (a change
#: of ``1e-4 ||A||_1`` in one entry of the result of a random 20-state system went
#: unnoticed in 8 of 20 cases at the moduli 0.83 and 1.7 of :data:`CHECK_POINTS`, in
#: none at these points).
STATE_SPACE_CHECK_POINTS = np.array([0.3, 0.83], dtype=complex)


@dataclass(frozen=True, repr=False)
class MinimalRealizationReport:
    """What a minimal (or irreducible) realization removed, and on which evidence.

    Attributes
    ----------
    order_in, order : int
        Orders of the given and of the returned realization.
    removed : tuple of (str, int)
        States removed by each stage, in order: finite and infinite controllability,
        finite and infinite observability, non-dynamic modes.  A stage removes the whole
        block its staircase does not reach, which can hold eigenvalues of the other kind
        (the finite controllability stage removes the infinite eigenvalues of an
        unreachable block with the finite ones): see ``modes`` for the kinds.
    modes : tuple of (str, int)
        Removed modes by kind: ``"uncontrollable finite"``, ``"uncontrollable infinite"``,
        ``"unobservable finite"``, ``"unobservable infinite"`` (eigenvalues counted with
        their multiplicity, from the pencil structure of each removed block) and
        ``"non-dynamic"`` (the residualized simple infinite eigenvalues; only for
        :func:`minimal_realization`).  A mode both uncontrollable and unobservable counts
        as uncontrollable.
    decisions : tuple of RankDecision
        Every rank decision (see :class:`descriptor.pencil.realization.RankDecision`).
    threshold : float
        The rank threshold, ``max(atol, rtol * max ||M||_1)`` over the scaled data.
    scaling : tuple
        ``(se, sb, sc)``: the decisions are taken on ``(A, se E, B diag(sb), diag(sc)
        C)``, with ``||se E||_1``, every column of ``B diag(sb)`` and every row of
        ``diag(sc) C`` of 1-norm ``||A||_1`` (``sb`` one factor per input, ``sc`` one per
        output, 1 for a zero column or row): the decisions do not depend on the time
        unit, on the unit of each input and output, nor on a common unit of the states
        or of the equations.
    mismatch : float
        Largest ``||G_r(s_k) - G(s_k)||_F / bound_k`` over the check points (at most
        ``CHECK_FACTOR`` in a returned result).
    nondynamic_condition : float
        Growth factor ``||A||_2 / sigma_min`` of the residualization (1 if none).
    """

    order_in: int
    order: int
    removed: tuple
    modes: tuple
    decisions: tuple
    threshold: float
    scaling: tuple
    mismatch: float
    nondynamic_condition: float

    @property
    def fragile(self):
        """The decisions that a threshold within the margins would flip."""
        return tuple(d for d in self.decisions if d.fragile)

    @property
    def smallest_gap(self):
        """Smallest ``smallest_kept / largest_dropped`` over all decisions."""
        return min((d.gap for d in self.decisions), default=float("inf"))

    def __repr__(self):
        removed = ", ".join(f"{name}: {k}" for name, k in self.modes if k)
        return (
            f"MinimalRealizationReport(order {self.order_in} -> {self.order}; "
            f"removed {{{removed or 'nothing'}}}; {len(self.decisions)} rank decisions at "
            f"threshold {self.threshold:.3g}, {len(self.fragile)} fragile; "
            f"mismatch {self.mismatch:.2g})"
        )

    def __str__(self):
        lines = [f"order {self.order_in} -> {self.order} (threshold {self.threshold:.3g})"]
        for name, k in self.modes:
            lines.append(f"  {name + ' modes':<30} removed {k}")
        lines.append(f"  smallest gap kept/dropped: {self.smallest_gap:.3g}")
        for d in self.fragile:
            lines.append("  fragile: " + d.describe())
        lines.append(f"  transfer-matrix check: mismatch {self.mismatch:.2g} of its bound")
        return "\n".join(lines)


def _normalizers(M, scale, axis):
    """Factors that bring each column (``axis=0``) or row (``axis=1``) of ``M`` to the
    1-norm ``scale`` (1 for a zero one)."""
    if M.size == 0 or scale == 0.0:
        return np.ones(M.shape[1 - axis])
    norms = np.abs(M).sum(axis=axis)
    return np.where(norms > 0, scale / np.where(norms > 0, norms, 1.0), 1.0)


def _tolerances(tol, atol, rtol):
    if tol is not None and tol != 0:
        if rtol is not None:
            raise ArgumentError("give tol (python-control's name) or rtol, not both")
        tol = float(tol)
        if not np.isfinite(tol) or tol < 0:
            raise ArgumentError(f"tol must be a finite number >= 0, got {tol!r}")
        rtol = tol
    return atol, rtol


class _Checker:
    """Residual checks of the transfer matrix at :data:`CHECK_POINTS` (scaled problem)."""

    def __init__(self, A, E, B, C, D, tol, points=CHECK_POINTS):
        self.points = points
        self.values, xn, yn = transfer_values(A, E, B, C, D, self.points)
        self.kappa = yn * xn * (np.abs(self.points) + 1.0) + xn + yn
        self.n = A.shape[0]
        self.scale = max((np.linalg.norm(M, 1) for M in (A, E, B, C) if M.size), default=1.0)
        self.gscale = np.linalg.norm(self.values, axis=(1, 2))
        self.tol = tol
        self.worst = 0.0
        self.last_order = self.n
        self.fresh = False

    def __call__(self, stage, A, E, B, C, D, decisions, extra=0.0):
        dropped = sum(d.largest_dropped for d in decisions)
        delta = dropped + (len(decisions) + 1) * self.n * EPS * self.scale + extra
        bound = delta * self.kappa + self.n * EPS * self.gscale
        vals, _, _ = transfer_values(A, E, B, C, D, self.points)
        self.last_order = A.shape[0]
        self.fresh = True
        err = np.linalg.norm(vals - self.values, axis=(1, 2))
        ok = np.isfinite(self.kappa)
        ratio = np.where(ok, err / np.maximum(bound, np.finfo(float).tiny), 0.0)
        worst = float(np.max(ratio, initial=0.0))
        self.worst = max(self.worst, worst)
        if not worst <= CHECK_FACTOR:
            k = int(np.argmax(ratio))
            raise IllPosedError(
                f"minimal_realization: after the stage '{stage}' the transfer matrix differs "
                f"from the given one by {err[k]:.3g} at a check point, more than "
                f"{CHECK_FACTOR:g} times the first-order effect {bound[k]:.3g} of the "
                f"singular values dropped at the threshold {self.tol:.3g}: the rank "
                "decisions are not reliable for these data (rounding noise above the "
                "threshold); pass a larger atol/rtol, or balance the system first "
                "(descriptor.balance)"
            )


def _reduce(sys, tol, atol, rtol, *, minimal, what):
    sys = as_descriptor(sys, what)
    atol, rtol = _tolerances(tol, atol, rtol)
    A, B, C, D, E = (np.array(M, dtype=float) for M in sys._data())
    n = A.shape[0]
    # unit-free data: E, every column of B and every row of C brought to ||A||_1 (a
    # change of the time unit, of each input's and each output's unit, of the unit of
    # the equations and of the states: the scaled data are then the same up to one
    # common factor and rounding, and so are the decisions)
    nA, nE = np.linalg.norm(A, 1), np.linalg.norm(E, 1)
    se = nA / nE if (nA > 0 and nE > 0) else 1.0
    E = E * se
    scale = max(nA, np.linalg.norm(E, 1))
    sb, sc = _normalizers(B, scale, 0), _normalizers(C, scale, 1)
    B, C, D = B * sb, sc[:, None] * C, sc[:, None] * D * sb
    threshold = rank_tolerance(A, E, B, C, atol=atol, rtol=rtol)
    # a DescriptorStateSpace is regular at the default tolerance (checked when it was
    # built); other tolerances get their own check
    given = atol is not None or rtol is not None
    if given:  # the pencil's regularity, with the pencil's own threshold
        check_regular(A, E, rank_tolerance(A, E, atol=atol, rtol=rtol), what)
    n_e = E.shape[0]
    scalar_e = n_e > 0 and np.count_nonzero(E) == n_e and np.all(np.diagonal(E) == E[0, 0])
    points = STATE_SPACE_CHECK_POINTS if scalar_e else CHECK_POINTS
    checker = _Checker(A, E, B, C, D, threshold, points)
    decisions = []

    def check(stage, A1, E1, B1, C1, stage_decisions):
        decisions.extend(stage_decisions)
        if A1.shape[0] < checker.last_order:  # a stage that removed states
            checker(stage, A1, E1, B1, C1, D, decisions)
        else:
            checker.fresh = False

    # E = g I: SLICOT TB01PD, when its staircase forms certify the decisions at the
    # threshold and its result passes the residual check (else the staircases below)
    fast = state_space_reduction(A, E, B, C, threshold) if scalar_e else None
    if fast is not None:
        try:
            checker("SLICOT TB01PD", *fast[0], D, fast[2])
        except IllPosedError:
            fast = None
            checker.worst, checker.last_order, checker.fresh = 0.0, n, False
    if fast is not None:
        (A, E, B, C), removed, stage_decisions, modes = fast
        decisions.extend(stage_decisions)
    else:
        (A, E, B, C), removed, _, modes = irreducible_reduction(
            A, E, B, C, threshold, check=check, kinds=True
        )
    condition = 1.0
    if minimal:
        (A, E, B, C, D), dec, condition = remove_nondynamic_modes(A, E, B, C, D, threshold)
        n0 = n - sum(k for _, k in removed)
        removed.append(("non-dynamic modes", n0 - A.shape[0]))
        modes.append(("non-dynamic", removed[-1][1]))
        decisions += dec
        extra = A.shape[0] * EPS * checker.scale * condition
        if removed[-1][1] or not checker.fresh:
            checker("non-dynamic modes", A, E, B, C, D, decisions, extra)
    elif not checker.fresh:
        checker("irreducible realization", A, E, B, C, D, decisions)
    report = MinimalRealizationReport(
        order_in=n,
        order=A.shape[0],
        removed=tuple(removed),
        modes=tuple(modes),
        decisions=tuple(decisions),
        threshold=float(threshold),
        scaling=(float(se), tuple(float(x) for x in sb), tuple(float(x) for x in sc)),
        mismatch=float(checker.worst),
        nondynamic_condition=float(condition),
    )
    fragile = report.fragile
    if fragile:
        text = "; ".join(d.describe() for d in fragile[:4])
        more = f" (and {len(fragile) - 4} more)" if len(fragile) > 4 else ""
        warnings.warn(
            f"{what}: {len(fragile)} rank decision(s) could flip for a threshold within a "
            f"factor {1e3:g} of {threshold:.3g}: {text}{more}; the order "
            f"{report.order} depends on the tolerance",
            IllConditionedWarning,
            stacklevel=3,
        )
    out = DescriptorStateSpace._from_arrays(
        A,
        B / sb,
        C / sc[:, None],
        D / sc[:, None] / sb,
        E / se,
        sys.dt,
        check_regular=False,
        names={"inputs": sys.input_labels, "outputs": sys.output_labels},
    )
    return out, report


_SHARED_DOC = """
    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` or ``TransferFunction`` is converted).
    tol : float, optional
        Relative tolerance, python-control's name (``control.minimal_realization(sys,
        tol)`` passes it); an alias of ``rtol``.  None or 0: the default.
    atol, rtol : float, optional
        Rank tolerances (see :mod:`descriptor.tolerance`): one threshold
        ``max(atol, rtol * max ||M||_1)`` over the scaled data ``(A, se E, B diag(sb),
        diag(sc) C)`` for every decision (see ``MinimalRealizationReport.scaling``).
    report : bool, optional
        Also return the :class:`MinimalRealizationReport` (default False).
"""


def minimal_realization(sys, tol=None, *, atol=None, rtol=None, verbose=False, report=False):
    """Minimal descriptor realization with the same transfer matrix.

        Removes the finite and infinite uncontrollable and unobservable eigenvalues and the
        non-dynamic modes of ``E x' = A x + B u, y = C x + D u``; the result realizes
        ``G(s) = C (sE - A)^{-1} B + D`` exactly (polynomial part included) with the least
        number of states of any descriptor realization of ``G``: the number of finite poles
        plus the order of a minimal realization of the polynomial part (2 for ``G(s) = s``,
        3 for ``1/(s+1) + s``).  A static gain realized through non-dynamic modes
        comes back with no state, the gain in ``D``.
    {shared}
        verbose : bool, optional
            Print the report (default False).

        Returns
        -------
        DescriptorStateSpace
            The minimal realization (same timebase and signal names; generic state names).
        report : MinimalRealizationReport
            Only with ``report=True``.

        Raises
        ------
        SingularPencilError
            The pencil is singular at the threshold.
        IllPosedError
            A stage failed its residual check (rank decisions unreliable at the threshold).
        ArgumentError
            Bad tolerances or a non-system argument.

        Warns
        -----
        IllConditionedWarning
            A rank decision could flip for a threshold within the margins of
            :class:`~descriptor.pencil.realization.RankDecision` (the message names the stage
            and the number of states concerned).

        Notes
        -----
        *Method.*  Four orthogonal staircase reductions (Varga 1990; SLICOT TG01JD): the
        controllable part of ``[B, A - sE]`` (finite eigenvalues) and of ``[B, E - mu A]``
        (``mu = 1/s``: infinite eigenvalues), then the observable parts of the duals ``[A -
        sE; C]`` and ``[E - mu A; C]``.  The result is controllable and observable at every
        finite and infinite eigenvalue (``rank [A - sE, B] = rank [E, B] = n`` and the duals).
        Its non-dynamic modes (simple infinite eigenvalues) are then removed by
        residualization, a Schur complement on a block of singular values (Varga 2017,
        Sec. 10.3), which keeps these properties; a realization with both is minimal
        (Verghese, Lévy and Kailath 1981).

        *Decisions and units.*  The decisions are taken on the scaled data ``(A, se E,
        B diag(sb), diag(sc) C)``, ``se`` and the factors ``sb`` (one per input) and ``sc``
        (one per output) chosen so that ``||se E||_1`` and the 1-norm of every column of
        ``B diag(sb)`` and of every row of ``diag(sc) C`` equal ``||A||_1``: a change of the
        time unit, of the unit of any input or output, or of a common unit of the states or
        of the equations changes the scaled data by one common factor (and rounding), so
        the orders, the decisions and the warnings stay the same.  States in units far
        apart from each other are a different matter (no diagonal balancing is applied
        automatically): balance such a system first (:func:`descriptor.balance`).  The
        scalings are undone on the result.  Each decision is recorded (threshold,
        smallest singular value kept, largest dropped).

        *State space* (``E = g I``).  SLICOT TB01PD (python-control's path) reduces the
        system first, with a relative tolerance chosen so that what it drops has singular
        values at most ``threshold / DROP_MARGIN``; its result is accepted only when its
        staircase forms certify the decisions of the threshold (every pivot's smallest
        singular value, by SVD, above ``FLIP_FACTOR`` times the threshold; the part of a
        pivot a step dropped measured, at most ``threshold / DROP_MARGIN``) and it passes
        the residual check below.  Otherwise the
        staircases above run as for any ``E``: same order, same decisions (on this path
        the largest dropped value of a stage's last step is TB01PD's bound, not a
        measured value: TB01PD does not return the block).  See
        :func:`descriptor.pencil.realization.state_space_reduction`.

        *Verification.*  After every stage the transfer matrix is compared with the given one
        at two fixed points (LU solves, ``O(n^3)``; real points for ``E = g I``) against
        the first-order bound ``delta (||Y|| ||X|| (|s| + 1) + ||X|| + ||Y||)``,
        ``X = (sE - A)^{-1} B``, ``Y = C (sE - A)^{-1}``, ``delta`` the sum of the dropped
        singular values plus rounding; a mismatch above ``CHECK_FACTOR`` times the bound
        raises IllPosedError (on the TB01PD path it sends the system to the staircases
        instead).  The bound is a worst case over perturbations of norm ``delta``: where
        ``||Y|| ||X||`` is large (long chains, a transfer matrix that is ill conditioned to
        evaluate) the check is correspondingly weaker.

        References
        ----------
        A. Varga, "Computation of irreducible generalized state-space realizations",
        Kybernetika 26 (1990) 89-106.
        G. C. Verghese, B. C. Lévy and T. Kailath, "A generalized state-space for singular
        systems", IEEE Trans. Automat. Control 26 (1981) 811-831.
        A. Varga, *Descriptor System Techniques and Software Tools*, 2017 (DescriptorSystems.jl
        ``gminreal``).  P. Van Dooren, "The generalized eigenstructure problem in linear
        system theory", IEEE Trans. Automat. Control 26 (1981) 111-129.

        Examples
        --------
        ``G(s) = s`` needs two states; a realization padded with an uncontrollable mode and a
        non-dynamic mode is brought back to them:

        >>> import numpy as np
        >>> import descriptor as ds
        >>> E = np.array([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 0.]])
        >>> A = np.diag([1.0, 1, -3, 1])
        >>> G = ds.dss(A, [[0], [-1], [0], [1]], [[1, 0, 1, 0]], 0, E)
        >>> Gm, rep = ds.minimal_realization(G, report=True)
        >>> Gm.nstates, sum(k for _, k in rep.removed)
        (2, 2)
        >>> bool(abs(Gm(2j) - 2j) < 1e-12)
        True
        >>> ds.minimal_realization(G * G.inv()).nstates     # the identity: a static gain
        0
    """
    out, rep = _reduce(sys, tol, atol, rtol, minimal=True, what="minimal_realization")
    if verbose:
        print(rep)
    return (out, rep) if report else out


def irreducible_realization(sys, tol=None, *, atol=None, rtol=None, report=False):
    """Irreducible realization: controllable and observable at finite and infinite poles.

        As :func:`minimal_realization` without the last stage: the non-dynamic modes (simple
        infinite eigenvalues) are kept, so the structure ``E x' = A x + B u`` of the given
        equations (algebraic variables included) is preserved as far as the input and the
        output see it.  The result satisfies ``rank [A - sE, B] = rank [E, B] = n`` and
        ``rank [A - sE; C] = rank [E; C] = n`` for every finite ``s`` (SLICOT TG01JD).
    {shared}
        Returns
        -------
        DescriptorStateSpace
        report : MinimalRealizationReport
            Only with ``report=True``.

        Raises
        ------
        SingularPencilError, IllPosedError, ArgumentError
            As :func:`minimal_realization`.

        Notes
        -----
        The four staircase stages, decisions, scaling and residual checks of
        :func:`minimal_realization`.

        References
        ----------
        A. Varga, "Computation of irreducible generalized state-space realizations",
        Kybernetika 26 (1990) 89-106.

        Examples
        --------
        A static gain realized by a non-dynamic mode stays a one-state system:

        >>> import descriptor as ds
        >>> G = ds.dss([[-1.0]], [[1.0]], [[2.0]], 0, [[0.0]])     # G(s) = 2
        >>> ds.irreducible_realization(G).nstates, ds.minimal_realization(G).nstates
        (1, 0)
    """
    out, rep = _reduce(sys, tol, atol, rtol, minimal=False, what="irreducible_realization")
    return (out, rep) if report else out


minimal_realization.__doc__ = minimal_realization.__doc__.replace("{shared}", _SHARED_DOC)
irreducible_realization.__doc__ = irreducible_realization.__doc__.replace("{shared}", _SHARED_DOC)
