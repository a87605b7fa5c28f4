"""QZ eigenvalues of a regular pencil ``sE - A`` and the LAPACK kernels behind them (private).

The finite eigenvalues of the pencil layer are the QZ eigenvalues of the regular finite part
that the staircase leaves (``E`` upper triangular and nonsingular), or of the whole pencil
when ``E`` is nonsingular.  ``scipy.linalg.lapack.dggev`` (and ``dggev3``) reduce ``E`` to
triangular form by a QR factorization applied to ``A`` (about ``2 n^3`` flops wasted on a
triangular ``E``), ``(A, E)`` to Hessenberg-triangular form and run the QZ iteration.  Here:

* an ``E`` that is not upper triangular is factored first (``geqrf``, ``ormqr``);
* the Hessenberg-triangular reduction is ``dgghrd`` (Givens rotations; without ``Q`` and
  ``Z`` it is faster than the blocked ``dgghd3`` up to order ``HD3_FROM``), and the
  blocked ``dgghd3`` from it;
* the QZ iteration is ``dhgeqz`` (single/double shift) below order ``AED_FROM`` and, from
  it, ``dlaqz0`` (multishift with aggressive early deflation, LAPACK 3.10 and later, the
  iteration inside ``dggev3``), taken from the OpenBLAS that scipy bundles since scipy
  does not wrap it; without that library ``dhgeqz`` is used at every order.

All of them are backward stable QZ algorithms; the eigenvalues are ``(alphar + i alphai) /
beta``.  No eigenvalue is ever classified here: ``E`` is nonsingular by the rank decisions
of the caller.

References
----------
C. B. Moler and G. W. Stewart, "An algorithm for generalized matrix eigenvalue problems",
SIAM J. Numer. Anal. 10 (1973) 241-256 (QZ).
T. Steel and R. Vandebril, "Small-bulge multishift QZ algorithm with aggressive early
deflation", SIAM J. Matrix Anal. Appl. (2023) (``dlaqz0``).
"""

import ctypes
import glob
import math
import os

import numpy as np
from scipy.linalg.lapack import dgeqrf, dormqr

__all__ = ["lapack_routine", "hessenberg_triangular", "qz_eigenvalues", "AED_FROM", "HD3_FROM"]

#: From this order on, the QZ iteration is ``dlaqz0`` when scipy's bundled OpenBLAS
#: provides it (measured after ``dgghrd``, one BLAS thread, on the finite parts of the
#: structured pencils of ``benchmarks/bench_pencil.py``: 1.36 times the time of ``dhgeqz``
#: at order 173, 0.92 at 353, 0.79 at 713).
AED_FROM = 300

#: The range of magnitudes of the largest entry of ``A`` and of ``E`` that the unscaled
#: routes accept (LAPACK ``dggev``'s: ``sqrt(safe minimum) / eps`` and its inverse).
SMLNUM = math.sqrt(np.finfo(float).tiny) / np.finfo(float).eps
BIGNUM = 1.0 / SMLNUM

#: From this order on, the Hessenberg-triangular reduction is the blocked ``dgghd3`` when
#: scipy's bundled OpenBLAS provides it: below, ``dgghrd`` (Givens rotations) is faster
#: without ``Q`` and ``Z`` (measured, one BLAS thread, ``E`` triangular: ``dgghd3`` takes
#: 1.09 times the time of ``dgghrd`` at order 700, 1.22 at 850, 0.60 at 1000 and 0.62 at
#: 1600, where the two matrices no longer fit in the cache and the rotations become
#: memory-bound).
HD3_FROM = 925

_INT = ctypes.POINTER(ctypes.c_int)
_DBL = ctypes.POINTER(ctypes.c_double)
_CHR = ctypes.c_char_p


def lapack_routine(name, *argtypes):
    """The LAPACK routine ``name`` of scipy's LAPACK (from ``scipy.linalg.cython_lapack``)
    as a ctypes function with the given argument types."""
    from scipy.linalg import cython_lapack

    capsule = cython_lapack.__pyx_capi__[name]
    get_name = ctypes.pythonapi.PyCapsule_GetName
    get_name.restype, get_name.argtypes = ctypes.c_char_p, [ctypes.py_object]
    get_pointer = ctypes.pythonapi.PyCapsule_GetPointer
    get_pointer.restype = ctypes.c_void_p
    get_pointer.argtypes = [ctypes.py_object, ctypes.c_char_p]
    return ctypes.CFUNCTYPE(None, *argtypes)(get_pointer(capsule, get_name(capsule)))


#: ctypes argument types of the blocks the QZ routines share: ``N, ILO, IHI, H, LDH, T,
#: LDT`` (the whole pencil), ``ALPHAR, ALPHAI, BETA``, ``Q, LDQ, Z, LDZ`` (no vectors
#: accumulated here) and ``WORK, LWORK``.
_PENCIL = (_INT, _INT, _INT, _DBL, _INT, _DBL, _INT)
_VALUES = (_DBL, _DBL, _DBL)
_VECTORS = (_DBL, _INT, _DBL, _INT)
_WORK = (_DBL, _INT)

_ROUTINES = {}


def _routine(name):
    """``dgghrd`` or ``dhgeqz`` of scipy's LAPACK as a ctypes function."""
    if name not in _ROUTINES:
        if name == "dgghrd":
            args = (_CHR, _CHR, *_PENCIL, *_VECTORS)
        else:  # dhgeqz
            args = (_CHR, _CHR, _CHR, *_PENCIL, *_VALUES, *_VECTORS, *_WORK)
        _ROUTINES[name] = lapack_routine(name, *args, _INT)
    return _ROUTINES[name]


def _ref(k):
    return ctypes.byref(ctypes.c_int(k))


def _pencil_arguments(H, T):
    """``n, ilo = 1, ihi = n, H, ldh, T, ldt`` of a LAPACK call on the whole pencil."""
    n = H.shape[0]
    ld = _ref(max(n, 1))
    return (_ref(n), _ref(1), _ref(n), H.ctypes.data_as(_DBL), ld, T.ctypes.data_as(_DBL), ld)


def _no_vectors():
    """``Q, ldq, Z, ldz`` of a LAPACK call that accumulates no transformations."""
    dummy = np.zeros(1)
    return (dummy.ctypes.data_as(_DBL), _ref(1), dummy.ctypes.data_as(_DBL), _ref(1))


def _value_arguments(n):
    """``(alphar, alphai, beta)`` arrays of order ``n`` and their ctypes pointers."""
    values = (np.zeros(n), np.zeros(n), np.zeros(n))
    return values, tuple(v.ctypes.data_as(_DBL) for v in values)


def hessenberg_triangular(H, T):
    """Hessenberg-triangular reduction of ``(H, T)`` in place (``T`` upper triangular;
    Fortran-ordered float arrays), no transformations accumulated (LAPACK ``dgghrd``).

    Its left rotations act on rows ``2..n`` only, so the first row is kept.
    """
    info = ctypes.c_int(0)
    _routine("dgghrd")(b"N", b"N", *_pencil_arguments(H, T), *_no_vectors(), ctypes.byref(info))
    if info.value != 0:  # pragma: no cover - dgghrd only fails on bad arguments
        raise np.linalg.LinAlgError(f"LAPACK dgghrd failed (info={info.value})")


def _hessenberg_qz(H, T):
    """``dhgeqz`` (eigenvalues only) on the Hessenberg-triangular ``(H, T)`` in place."""
    n = H.shape[0]
    values, pointers = _value_arguments(n)
    work = np.zeros(max(n, 1))
    info = ctypes.c_int(0)
    pencil, vectors = _pencil_arguments(H, T), _no_vectors()
    workspace = (work.ctypes.data_as(_DBL), _ref(work.size))
    _routine("dhgeqz")(
        b"E", b"N", b"N", *pencil, *pointers, *vectors, *workspace, ctypes.byref(info)
    )
    return values if info.value == 0 else None


_OPENBLAS = {}


def _openblas(symbol, argtypes):
    """The routine ``symbol`` of the OpenBLAS that scipy bundles, as a ctypes function
    with the given argument types, or None (another LAPACK, or one without it)."""
    if symbol not in _OPENBLAS:
        fn = None
        try:
            import scipy

            root = os.path.dirname(os.path.dirname(os.path.abspath(scipy.__file__)))
            pattern = os.path.join(root, "scipy.libs", "libscipy_openblas-*.so")
            for path in sorted(glob.glob(pattern)):
                fn = getattr(ctypes.CDLL(path), symbol, None)
                if fn is not None:
                    fn.restype = None
                    fn.argtypes = list(argtypes)
                    break
        except (OSError, ImportError):  # pragma: no cover - no bundled OpenBLAS
            fn = None
        _OPENBLAS[symbol] = fn
    return _OPENBLAS[symbol]


def _dlaqz0():
    """LAPACK ``dlaqz0`` (the multishift QZ iteration with aggressive early deflation
    behind ``dggev3``; LAPACK 3.10 and later) of scipy's OpenBLAS, under its prefixed or
    (as in the builds seen, where the prefixing missed it) its plain Fortran name, or
    None."""
    args = [_CHR, _CHR, _CHR, *_PENCIL, *_VALUES, *_VECTORS, *_WORK, _INT, _INT]
    args += [ctypes.c_size_t] * 3
    return _openblas("scipy_dlaqz0_", args) or _openblas("dlaqz0_", args)


def _dgghd3():
    """LAPACK ``dgghd3`` (blocked Hessenberg-triangular reduction), exported by scipy's
    OpenBLAS as ``scipy_dgghd3_``, or None."""
    args = [_CHR, _CHR, *_PENCIL, *_VECTORS, *_WORK, _INT]
    return _openblas("scipy_dgghd3_", args + [ctypes.c_size_t] * 2)


def _with_workspace(call, info, minimum=1):
    """``call(work, lwork)`` after its workspace query; True when LAPACK succeeded."""
    query = np.zeros(1)
    call(query, -1)
    if info.value != 0:  # pragma: no cover - a bad workspace query
        return False
    lwork = max(int(query[0]), minimum, 1)
    call(np.zeros(lwork), lwork)
    return info.value == 0


def _blocked_hessenberg_triangular(fn, H, T):
    """``dgghd3`` on ``(H, T)`` in place (no transformations accumulated); False when it
    fails (the caller then returns None, and ``dggev`` is used)."""
    info = ctypes.c_int(0)
    pencil, vectors = _pencil_arguments(H, T), _no_vectors()

    def call(work, lwork):
        args = (work.ctypes.data_as(_DBL), _ref(lwork), ctypes.byref(info))
        fn(b"N", b"N", *pencil, *vectors, *args, 1, 1)

    return _with_workspace(call, info)


def _aed(fn, H, T):
    """``dlaqz0`` (eigenvalues only) on the Hessenberg-triangular ``(H, T)`` in place."""
    n = H.shape[0]
    values, pointers = _value_arguments(n)
    info = ctypes.c_int(0)
    pencil, vectors = _pencil_arguments(H, T), _no_vectors()

    def call(work, lwork):
        args = (work.ctypes.data_as(_DBL), _ref(lwork), _ref(0), ctypes.byref(info))
        fn(b"E", b"N", b"N", *pencil, *pointers, *vectors, *args, 1, 1, 1)

    return values if _with_workspace(call, info, n) else None


def _triangularize(A, E):
    """``(Q' A, R)`` with ``E = Q R`` (LAPACK ``geqrf``, ``ormqr``): the same pencil up to
    an orthogonal equivalence, with ``R`` upper triangular (Fortran-ordered copies)."""
    n = A.shape[0]
    qr, tau, _, info = dgeqrf(E)
    if info != 0:  # pragma: no cover - geqrf only fails on bad arguments
        return None
    H = dormqr("L", "T", qr, tau, np.array(A, dtype=float, order="F"), max(1, 64 * n))[0]
    return np.asfortranarray(H), np.asfortranarray(np.triu(qr))


def qz_eigenvalues(A, E):
    """``(alphar, alphai, beta)`` of the regular pencil ``sE - A`` (``E`` upper triangular
    or not), or None when the QZ iteration did not converge (the caller then uses
    ``scipy.linalg.lapack.dggev``).

    ``E`` not upper triangular is first triangularized (QR); then ``dgghrd`` (``dgghd3``
    from order ``HD3_FROM``) and, from order ``AED_FROM``, ``dlaqz0``, otherwise
    ``dhgeqz`` (the blocked routines when scipy's OpenBLAS provides them).
    """
    n = A.shape[0]
    # dgghrd, dhgeqz and dlaqz0 do not scale their data, as dggev does: entries of
    # magnitude outside [SMLNUM, BIGNUM] go to dggev (measured: relative errors 1e-3 for
    # data of 1e-305 on this route, 4e-15 through dggev)
    for M in (A, E):
        big = float(np.max(np.abs(M))) if M.size else 1.0
        if not SMLNUM <= big <= BIGNUM:
            return None
    # a generic E shows a nonzero corner entry at once (no n x n temporary)
    if (n < 2 or E[n - 1, 0] == 0.0) and not np.tril(E, -1).any():
        H = np.array(A, dtype=float, order="F")
        T = np.array(E, dtype=float, order="F")
    else:
        out = _triangularize(A, E)
        if out is None:  # pragma: no cover
            return None
        H, T = out
    fn = _dgghd3() if n >= HD3_FROM else None
    if fn is None:
        hessenberg_triangular(H, T)
    elif not _blocked_hessenberg_triangular(fn, H, T):  # pragma: no cover - bad arguments
        return None
    if n >= AED_FROM:
        fn = _dlaqz0()
        if fn is not None:
            return _aed(fn, H, T)
    return _hessenberg_qz(H, T)
