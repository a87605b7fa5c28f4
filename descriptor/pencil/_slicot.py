"""Thin, checked wrappers of the SLICOT routines used by the pencil layer (private).

slycot's f2py wrappers need arrays with at least one row and one column even when the
corresponding dimension is zero, and report argument errors through exceptions of their own;
these wrappers pass correctly sized placeholders and map every failure to
:class:`descriptor.exceptions.SlycotError`.
"""

import warnings

import numpy as np

from ..exceptions import SlycotError

__all__ = [
    "ag08bd",
    "tg01ad",
    "sb02md",
    "sg02ad",
    "sg03ad",
    "sb03od",
    "sg03bd",
    "tb01pd",
    "SlicotFailure",
]


def _slycot():
    try:
        import slycot
    except ImportError as exc:  # pragma: no cover - slycot is a hard dependency
        raise SlycotError(f"slycot is required for this function: {exc}") from None
    return slycot


def _padded(M, rows, cols):
    """``M`` (``rows x cols``) inside a Fortran-ordered array of at least 1 x 1."""
    out = np.zeros((max(rows, 1), max(cols, 1)), order="F")
    if rows and cols:
        out[:rows, :cols] = M
    return out


def ag08bd(A, E, B=None, C=None, D=None, *, tol=0.0, equil=False):
    """Kronecker structure of the system pencil ``[[A - lambda E, B], [C, D]]`` by SLICOT
    AG08BD.

    Without ``B``, ``C``, ``D`` (``m = p = 0``) the system pencil is the pencil
    ``A - lambda E`` itself (``B``, ``C``, ``D`` are not referenced, but slycot's wrapper
    still needs 1 x 1 placeholders).

    Parameters
    ----------
    A, E : (l, n) ndarray
    B : (l, m) ndarray, optional
    C : (p, n) ndarray, optional
    D : (p, m) ndarray, optional
        Given together (``m = p = 0`` when omitted).
    tol : float, optional
        AG08BD's relative rank tolerance, in ``[0, 1)``.
    equil : bool, optional
        Let AG08BD balance the system pencil first (``EQUIL = 'S'``).

    Returns
    -------
    dict
        ``Af``, ``Ef`` (the regular pencil carrying the finite eigenvalues), ``nrank``,
        ``niz`` (number of infinite Smith zeros), ``infz`` (``infz[i-1]`` = number of infinite
        elementary divisors of degree ``i`` in the Smith form), ``kronr``, ``kronl`` (right
        and left Kronecker indices), ``infe`` (orders of the Jordan blocks at infinity, i.e.
        of the infinite elementary divisors of the pencil).

    Raises
    ------
    SlycotError
        If the arguments are inconsistent or AG08BD reports an error.
    """
    slycot = _slycot()
    l, n = A.shape
    if not 0.0 <= tol < 1.0:
        raise SlycotError(f"AG08BD needs a relative tolerance in [0, 1), got {tol!r}")
    if B is None:
        m = p = 0
        B, C, D = np.zeros((l, 0)), np.zeros((0, n)), np.zeros((0, 0))
    else:
        m, p = B.shape[1], C.shape[0]
        if B.shape[0] != l or C.shape[1] != n or D.shape != (p, m):
            raise SlycotError(
                f"AG08BD: inconsistent system pencil, A {A.shape}, B {B.shape}, C {C.shape}, "
                f"D {D.shape}"
            )
    what = f"a {l}x{n} pencil" if m == p == 0 else f"a system pencil with {l}x{n} A"
    try:
        Af, Ef, nrank, niz, infz, kronr, infe, kronl = slycot.ag08bd(
            l,
            n,
            m,
            p,
            _padded(A, l, n),
            _padded(E, l, n),
            _padded(B, l, m),
            _padded(C, p, n),
            _padded(D, p, m),
            equil="S" if equil else "N",
            tol=float(tol),
        )
    except Exception as exc:  # slycot raises its own exception types (and ValueError)
        raise SlycotError(f"SLICOT AG08BD failed on {what}: {exc}") from None
    return {
        "Af": np.array(Af, dtype=float),
        "Ef": np.array(Ef, dtype=float),
        "nrank": int(nrank),
        "niz": int(niz),
        "infz": tuple(int(k) for k in infz),
        "kronr": tuple(int(k) for k in kronr),
        "kronl": tuple(int(k) for k in kronl),
        "infe": tuple(int(k) for k in infe),
    }


def tg01ad(A, E, B, C, thresh=0.0):
    """Balance ``(A - lambda E, B, C)`` by SLICOT TG01AD.

    ``B`` (``l x m``) and ``C`` (``p x n``) may have zero columns / rows; the ``job`` of
    TG01AD follows from which of them are present.  Returns ``(A, E, B, C, lscale, rscale)``
    with ``A_out = diag(lscale) A diag(rscale)`` and so on.
    """
    slycot = _slycot()
    l, n = A.shape
    m = B.shape[1]
    p = C.shape[0]
    job = {(True, True): "A", (True, False): "B", (False, True): "C", (False, False): "N"}[
        (m > 0, p > 0)
    ]
    if l == 0 or n == 0:
        return A.copy(), E.copy(), B.copy(), C.copy(), np.ones(l), np.ones(n)
    try:
        Ab, Eb, Bb, Cb, lscale, rscale = slycot.tg01ad(
            l,
            n,
            m,
            p,
            _padded(A, l, n),
            _padded(E, l, n),
            _padded(B, l, m),
            _padded(C, p, n),
            thresh=float(thresh),
            job=job,
        )
    except Exception as exc:
        raise SlycotError(f"SLICOT TG01AD failed on a {l}x{n} pencil: {exc}") from None
    return (
        np.array(Ab[:l, :n], dtype=float),
        np.array(Eb[:l, :n], dtype=float),
        np.array(Bb[:l, :m], dtype=float),
        np.array(Cb[:p, :n], dtype=float),
        np.array(lscale[:l], dtype=float),
        np.array(rscale[:n], dtype=float),
    )


def _strict(routine, call, what):
    """Run ``call()``; a slycot exception or result warning becomes a SlycotError."""
    from slycot.exceptions import SlycotResultWarning

    with warnings.catch_warnings():
        warnings.simplefilter("error", category=SlycotResultWarning)
        try:
            return call()
        except Exception as exc:
            raise SlycotError(f"SLICOT {routine} failed on {what}: {exc}") from None


def sb02md(A, B, Q, R):
    """Stabilizing solution ``X`` of ``A'X + XA - XBR^{-1}B'X + Q = 0`` by SLICOT SB02MT +
    SB02MD (Hamiltonian Schur method, python-control's path for ``lqr(A, B, Q, R)``)."""
    slycot = _slycot()
    n, m = B.shape
    what = f"a CARE of order {n} with {m} inputs"

    def call():
        G = slycot.sb02mt(n, m, B.copy(), R.copy())[-1]
        return slycot.sb02md(n, A.copy(), G, Q.copy(), "C", sort="S")[0]

    return np.asarray(_strict("SB02MD", call, what), dtype=float)


def sg02ad(A, E, B, Q, R, N, *, discrete):
    """Stabilizing solution ``X`` of the generalized continuous (``discrete=False``)
    or discrete Riccati equation with cross term ``N`` and nonsingular ``E`` by SLICOT
    SG02AD (generalized Schur method on the extended pencil)."""
    slycot = _slycot()
    n, m = B.shape
    zero_N = not np.any(N)
    what = f"a {'discrete' if discrete else 'continuous'} Riccati equation of order {n}"

    def call():
        out = slycot.sg02ad(
            "D" if discrete else "C",
            "B",
            "N",
            "U",
            "Z" if zero_N else "N",
            "N",
            "S",
            "R",
            n,
            m,
            0,
            A.copy(),
            E.copy(),
            B.copy(),
            Q.copy(),
            R.copy(),
            N.copy(),
        )
        return out[1]

    return np.asarray(_strict("SG02AD", call, what), dtype=float)


class SlicotFailure(SlycotError):
    """A SLICOT routine's error (``info`` set) or result warning (``warning`` True), for the
    callers that map particular ``info`` values to errors of their own."""

    def __init__(self, message, *, info=None, warning=False):
        super().__init__(message)
        self.info = info
        self.warning = warning


def _raw(routine, *args):
    """``slycot.<routine>(*args)`` with its exceptions and result warnings as
    :class:`SlicotFailure`."""
    slycot = _slycot()
    from slycot.exceptions import SlycotError as _SlycotLibraryError

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return getattr(slycot, routine)(*args)
        except _SlycotLibraryError as exc:
            raise SlicotFailure(
                f"SLICOT {routine.upper()} failed: {exc}", info=getattr(exc, "info", None)
            ) from None
        except Warning as exc:
            raise SlicotFailure(f"SLICOT {routine.upper()}: {exc}", warning=True) from None


def sg03ad(*args):
    """SLICOT SG03AD (generalized Lyapunov equation, Bartels-Stewart), slycot's arguments."""
    return _raw("sg03ad", *args)


def sb03od(*args):
    """SLICOT SB03OD (Cholesky factor of a Lyapunov solution), slycot's arguments."""
    return _raw("sb03od", *args)


def sg03bd(*args):
    """SLICOT SG03BD (Cholesky factor of a generalized Lyapunov solution), slycot's
    arguments."""
    return _raw("sg03bd", *args)


def tb01pd(A, B, C, *, job="M", tol=0.0):
    """Controllable (``job="C"``), observable (``"O"``) or minimal (``"M"``) part of the
    state-space triple ``(A, B, C)`` by SLICOT TB01PD, without balancing.

    TB01PD decides each rank by a QR factorization with column pivoting and incremental
    condition estimation (SLICOT MB03OY): a column is kept when the estimated smallest
    singular value of the triangular factor is at least ``tol`` times the Frobenius norm
    of ``B`` (first step) or of ``A`` (later steps) and at least ``tol`` times its
    estimated largest one.  The result is in staircase form with exact zeros: for
    ``job="C"``, ``Br`` has nonzero rows only in its first block and ``Ar`` is block upper
    Hessenberg; for ``"O"`` and ``"M"`` the pertransposed form (``Cr`` nonzero only in
    its last block columns).

    Parameters
    ----------
    A : (n, n) ndarray
    B : (n, m) ndarray
    C : (p, n) ndarray
    job : {"M", "C", "O"}, optional
    tol : float, optional
        TB01PD's relative tolerance, in ``[0, 1]`` (0: its default ``n^2 eps``).

    Returns
    -------
    Ar, Br, Cr : ndarray
        The reduced triple, of order ``nr``.

    Raises
    ------
    SlycotError
        If the arguments are inconsistent or TB01PD reports an error.
    """
    slycot = _slycot()
    A, B, C = (np.asarray(M, dtype=float) for M in (A, B, C))
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise SlycotError(f"TB01PD needs a square A, got shape {A.shape}")
    n = A.shape[0]
    if B.ndim != 2 or C.ndim != 2 or B.shape[0] != n or C.shape[1] != n:
        raise SlycotError(f"TB01PD: inconsistent triple, A {A.shape}, B {B.shape}, C {C.shape}")
    if job not in ("M", "C", "O"):
        raise SlycotError(f"TB01PD: job must be 'M', 'C' or 'O', got {job!r}")
    tol = float(tol)
    if not 0.0 <= tol <= 1.0:
        raise SlycotError(f"TB01PD needs a relative tolerance in [0, 1], got {tol!r}")
    m, p = B.shape[1], C.shape[0]
    if n == 0:
        return A.copy(), B.copy(), C.copy()
    w = max(m, p, 1)  # TB01PD's B is n x max(m, p), its C max(m, p) x n
    Bw, Cw = np.zeros((n, w), order="F"), np.zeros((w, n), order="F")
    Bw[:, :m], Cw[:p] = B, C
    try:
        Ar, Br, Cr, nr = slycot.tb01pd(
            n,
            m,
            p,
            np.asfortranarray(A),
            Bw,
            Cw,
            job=job,
            equil="N",
            tol=tol,
        )
    except Exception as exc:  # slycot raises its own exception types (and ValueError)
        raise SlycotError(f"SLICOT TB01PD failed on a system of order {n}: {exc}") from None
    nr = int(nr)
    if not 0 <= nr <= n:  # pragma: no cover - a broken wrapper
        raise SlycotError(f"SLICOT TB01PD returned the order {nr} for a system of order {n}")
    return (
        np.array(Ar[:nr, :nr], dtype=float),
        np.array(Br[:nr, :m], dtype=float),
        np.array(Cr[:p, :nr], dtype=float),
    )
