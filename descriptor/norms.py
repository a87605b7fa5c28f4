"""H2 and L-infinity norms of descriptor systems (python-control's names, singular ``E``).

======================================  ===================================================
function                                computes
======================================  ===================================================
:func:`linfnorm`                        ``(gpeak, fpeak)``: the L-infinity norm and the
                                        frequency of the peak, certified to ``tol``
:func:`h2norm`                          the H2 norm (continuous time: finite only for a
                                        stable strictly proper ``G``; discrete time: the
                                        anti-causal polynomial part included)
:func:`system_norm` (alias :func:`norm`)  ``p=2`` or ``p="inf"``, as ``control.system_norm``
======================================  ===================================================

Whenever a norm is infinite an :class:`~descriptor.exceptions.InfiniteNormWarning` says why:
the degree of the polynomial part, the pole on the stability boundary and its frequency,
the unstable poles, or the nonzero ``G(inf)``.

Method
------
Every computation starts from the exact proper reduction of the system
(:func:`descriptor.to_ss`'s: the orthogonal elimination of the algebraic part for index
<= 1; the orthogonal finite/infinite split decoupled by a generalized Sylvester equation
otherwise), which yields ``G = Gp + P`` with ``Gp = C (sI - A)^{-1} B + D0`` proper and
``P`` the polynomial part without its constant term.  The decision whether ``P`` vanishes
is the one of :func:`descriptor.is_proper`.  Poles on the stability boundary are checked on
the controllable and observable part only (orthogonal staircases), so uncontrollable or
unobservable modes never make a norm infinite.

* L-infinity, continuous time: ``P != 0`` gives ``inf``; otherwise the level-set iteration
  of Boyd-Balakrishnan / Bruinsma-Steinbuch on ``Gp``
  (:func:`descriptor.pencil.norms.linf_norm`), certified: the value is
  ``sigma_max(G(j fpeak))`` of the original system, and the level-set pencil at
  ``(1 + tol)`` times it has no imaginary eigenvalue.
* L-infinity, discrete time: the Cayley transform ``z = (1 + s) / (1 - s)`` maps the unit
  circle onto the imaginary axis and the whole descriptor system (causal and anti-causal
  parts, ``E`` singular or not) onto a state-space system; with ``M = A + E`` nonsingular
  (no pole at ``z = -1``):
  ``G(z) = 2 C M^{-1} E (sI - M^{-1}(A-E))^{-1} M^{-1} B + D - C M^{-1} B``; the peak
  frequency is ``theta = 2 arctan(w)``, reported as ``theta / dt``.  The transform is
  checked against ``G(e^{j theta})`` evaluated by a solve with ``zE - A``, at the peak and at
  one more point of the circle, to first-order rounding bounds (an
  :class:`~descriptor.exceptions.IllPosedError` otherwise).
* H2: ``||Gp - D0||_2^2 = trace(B^T Q B)`` with the observability Gramian ``Q = L L^T``
  from Hammarling's method (SLICOT SG03BD); in discrete time
  ``||G||_2^2 = ||Gp - D0||_2^2 + ||D0||_F^2 + sum_k ||P_k||_F^2`` (the causal and
  anti-causal parts are orthogonal in ``H2`` of the circle).

Tolerances
----------
The properness decision uses the threshold of :func:`descriptor.is_proper` (keywords
``atol``, ``rtol``).  ``G(inf) = D0`` counts as zero when
``||D0||_1 <= max(atol, rtol * s_D)``, ``s_D`` the sum of the norms of the terms that make
up ``D0`` (``D`` and the contribution of the algebraic part), so a feedthrough that cancels
to rounding is zero.  A pole ``p`` is on the imaginary axis when
``|Re p| <= sqrt(eps) |p| + rtol ||A||_1`` (relative: independent of the time unit), on the
unit circle when ``||p| - 1| <= sqrt(eps) + rtol``.

References
----------
S. Boyd and V. Balakrishnan, Systems Control Lett. 15 (1990) 1-7.
N. A. Bruinsma and M. Steinbuch, Systems Control Lett. 14 (1990) 287-293.
P. Benner, V. Sima and M. Voigt, IEEE Trans. Automat. Control 57 (2012) 233-238.
T. Stykel, "Gramian-based model reduction for descriptor systems", Math. Control Signals
Systems 16 (2004) 297-319.
A. Varga, DescriptorSystems.jl, ``ghinfnorm``, ``gh2norm``.
"""

import warnings

import numpy as np
import scipy.linalg as sla

from ._coerce import as_descriptor
from ._parts import (
    minimal_descriptor_part,
    minimal_part,
    on_boundary,
    proper_reduction,
    unstable,
)
from .exceptions import (
    ArgumentError,
    IllConditionedWarning,
    IllPosedError,
    InfiniteNormWarning,
)
from .pencil import pencil_structure
from .pencil.lyapunov import lyapunov_cholesky
from .pencil.norms import linf_norm
from .pencil.realization import transfer_values
from .tolerance import EPS, default_rtol, rank_tolerance, svd_values

__all__ = ["linfnorm", "h2norm", "system_norm", "norm"]


def _warn(message, what):
    warnings.warn(f"{what}: {message}", InfiniteNormWarning, stacklevel=4)


def _fmt(z):
    z = complex(z)
    return f"{z.real:.6g}{z.imag:+.6g}j" if z.imag else f"{z.real:.6g}"


def _data(sys):
    return (np.asarray(M, dtype=float) for M in sys._data())


def _dt(sys):
    dt = sys.dt
    return 1.0 if dt is True else float(dt)


def _sigma_max(G):
    G = np.atleast_2d(np.asarray(G))
    return float(svd_values(G)[0]) if G.size else 0.0


def _check_tol(tol):
    try:
        tol = float(tol)
    except (TypeError, ValueError):
        raise ArgumentError(f"tol must be a positive number, got {tol!r}") from None
    if not (np.isfinite(tol) and 0 < tol < 1):
        raise ArgumentError(f"tol must be a number in (0, 1), got {tol!r}")
    return tol


def _boundary_poles(A, B, C, tol, *, discrete):
    """Poles on the stability boundary of the controllable and observable part of
    ``(A, B, C)`` (``E = I``), that part (reduced only when needed) and the eigenvalues
    and eigenvectors of its ``A``."""
    if A.shape[0] == 0:
        return np.zeros(0, complex), (A, B, C), None
    poles, V = sla.eig(A, check_finite=False)
    if not on_boundary(poles, A, discrete=discrete).any():
        return np.zeros(0, complex), (A, B, C), (poles, V)
    A, B, C = minimal_part(A, B, C, tol)
    if A.shape[0] == 0:
        return np.zeros(0, complex), (A, B, C), None
    poles, V = sla.eig(A, check_finite=False)
    return poles[on_boundary(poles, A, discrete=discrete)], (A, B, C), (poles, V)


def _sigma_at(sys, s):
    """``sigma_max(G(s))`` of the original system by one LU solve (backward stable)."""
    A, B, C, D, E = sys._data()
    try:
        X = np.linalg.solve(s * E - A, B.astype(complex))
    except np.linalg.LinAlgError:
        return np.inf
    return _sigma_max(C @ X + D)


def _verify(value, original, what):
    """Compare the value of the reduction with that of the original system."""
    if abs(original - value) > 1e-8 * max(abs(value), abs(original)):
        warnings.warn(
            f"{what}: sigma_max at the peak frequency is {original:.17g} for the system and "
            f"{value:.17g} for its proper reduction: the reduction is ill-conditioned",
            IllConditionedWarning,
            stacklevel=4,
        )


def _linf_state_space(A, B, C, D, tol, rank_tol, what):
    """``(gpeak, w)`` of ``C (sI - A)^{-1} B + D`` or inf with a warning."""
    bad, (A, B, C), eig = _boundary_poles(A, B, C, rank_tol, discrete=False)
    if bad.size:
        p = bad[np.argmax(np.abs(bad.imag))]
        w = abs(p.imag)
        _warn(
            f"the L-infinity norm is infinite: pole {_fmt(p)} on the imaginary axis "
            f"(frequency {w:.6g})",
            what,
        )
        return np.inf, w
    res = linf_norm(A, B, C, D, tol=tol, eig=eig)
    return res.gpeak, res.fpeak


def linfnorm(sys, tol=1e-10, *, atol=None, rtol=None):
    """L-infinity norm of a descriptor system and the frequency of its peak.

    ``||G||_inf = sup_w sigma_max(G(jw))`` (continuous time) or
    ``sup_theta sigma_max(G(e^{j theta}))`` (discrete time), python-control's
    :func:`control.linfnorm` extended to singular ``E``.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A ``control.StateSpace`` or ``TransferFunction`` is converted.
    tol : float, optional
        Relative accuracy (default 1e-10): ``gpeak <= ||G||_inf <= (1 + tol) gpeak``.
    atol, rtol : float, optional
        Rank tolerances of the properness decision and of the staircases
        (:mod:`descriptor.tolerance`).

    Returns
    -------
    gpeak : float
        The norm: ``sigma_max(G)`` at ``fpeak`` (``inf`` when the norm is infinite).
    fpeak : float
        Frequency of the peak in rad per time unit (discrete time: ``theta / dt``,
        ``dt = 1`` for ``dt=True``); ``inf`` (continuous time) when the supremum is the
        value at infinity; for an infinite norm, the frequency of the pole on the boundary
        (``inf`` for an improper ``G``).

    Warns
    -----
    InfiniteNormWarning
        The norm is infinite: ``G`` improper (continuous time; the message gives the degree
        of the polynomial part) or a pole of the controllable and observable part on the
        imaginary axis / unit circle (the message gives the pole and its frequency).
    IllConditionedWarning
        The proper reduction and the original system disagree at the peak.

    Raises
    ------
    SingularPencilError, IllPosedError
        As :func:`descriptor.is_proper`.  Discrete time: also ``IllPosedError`` when the
        Cayley transform disagrees with ``G`` on the unit circle beyond its rounding bound
        (``A + E`` too ill-conditioned).
    ArgumentError
        Not a system, or a bad ``tol``.

    Notes
    -----
    See the module documentation (:mod:`descriptor.norms`).  The value is finite for
    unstable systems without poles on the boundary, as in python-control (it is then the
    L-infinity and not the H-infinity norm).  Unlike ``slycot.ab13dd``, which can return a
    local peak, the result is certified by the absence of imaginary eigenvalues of the
    level-set pencil above it (:func:`descriptor.pencil.norms.linf_norm`).

    References
    ----------
    S. Boyd and V. Balakrishnan, Systems Control Lett. 15 (1990) 1-7.
    N. A. Bruinsma and M. Steinbuch, Systems Control Lett. 14 (1990) 287-293.
    P. Benner, V. Sima and M. Voigt, IEEE Trans. Automat. Control 57 (2012) 233-238.

    Examples
    --------
    ``1 / ((s + 1)(s + 2))`` as an index-1 descriptor system (``x2 = x1 / (s + 2)`` kept as
    an algebraic variable ``0 = -x2 + x3``):

    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = [[-1, 1, 0], [0, -2, 1], [0, 0, -1]]
    >>> E = np.diag([1.0, 1.0, 0.0])
    >>> G = ds.dss(np.array(A, float), [[0], [0], [1]], [[1, 0, 0]], 0, E)  # x3 = u
    >>> g, w = ds.linfnorm(G)
    >>> round(g, 12), w
    (0.5, 0.0)
    """
    sys = as_descriptor(sys, "linfnorm")
    tol = _check_tol(tol)
    A, B, C, D, E = _data(sys)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    if m == 0 or p == 0:
        return 0.0, 0.0
    if n == 0:
        return _sigma_max(D), 0.0
    if sys.isdtime(strict=True):
        return _linf_discrete(sys, A, B, C, D, E, tol, atol, rtol)
    red = proper_reduction(A, B, C, D, E, atol=atol, rtol=rtol, what="linfnorm")
    if red.degree:
        _warn(
            "the L-infinity norm is infinite: the transfer matrix is improper (its "
            f"polynomial part has degree {red.degree})",
            "linfnorm",
        )
        return np.inf, np.inf
    rank_tol = rank_tolerance(red.A, np.eye(red.A.shape[0]), red.B, red.C, atol=atol, rtol=rtol)
    g, w = _linf_state_space(red.A, red.B, red.C, red.D0, tol, rank_tol, "linfnorm")
    if np.isfinite(g) and np.isfinite(w):
        orig = _sigma_at(sys, 1j * w)
        _verify(g, orig, "linfnorm")
        g = max(orig, g) if np.isfinite(orig) else g
    return float(g), float(w)


def _cayley(A, B, C, D, E, lu):
    """The state-space system ``(Ac, Bc, Cc, Dc)`` of ``G(z)`` at ``z = (1 + s) / (1 - s)``.

    With ``M = A + E`` (factored in ``lu``), ``zE - A = (sM - (A - E)) / (1 - s)``, so
    ``(zE - A)^{-1} = (1 - s)(sI - Ac)^{-1} M^{-1}`` with ``Ac = M^{-1}(A - E)``; and
    ``(1 - s)(sI - Ac)^{-1} = -I - (Ac - I)(sI - Ac)^{-1}``, ``Ac - I = -2 M^{-1} E``:

    .. math::

        G(z) = C (zE - A)^{-1} B + D
             = 2 C M^{-1} E (sI - Ac)^{-1} M^{-1} B + D - C M^{-1} B .

    Valid for singular ``E`` and for non-causal (improper) ``G(z)``: the infinite
    eigenvalues of ``(A, E)`` become eigenvalues ``s = 1`` of ``Ac``, a pole ``z = -1``
    would be one at ``s = inf`` (``M`` singular, excluded by the caller).
    """
    Ac = sla.lu_solve(lu, A - E, check_finite=False)
    Bc = sla.lu_solve(lu, B, check_finite=False)
    Cc = 2.0 * sla.lu_solve(lu, C.T, trans=1, check_finite=False).T @ E
    Dc = D - C @ Bc
    return Ac, Bc, Cc, Dc


#: Factor of the first-order rounding bound of :func:`_check_cayley` (as the checks of
#: :mod:`descriptor.discretization`).
CHECK_FACTOR = 1e3

#: A point of the unit circle away from ``z = +-1`` where the Cayley transform is checked
#: in addition to the peak (a wrong transform can agree with ``G`` at one frequency).
CHECK_THETA = 1.0


def _norm1(M):
    return float(np.linalg.norm(M, 1)) if M.size else 0.0


def _check_cayley(desc, cayley, cond_m, thetas):
    """Raise :class:`IllPosedError` unless ``G(e^{j theta})`` of the descriptor system
    ``desc = (A, B, C, D, E)`` and ``Gc(j tan(theta / 2))`` of its Cayley transform agree
    to their first-order rounding bounds.

    For the descriptor evaluation (one LU solve of ``zE - A``, ``|z| = 1``) the bound is
    ``eps [(||A|| + ||E||) ||X|| ||Y|| + ||C|| ||X|| + ||D||]`` with ``X = (zE - A)^{-1} B``,
    ``Y = C (zE - A)^{-1}``; for the transform the same terms of ``(Ac, Bc, Cc, Dc)`` at
    ``s`` (``|s| + ||Ac||`` for the matrix), times ``cond_1(A + E)`` (the transform is
    formed by solves with ``A + E``).  Both scale with the data, so the verdict does not
    depend on their units.
    """
    A, B, C, D, E = desc
    Ac, Bc, Cc, Dc = cayley
    n = A.shape[0]
    z = np.exp(1j * np.asarray(thetas, dtype=float))
    ref, xn, yn = transfer_values(A, E, B, C, D, z)
    nA, nE, nC, nD = _norm1(A), _norm1(E), _norm1(C), _norm1(D)
    nAc, nCc, nDc = _norm1(Ac), _norm1(Cc), _norm1(Dc) + nC * _norm1(Bc)
    for k, theta in enumerate(np.asarray(thetas, dtype=float)):
        if abs(abs(theta) - np.pi) <= EPS * np.pi:  # z = -1 is s = inf
            got, xc, yc, s_abs = Dc, 0.0, 0.0, 0.0
        else:
            s = 1j * np.tan(theta / 2.0)
            vals, xcs, ycs = transfer_values(Ac, np.eye(n), Bc, Cc, Dc, [s])
            got, xc, yc, s_abs = vals[0], xcs[0], ycs[0], abs(s)
        err = float(np.linalg.norm(got - ref[k]))
        scale = (nA + nE) * xn[k] * yn[k] + nC * xn[k] + nD
        scale += cond_m * ((s_abs + nAc) * xc * yc + nCc * xc + nDc)
        bound = CHECK_FACTOR * max(n, 1) * EPS * scale
        if not err <= bound:
            raise IllPosedError(
                f"linfnorm: the Cayley transform of the discrete system differs from G "
                f"by {err:.3g} at z = {_fmt(z[k])} (rounding bound {bound:.3g}; "
                f"cond_1(A + E) = {cond_m:.3g}): the transformed problem is too "
                "ill-conditioned for these data"
            )


def _linf_discrete(sys, A, B, C, D, E, tol, atol, rtol):
    """Discrete time: the Cayley transform of the whole descriptor system.

    The peak of the transform is checked against an evaluation of ``G`` on the unit circle
    by a solve with ``zE - A`` (:func:`_check_cayley`), at the peak and at ``CHECK_THETA``.
    """
    dt = _dt(sys)
    n = A.shape[0]
    tol_r = rank_tolerance(A, E, B, C, atol=atol, rtol=rtol)
    poles = np.asarray(sys.poles(atol=atol, rtol=rtol), dtype=complex)
    bad = poles[np.abs(np.abs(poles) - 1.0) <= on_circle_tol(n)]
    reduced = False
    if bad.size:
        # the controllable and observable part only
        A, E, B, C = minimal_descriptor_part(A, E, B, C, tol_r, "linfnorm")
        reduced = True

        fin = np.asarray(
            pencil_structure(A, E, atol=tol_r, rtol=0.0).finite_eigenvalues, dtype=complex
        ).ravel()
        bad = fin[np.abs(np.abs(fin) - 1.0) <= on_circle_tol(n)]
        if bad.size:
            z = bad[0]
            _warn(
                f"the L-infinity norm is infinite: pole z = {_fmt(z)} on the unit circle "
                f"(frequency {abs(np.angle(z)) / dt:.6g} rad per time unit)",
                "linfnorm",
            )
            return np.inf, float(abs(np.angle(z)) / dt)
    if A.shape[0] == 0:
        return _sigma_max(D), 0.0
    Ep = A + E
    try:
        lu = sla.lu_factor(Ep, check_finite=False)
    except (np.linalg.LinAlgError, ValueError):  # pragma: no cover - excluded above
        lu = None
    if lu is None or np.min(np.abs(np.diag(lu[0]))) <= tol_r:
        raise ArgumentError(  # pragma: no cover - a pole at z = -1 was excluded above
            "linfnorm: the pencil has an eigenvalue at z = -1 that the boundary check missed"
        )
    cayley = _cayley(A, B, C, D, E, lu)
    res = linf_norm(*cayley, tol=tol)
    theta = 2.0 * np.arctan(res.fpeak) if np.isfinite(res.fpeak) else np.pi
    cond_m = float(np.linalg.cond(Ep, 1))
    _check_cayley((A, B, C, D, E), cayley, cond_m, [theta, CHECK_THETA])
    g = _sigma_max(transfer_values(A, E, B, C, D, [np.exp(1j * theta)])[0][0])
    if reduced:
        orig = _sigma_at(sys, np.exp(1j * theta))
        _verify(g, orig, "linfnorm")
    return float(max(g, res.gpeak)), float(theta / dt)


def on_circle_tol(n):
    """Half-width of the band ``||z| - 1| <= tol`` of poles on the unit circle."""
    return float(np.sqrt(np.finfo(float).eps) + default_rtol(n))


def _d0_is_zero(red, n, atol, rtol):
    rt = default_rtol(max(n, 1)) if rtol is None else float(rtol)
    thr = max(0.0 if atol is None else float(atol), rt * red.d_scale)
    nd = float(np.linalg.norm(red.D0, 1)) if red.D0.size else 0.0
    return nd <= thr, nd, thr


def h2norm(sys, *, atol=None, rtol=None):
    """H2 norm of a descriptor system.

    Continuous time: ``||G||_2^2 = (1 / 2 pi) int trace(G(jw)^H G(jw)) dw``, infinite when
    ``G`` is improper, has a pole of its controllable and observable part on or right of
    the imaginary axis, or ``G(inf) != 0``.  Discrete time:
    ``||G||_2^2 = sum_k ||g_k||_F^2`` over the impulse response, the anti-causal part
    (the polynomial part in ``z`` of a non-causal system) and the feedthrough included;
    infinite for a pole on or outside the unit circle.

    Parameters
    ----------
    sys : DescriptorStateSpace
    atol, rtol : float, optional
        Tolerances (see the module documentation: properness, ``G(inf) = 0``, poles on the
        boundary).

    Returns
    -------
    float

    Warns
    -----
    InfiniteNormWarning
        The norm is infinite; the message says why.

    Raises
    ------
    SingularPencilError, IllPosedError
        As :func:`descriptor.is_proper`.
    ArgumentError
        Not a system.

    Notes
    -----
    From the observability Gramian of the proper part (Stykel 2004): with the exact
    proper reduction ``(A, B, C, D0)`` and ``A^T Q + Q A + C^T C = 0`` solved for its
    Cholesky factor ``Q = L L^T`` by Hammarling's method (SLICOT SG03BD, residual checked),
    ``||G||_2 = ||L^T B||_F``.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.array([[-1.0, 1, 0], [0, -2, 1], [0, 0, -1]])
    >>> G = ds.dss(A, [[0], [0], [1]], [[1, 0, 0]], 0, np.diag([1.0, 1, 0]))
    >>> bool(abs(ds.h2norm(G) - 1 / np.sqrt(12)) < 1e-14)
    True
    """
    sys = as_descriptor(sys, "h2norm")
    A, B, C, D, E = _data(sys)
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    discrete = bool(sys.isdtime(strict=True))
    if m == 0 or p == 0:
        return 0.0
    red = proper_reduction(A, B, C, D, E, atol=atol, rtol=rtol, what="h2norm", markov=discrete)
    if red.degree and not discrete:
        _warn(
            "the H2 norm is infinite: the transfer matrix is improper (its polynomial part "
            f"has degree {red.degree})",
            "h2norm",
        )
        return np.inf
    Ar, Br, Cr = red.A, red.B, red.C
    nr = Ar.shape[0]
    if nr:
        poles = sla.eigvals(Ar, check_finite=False)
        if unstable(poles, Ar, discrete=discrete).any():
            rank_tol = rank_tolerance(Ar, np.eye(nr), Br, Cr, atol=atol, rtol=rtol)
            Ar, Br, Cr = minimal_part(Ar, Br, Cr, rank_tol)
            nr = Ar.shape[0]
            poles = sla.eigvals(Ar, check_finite=False) if nr else np.zeros(0, complex)
            bad = poles[unstable(poles, Ar, discrete=discrete)]
            if bad.size:
                where = (
                    "on or outside the unit circle"
                    if discrete
                    else "in the closed right half plane"
                )
                _warn(
                    f"the H2 norm is infinite: the system is unstable, poles {where}: "
                    + ", ".join(_fmt(z) for z in bad[:10])
                    + (" ..." if bad.size > 10 else ""),
                    "h2norm",
                )
                return np.inf
    zero, nd, thr = _d0_is_zero(red, n, atol, rtol)
    if not discrete and not zero:
        _warn(
            f"the H2 norm is infinite: G(inf) = D != 0 (||G(inf)||_1 = {nd:.3g} > threshold "
            f"{thr:.3g})",
            "h2norm",
        )
        return np.inf
    value2 = 0.0
    if nr:
        L = lyapunov_cholesky(Ar, None, Cr, discrete=discrete, trans=True)
        value2 = float(np.linalg.norm(L.T @ Br) ** 2)
    if discrete:
        value2 += float(np.linalg.norm(red.D0) ** 2)
        value2 += sum(float(np.linalg.norm(M) ** 2) for M in red.markov)
    return float(np.sqrt(value2))


def system_norm(sys, p=2, *, tol=1e-10, print_warning=True, atol=None, rtol=None):
    """H2 or L-infinity norm of a descriptor system (python-control's ``system_norm``).

    Parameters
    ----------
    sys : DescriptorStateSpace
        A ``control.StateSpace`` or ``TransferFunction`` is converted.
    p : {2, "inf"}, optional
        ``2`` for the H2 norm (:func:`h2norm`), ``"inf"`` (or ``numpy.inf``) for the
        L-infinity norm (:func:`linfnorm`).
    tol : float, optional
        Relative accuracy of the L-infinity norm (default 1e-10).
    print_warning : bool, optional
        Issue the :class:`~descriptor.exceptions.InfiniteNormWarning` of an infinite norm
        (default True).
    atol, rtol : float, optional
        Rank tolerances (:mod:`descriptor.tolerance`).

    Returns
    -------
    float

    Raises
    ------
    ArgumentError
        ``p`` is not 2 or "inf".

    References
    ----------
    S. Boyd and V. Balakrishnan, Systems Control Lett. 15 (1990) 1-7.
    N. A. Bruinsma and M. Steinbuch, Systems Control Lett. 14 (1990) 287-293.
    P. Benner, V. Sima and M. Voigt, IEEE Trans. Automat. Control 57 (2012) 233-238.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[-1.0]], [[1.0]], [[1.0]], 0, [[1.0]])
    >>> round(ds.system_norm(G, "inf"), 12), round(ds.norm(G, 2), 12)
    (1.0, 0.707106781187)
    """
    if isinstance(p, str):
        key = p.strip().lower()
    elif p == 2:
        key = "2"
    elif p == np.inf:
        key = "inf"
    else:
        key = None
    if key not in ("2", "inf"):
        raise ArgumentError(f"system_norm: p must be 2 or 'inf', got {p!r}")
    with warnings.catch_warnings():
        if not print_warning:
            warnings.simplefilter("ignore", InfiniteNormWarning)
        if key == "2":
            return h2norm(sys, atol=atol, rtol=rtol)
        return linfnorm(sys, tol, atol=atol, rtol=rtol)[0]


#: Alias of :func:`system_norm` (python-control's ``norm``).
norm = system_norm
