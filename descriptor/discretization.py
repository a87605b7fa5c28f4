"""Discretization of continuous-time descriptor systems.

:func:`sample_system` (and the method ``DescriptorStateSpace.sample``, which
``control.sample_system`` calls) turns ``E x' = A x + B u, y = C x + D u`` into a
discrete-time descriptor system ``E_d x[k+1] = A_d x[k] + B_d u[k]``,
``y[k] = C_d x[k] + D_d u[k]`` with sampling time ``Ts``:

* ``"zoh"``, ``"foh"``, ``"impulse"`` sample the exact response of an impulse-free
  (index <= 1) system: the algebraic part is eliminated by orthogonal transformations
  (SVD of ``E``), the dynamic part is discretized by one matrix exponential, and the
  algebraic equations are kept as the rows of ``E_d`` that vanish, so that the state of
  the discrete system is the continuous state at the sampling instants (``"zoh"``:
  ``x[k] = x(k Ts)``);
* ``"tustin"`` (``"bilinear"``, with optional prewarping), ``"gbt"``, ``"euler"``,
  ``"backward_diff"`` substitute ``s = (z - 1) / (T (alpha z + 1 - alpha))`` in the
  pencil itself and are valid for every regular system, improper ones included;
* ``"matched"`` maps the poles and zeros of a SISO system by ``z = exp(s Ts)``.
"""

import numpy as np
import scipy.linalg as sla

from . import _compat
from ._coerce import as_descriptor
from ._parts import normalized_elimination
from .exceptions import (
    ArgumentError,
    DimensionError,
    IllPosedError,
    ImpulsiveSystemError,
    TimebaseError,
)
from .pencil._scaling import time_scale
from .pencil.realization import transfer_values
from .pencil.regularity import check_regular
from .system import DescriptorStateSpace
from .tolerance import EPS, rank_tolerance, svd

__all__ = ["sample_system"]

#: Accepted methods and the ``alpha`` of the generalized bilinear transformation.
_GBT = {"tustin": 0.5, "bilinear": 0.5, "euler": 0.0, "backward_diff": 1.0, "gbt": None}
METHODS = ("zoh", "foh", "impulse", "matched", *_GBT)

#: Safety factor of the verification of the result over its first-order bound.
CHECK_FACTOR = 1e3


def _check_args(sys, Ts, method, alpha, prewarp_frequency):
    if not sys.isctime(strict=True) and sys.dt is not None:
        raise TimebaseError(
            f"sample_system needs a continuous-time system, this one has dt = {sys.dt!r}"
        )
    try:
        Ts = float(Ts)
    except (TypeError, ValueError):
        raise ArgumentError(f"the sampling time Ts must be a number, got {Ts!r}") from None
    if not (np.isfinite(Ts) and Ts > 0):
        raise ArgumentError(f"the sampling time Ts must be finite and > 0, got {Ts!r}")
    if method not in METHODS:
        raise ArgumentError(f"unknown discretization method {method!r}; use one of {METHODS}")
    if method == "gbt":
        if alpha is None:
            raise ArgumentError("method='gbt' needs alpha in [0, 1]")
        alpha = float(alpha)
        if not 0.0 <= alpha <= 1.0:
            raise ArgumentError(f"alpha must be in [0, 1], got {alpha!r}")
    elif method in _GBT:
        alpha = _GBT[method]
    if prewarp_frequency is not None:
        if not (method in ("tustin", "bilinear") or (method == "gbt" and alpha == 0.5)):
            raise ArgumentError(
                f"prewarp_frequency applies to method='tustin' ('bilinear', or 'gbt' with "
                f"alpha=0.5), not to {method!r}"
            )
        w = float(prewarp_frequency)
        if not (np.isfinite(w) and w > 0 and w * Ts < np.pi):
            raise ArgumentError(
                f"prewarp_frequency must be in (0, pi / Ts) = (0, {np.pi / Ts:.6g}), got "
                f"{prewarp_frequency!r}"
            )
    return Ts, alpha


def _names(sys, name, copy_names, kwargs):
    names = {}
    if copy_names:
        names = {
            "name": _compat.extended_name(sys.name, "sampled"),
            "inputs": sys.input_labels,
            "outputs": sys.output_labels,
        }
        if name is not None:
            names["name"] = name
    elif name is not None:
        names["name"] = name
    for key in ("inputs", "outputs"):
        if key in kwargs:
            names[key] = kwargs.pop(key)
    states = kwargs.pop("states", None)
    if kwargs:
        raise ArgumentError(f"unknown keyword argument(s) {sorted(kwargs)}")
    return names, states


def _verify(what, sysd_data, points, expected, kappa_scale):
    """Compare the discrete transfer matrix with ``expected`` at ``points``."""
    Ad, Ed, Bd, Cd, Dd = sysd_data
    got, xn, yn = transfer_values(Ad, Ed, Bd, Cd, Dd, points)
    err = np.linalg.norm(got - expected, axis=(1, 2))
    scale = np.linalg.norm(expected, axis=(1, 2)) + kappa_scale * (1 + xn * yn + xn + yn)
    bound = CHECK_FACTOR * max(Ad.shape[0], 1) * EPS * scale
    if not np.all(err <= bound):
        k = int(np.argmax(err / bound))
        raise IllPosedError(
            f"sample_system({what}): the discrete transfer matrix differs from its reference "
            f"by {err[k]:.3g} at z = {points[k]:.4g} (bound {bound[k]:.3g}); the "
            "discretization is too ill-conditioned for these data"
        )


def _sampled_index1(A, B, C, D, E, Ts, method, atol, rtol):
    """zoh / foh / impulse on the exact impulse-free system (see :func:`sample_system`).

    The ranks of ``E`` and of the algebraic block are decided as every rank decision on a
    pencil: with the default tolerance on the time-normalized ``(c A, E)``
    (:func:`descriptor._parts.normalized_elimination`), so that the result does not depend
    on the unit of time; the elimination is in the units of the data."""
    n, m = B.shape
    svd_E = svd(E)
    U = svd_E[0]
    el, tol, _ = normalized_elimination(A, B, E, atol=atol, rtol=rtol, svd_E=svd_E)
    if el is None:
        raise ImpulsiveSystemError(
            f"sample_system(method={method!r}) needs an impulse-free (index <= 1) system: "
            "the algebraic block of sE - A is singular at the rank threshold "
            f"{tol:.3g}, so the state can contain impulses; if the transfer matrix is "
            "proper, remove the impulsive modes first (descriptor.minimal_realization), "
            "or use method='tustin', which is valid for any regular system"
        )
    r = el.r
    At, Bt, P = el.balanced()  # x = P w + F0 u
    F0 = el.F0
    Ct = C @ P
    Dt = D + C @ F0
    L = np.sqrt(el.s)[:, None] * el.V1.T  # w = L x
    beta = 1.0
    if method == "zoh":
        M = sla.expm(np.block([[At, Bt], [np.zeros((m, r + m))]]) * Ts)
        Phi, Bw, Dw = M[:r, :r], M[:r, r:], Dt
        shift = np.zeros((r, m))
    elif method == "foh":
        M = sla.expm(
            np.block(
                [
                    [At * Ts, Bt * Ts, np.zeros((r, m))],
                    [np.zeros((m, r + m)), np.eye(m)],
                    [np.zeros((m, r + 2 * m))],
                ]
            )
        )
        Phi, G1, G2 = M[:r, :r], M[:r, r : r + m], M[:r, r + m :]
        Bw, Dw, shift = G1 - G2 + Phi @ G2, Dt + Ct @ G2, G2
    else:  # impulse
        scale_d = np.linalg.norm(D, 1) + np.linalg.norm(C, 1) * np.linalg.norm(F0, 1)
        if np.linalg.norm(Dt, 1) > 100 * max(n, 1) * EPS * scale_d:
            raise ArgumentError(
                "sample_system(method='impulse') needs a strictly proper system (the "
                f"feedthrough of the impulse-free system is {np.linalg.norm(Dt, 1):.3g}, "
                "not 0): its impulse response contains a Dirac impulse"
            )
        Phi = sla.expm(At * Ts)
        Bw, Dw, shift = Phi @ Bt * Ts, Ts * (Ct @ Bt), Bt * Ts
        beta = 0.0
    # descriptor form in the original state: rows L (dynamic) and U2' (algebraic)
    U2 = U[:, r:]
    Ed = np.vstack([L, np.zeros((n - r, n))])
    Ad = np.vstack([Phi @ L, U2.T @ A])
    Bd = np.vstack([Bw, beta * (U2.T @ B)])
    Cd = C.copy()
    Dd = Dw - beta * (C @ F0)
    state_map = P @ shift  # x(k Ts) = x[k] + state_map u[k]   (impulse: x(k Ts+))
    # verification against the state-space discretization of the dynamic part
    rng_points = np.exp(1j * np.array([0.7, 1.9, 2.6])) * np.array([0.9, 1.1, 1.3])
    ref, _, _ = transfer_values(Phi, np.eye(r), Bw, Ct, Dw, rng_points)
    kappa = max(np.linalg.norm(M, 1) for M in (Ad, Ed, Bd, Cd) if M.size)
    _verify(method, (Ad, Ed, Bd, Cd, Dd), rng_points, ref, kappa)
    return (Ad, Bd, Cd, Dd, Ed), state_map


def _sampled_gbt(A, B, C, D, E, T, alpha, tol, what):
    """Generalized bilinear transformation of the pencil (see :func:`sample_system`)."""
    n, m = B.shape
    Ed = E - alpha * T * A
    Ad = E + (1.0 - alpha) * T * A
    if alpha == 0.0:
        return (Ad, T * B, C.copy(), D.copy(), Ed), False
    level = rank_tolerance(E, alpha * T * A)
    smin = float(sla.svdvals(Ed)[-1]) if n else 1.0
    if smin > level:
        W = np.linalg.solve(Ed, B)
        return (Ad, T * (E @ W), C.copy(), D + alpha * T * (C @ W), Ed), False
    # 1 / (alpha T) is an eigenvalue of sE - A: z = infinity, a non-causal result of
    # order 2n (state [w; z w]) reduced to minimal order afterwards
    Eh = np.block([[Ed, np.zeros((n, n))], [np.eye(n), np.zeros((n, n))]])
    Ah = np.block([[Ad, np.zeros((n, n))], [np.zeros((n, n)), np.eye(n)]])
    Bh = np.vstack([T * B, np.zeros((n, m))])
    Ch = np.hstack([(1.0 - alpha) * C, alpha * C])
    return (Ah, Bh, Ch, D.copy(), Eh), True


def _matched(sys, Ts, tol):
    """Pole-zero matching of a SISO system (see :func:`sample_system`)."""
    import control as ct

    from .realization import minimal_realization

    if sys.ninputs != 1 or sys.noutputs != 1:
        raise DimensionError(
            f"method='matched' is defined for SISO systems; this one is {sys.noutputs} x "
            f"{sys.ninputs} (sample each entry, or use 'zoh' / 'tustin')"
        )
    Gm = minimal_realization(sys)
    poles = Gm.poles()
    zeros = Gm.zeros() if Gm.nstates else np.zeros(0, dtype=complex)
    if Gm.nstates == 0:
        return ct.ss([], [], [], Gm.D, Ts), Gm
    # the number of poles at infinity minus that of zeros at infinity is the relative
    # degree; both map to z = -1
    excess = len(poles) - len(zeros)
    zd = list(np.exp(zeros * Ts)) + [-1.0] * max(excess, 0)
    pd = list(np.exp(poles * Ts)) + [-1.0] * max(-excess, 0)
    num = np.real_if_close(np.poly(zd)) if zd else np.ones(1)
    den = np.real_if_close(np.poly(pd)) if pd else np.ones(1)
    Hd = ct.tf(np.real(num), np.real(den), Ts)
    # gain matched at s = 0 (z = 1), or at the first real s0 = k / Ts that is neither a
    # pole nor a zero
    for k in range(0, 8):
        s0 = k / Ts
        g = complex(np.squeeze(Gm(s0, warn_infinite=False)))
        h = complex(np.squeeze(Hd(np.exp(s0 * Ts), warn_infinite=False)))
        if np.isfinite(g) and np.isfinite(h) and abs(h) > 0 and abs(g) > 0:
            return Hd * (g.real / h.real), Gm
    raise IllPosedError("method='matched': no real point to match the gain at")


def sample_system(
    sys,
    Ts,
    method="zoh",
    alpha=None,
    prewarp_frequency=None,
    *,
    name=None,
    copy_names=True,
    atol=None,
    rtol=None,
    **kwargs,
):
    """Discrete-time descriptor system from a continuous-time one, sampling time ``Ts``.

    Parameters
    ----------
    sys : DescriptorStateSpace
        Continuous-time system (a ``control.StateSpace`` or ``TransferFunction`` is
        converted).
    Ts : float
        Sampling time, > 0.
    method : str, optional
        ``"zoh"`` (default), ``"foh"``, ``"impulse"``, ``"tustin"`` (or ``"bilinear"``),
        ``"gbt"`` (with ``alpha``), ``"euler"``, ``"backward_diff"`` or ``"matched"``.
    alpha : float, optional
        Weight of the generalized bilinear transformation (``method="gbt"`` only).
    prewarp_frequency : float, optional
        Frequency (rad/s, in ``(0, pi / Ts)``) at which the Tustin result matches ``sys``
        exactly (``method="tustin"``, ``"bilinear"`` or ``"gbt"`` with ``alpha=0.5``).
    name : str, optional
        Name of the result (default: python-control's ``$sampled`` rule).
    copy_names : bool, optional
        Copy the signal names of ``sys`` (default True; the states are renamed when the
        order changes).
    atol, rtol : float, optional
        Rank tolerances (:mod:`descriptor.tolerance`) of the regularity and index
        decisions.
    **kwargs
        ``inputs``, ``outputs``, ``states``: signal names of the result.

    Returns
    -------
    DescriptorStateSpace
        Discrete-time system with ``dt = Ts``.

    Raises
    ------
    ArgumentError
        ``Ts <= 0``, an unknown method, ``alpha`` or ``prewarp_frequency`` out of range,
        ``"impulse"`` on a system with a feedthrough.
    TimebaseError
        ``sys`` is not a continuous-time system.
    ImpulsiveSystemError
        ``"zoh"``, ``"foh"`` or ``"impulse"`` on an impulsive (index >= 2) system.
    SingularPencilError
        The pencil is singular at the rank threshold.
    DimensionError
        ``"matched"`` on a MIMO system.
    IllPosedError
        The verification of the result failed (ill-conditioned data).

    Notes
    -----
    *zoh, foh, impulse.*  With the SVD ``E = U diag(S, 0) V^T`` and the algebraic block
    ``A22 = U2^T A V2`` nonsingular (index <= 1; otherwise ImpulsiveSystemError), the
    elimination ``x = P w + F0 u``, ``w' = A_w w + B_w u`` (orthogonal transformations
    and one solve with ``A22``, balanced by ``S^{1/2}``) is exact.  The dynamic part is
    discretized by one matrix exponential (Van Loan 1978) as ``scipy.signal.cont2discrete``
    does, ``w[k+1] = Phi w[k] + Gamma u[k]``, and written back in the original state with
    ``w = L x``, ``L = S^{1/2} V1^T``:

    .. math::

        \\begin{bmatrix} L \\\\ 0 \\end{bmatrix} x[k+1] =
        \\begin{bmatrix} \\Phi L \\\\ U_2^T A \\end{bmatrix} x[k] +
        \\begin{bmatrix} \\Gamma \\\\ U_2^T B \\end{bmatrix} u[k],

    so the algebraic equations ``U2^T (A x + B u) = 0`` hold at every sample.  For
    ``"zoh"`` the discrete state is the continuous state at the sampling instants,
    ``x[k] = x(k Ts)``: a consistent initial state maps across unchanged, and the step
    response at the instants ``k Ts`` equals the continuous one.  For ``"foh"``,
    ``x(k Ts) = x[k] + P Gamma_2 u[k]`` (the triangle-hold state shift of Franklin,
    Powell and Workman), for ``"impulse"`` (impulse invariance, strictly proper systems)
    ``x(k Ts^+) = x[k] + Ts P B_w u[k]``.

    *Tustin and the generalized bilinear transformation.*  ``s = (z - 1) / (T (alpha z
    + 1 - alpha))`` (``T = Ts``, or ``2 tan(w Ts / 2) / w`` with prewarping at ``w``)
    gives ``sE - A = (z E_d - A_d) / (T (alpha z + 1 - alpha))`` with
    ``E_d = E - alpha T A`` and ``A_d = E + (1 - alpha) T A``; with
    ``(alpha z + 1 - alpha) (z E_d - A_d)^{-1} = (z E_d - A_d)^{-1} E E_d^{-1} +
    alpha E_d^{-1}`` the result is ``(A_d, E_d, T E E_d^{-1} B, C, D + alpha T C E_d^{-1}
    B)``, equal to ``G((z - 1) / (T (alpha z + 1 - alpha)))`` at every ``z``.  No
    inverse of ``E`` is formed, so improper systems are handled: the infinite
    eigenvalues of ``sE - A`` go to ``z = (alpha - 1) / alpha``, i.e. ``z = -1`` for
    Tustin, and a PD controller ``Kp + Kd s`` becomes the causal
    ``Kp + Kd (2 / T) (z - 1) / (z + 1)``.  The result is non-causal (``E_d`` singular)
    only when ``1 / (alpha T)`` is a finite eigenvalue of ``sE - A`` (``z = infinity``;
    then a realization of order ``2 n`` is reduced by :func:`minimal_realization`), and
    always for ``"euler"`` (``alpha = 0``, ``E_d = E``) with singular ``E``.

    *matched.*  SISO only: the poles and zeros of a minimal realization map to
    ``exp(p Ts)``, ``exp(z Ts)``; the zeros (or poles, for an improper system) at
    infinity to ``z = -1``; the gain is matched at ``s = 0`` (or at the first real
    ``k / Ts`` that is neither a pole nor a zero).

    Every result is verified at three points against its reference (the state-space
    discretization of the dynamic part, or ``G`` at the mapped points) before it is
    returned.

    References
    ----------
    C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
    Automat. Control 23 (1978) 395-404.
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley 1998, ch. 6 (zoh, foh, matched, Tustin with prewarping).
    L. Dai, *Singular Control Systems*, LNCIS 118, Springer 1989 (the elimination of the
    algebraic variables of an impulse-free system).

    Examples
    --------
    A PD controller (improper) by Tustin: equal to ``G((2 / Ts)(z - 1) / (z + 1))``.

    >>> import numpy as np
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> K = ds.dss(2 + 0.5 * s)
    >>> Kd = ds.sample_system(K, 0.1, 'tustin')
    >>> z = 0.3 + 0.8j
    >>> bool(abs(Kd(z) - (2 + 0.5 * (2 / 0.1) * (z - 1) / (z + 1))) < 1e-12)
    True
    >>> Gd = ct.sample_system(ds.dss(1 / (s + 1)), 0.5)     # python-control calls sys.sample
    >>> bool(abs(Gd.dcgain() - 1) < 1e-12), Gd.dt
    (True, 0.5)
    """
    sys = as_descriptor(sys, "sample_system")
    Ts, alpha = _check_args(sys, Ts, method, alpha, prewarp_frequency)
    names, states = _names(sys, name, copy_names, dict(kwargs))
    A, B, C, D, E = (np.array(M, dtype=float) for M in sys._data())
    n = A.shape[0]
    # the threshold of the (time-normalized, with the default tolerance) pencil
    tol = rank_tolerance(time_scale(A, E, atol, rtol) * A, E, atol=atol, rtol=rtol)
    given = atol is not None or rtol is not None  # else regular by construction
    if given:  # an explicit tolerance: no time normalization, the data as given
        check_regular(A, E, tol, "sample_system")
    keep_states = True
    if n == 0:
        data = (A, B, C, D.copy(), E)
    elif method in ("zoh", "foh", "impulse"):
        data, _ = _sampled_index1(A, B, C, D, E, Ts, method, atol, rtol)
    elif method == "matched":
        Hd, _ = _matched(sys, Ts, tol)
        out = DescriptorStateSpace._from_arrays(*_ss_data(Hd), Ts, check_regular=False, names=names)
        return out
    else:
        T = Ts
        if prewarp_frequency is not None:
            w = float(prewarp_frequency)
            T = 2.0 * np.tan(w * Ts / 2.0) / w
        data, augmented = _sampled_gbt(A, B, C, D, E, T, alpha, tol, method)
        zs = np.exp(1j * np.array([0.7, 1.9, 2.6])) * np.array([0.9, 1.1, 1.3])
        svals = (zs - 1.0) / (T * (alpha * zs + 1.0 - alpha))
        ref, xn, yn = transfer_values(A, E, B, C, D, svals)
        Ad, Bd, Cd, Dd, Ed = data
        kappa = max(np.linalg.norm(M, 1) for M in (A, E, B, C) if M.size)
        _verify(method, (Ad, Ed, Bd, Cd, Dd), zs, ref, kappa)
        if augmented:
            from .realization import minimal_realization

            tmp = DescriptorStateSpace._from_arrays(*data, Ts, check_regular=False)
            data = minimal_realization(tmp)._data()
            keep_states = False
    if keep_states and copy_names and states is None:
        names["states"] = sys.state_labels
    if states is not None:
        names["states"] = states
    return DescriptorStateSpace._from_arrays(*data, Ts, check_regular=False, names=names)


def _ss_data(H):
    """``(A, B, C, D, E)`` of a proper discrete ``TransferFunction`` (E = I)."""
    import control as ct

    S = ct.ss(H)
    n = S.nstates
    return (
        np.asarray(S.A, float).reshape(n, n),
        np.asarray(S.B, float).reshape(n, -1),
        np.asarray(S.C, float).reshape(-1, n),
        np.asarray(S.D, float),
        np.eye(n),
    )
