"""QZ eigenvalues of a regular pencil ``sE - A`` and the LAPACK kernels behind them (private).

The finite eigenvalues of the pencil layer are the QZ eigenvalues of the regular finite part
that the staircase leaves (``E`` upper triangular and nonsingular), or of the whole pencil
when ``E`` is nonsingular.  ``scipy.linalg.lapack.dggev`` reduces ``E`` to triangular form
(QR), ``(A, E)`` to Hessenberg-triangular form (``dgghrd``, rotations) and runs the
single/double-shift QZ iteration (``dhgeqz``).  Two faster routes are taken here when they
apply:

* ``E`` already upper triangular: ``dgghrd`` and ``dhgeqz`` directly (the QR step and its
  application to ``A``, about a tenth of the flops, are skipped);
* a large pencil (order ``>= QZ3_FROM``): LAPACK's ``dggev3`` (blocked
  Hessenberg-triangular reduction ``dgghd3``, multishift QZ with aggressive early
  deflation, ``dlaqz0``; LAPACK 3.10 and later), from the OpenBLAS that scipy bundles,
  when it is there (scipy does not wrap ``dggev3``); otherwise the first route or
  ``dggev``.

All of them are backward stable QZ algorithms; the eigenvalues are ``(alphar + i alphai) /
beta``.  No eigenvalue is ever classified here: ``E`` is nonsingular by the rank decisions
of the caller.

References
----------
C. B. Moler and G. W. Stewart, "An algorithm for generalized matrix eigenvalue problems",
SIAM J. Numer. Anal. 10 (1973) 241-256 (QZ).
B. Kågström, D. Kressner, E. S. Quintana-Ortí and G. Quintana-Ortí, "Blocked algorithms
for the reduction to Hessenberg-triangular form revisited", BIT 48 (2008) 563-584
(``dgghd3``).
T. Steel and R. Vandebril, "Small-bulge multishift QZ algorithm with aggressive early
deflation", SIAM J. Matrix Anal. Appl. (2023) (``dlaqz0``, behind ``dggev3``).
"""

import ctypes
import glob
import os

import numpy as np

__all__ = ["lapack_routine", "hessenberg_triangular", "qz_eigenvalues", "QZ3_FROM"]

#: From this order on, the eigenvalues are computed by LAPACK ``dggev3`` when scipy's
#: bundled OpenBLAS provides it (measured, CPU time, one BLAS thread, on the finite parts
#: of ``benchmarks/bench_pencil.py``: 1.1 times ``dggev`` at order 353, 0.72 at 713).
QZ3_FROM = 500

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


_ROUTINES = {}


def _routine(name):
    if name not in _ROUTINES:
        if name == "dgghrd":
            args = (_CHR, _CHR, _INT, _INT, _INT, _DBL, _INT, _DBL, _INT, _DBL, _INT, _DBL, _INT)
        else:  # dhgeqz
            args = (_CHR, _CHR, _CHR, _INT, _INT, _INT, _DBL, _INT, _DBL, _INT, _DBL, _DBL)
            args += (_DBL, _DBL, _INT, _DBL, _INT, _DBL, _INT)
        _ROUTINES[name] = lapack_routine(name, *args, _INT)
    return _ROUTINES[name]


def _ref(k):
    return ctypes.byref(ctypes.c_int(k))


def hessenberg_triangular(H, T):
    """Hessenberg-triangular reduction of ``(H, T)`` in place (``T`` upper triangular;
    Fortran-ordered float arrays), no transformations accumulated (LAPACK ``dgghrd``).

    Its left rotations act on rows ``2..n`` only, so the first row is kept.
    """
    n = H.shape[0]
    dummy = np.zeros(1)
    info = ctypes.c_int(0)
    ld = _ref(max(n, 1))
    _routine("dgghrd")(
        b"N",
        b"N",
        _ref(n),
        _ref(1),
        _ref(n),
        H.ctypes.data_as(_DBL),
        ld,
        T.ctypes.data_as(_DBL),
        ld,
        dummy.ctypes.data_as(_DBL),
        _ref(1),
        dummy.ctypes.data_as(_DBL),
        _ref(1),
        ctypes.byref(info),
    )
    if info.value != 0:  # pragma: no cover - dgghrd only fails on bad arguments
        raise np.linalg.LinAlgError(f"LAPACK dgghrd failed (info={info.value})")


def _triangular(A, E):
    """``dgghrd`` + ``dhgeqz`` on copies of ``(A, E)``, ``E`` upper triangular."""
    n = A.shape[0]
    H = np.array(A, dtype=float, order="F")
    T = np.array(E, dtype=float, order="F")
    hessenberg_triangular(H, T)
    ar, ai, beta = np.zeros(n), np.zeros(n), np.zeros(n)
    dummy = np.zeros(1)
    work = np.zeros(max(n, 1))
    info = ctypes.c_int(0)
    ld = _ref(max(n, 1))
    _routine("dhgeqz")(
        b"E",
        b"N",
        b"N",
        _ref(n),
        _ref(1),
        _ref(n),
        H.ctypes.data_as(_DBL),
        ld,
        T.ctypes.data_as(_DBL),
        ld,
        ar.ctypes.data_as(_DBL),
        ai.ctypes.data_as(_DBL),
        beta.ctypes.data_as(_DBL),
        dummy.ctypes.data_as(_DBL),
        _ref(1),
        dummy.ctypes.data_as(_DBL),
        _ref(1),
        work.ctypes.data_as(_DBL),
        _ref(work.size),
        ctypes.byref(info),
    )
    return (ar, ai, beta) if info.value == 0 else None


_GGEV3 = []


def _dggev3():
    """``dggev3`` of scipy's bundled OpenBLAS (symbol ``scipy_dggev3_``, 32-bit integers)
    as a ctypes function, or None (another LAPACK, or one without it)."""
    if not _GGEV3:
        fn = None
        try:
            import scipy

            root = os.path.dirname(os.path.dirname(os.path.abspath(scipy.__file__)))
            pattern = os.path.join(root, "scipy.libs", "libscipy_openblas-*.so")
            for path in sorted(glob.glob(pattern)):
                lib = ctypes.CDLL(path)
                fn = getattr(lib, "scipy_dggev3_", None)
                if fn is not None:
                    fn.restype = None
                    fn.argtypes = [_CHR, _CHR, _INT, _DBL, _INT, _DBL, _INT, _DBL, _DBL, _DBL]
                    fn.argtypes += [_DBL, _INT, _DBL, _INT, _DBL, _INT, _INT, ctypes.c_size_t]
                    fn.argtypes += [ctypes.c_size_t]
                    break
        except (OSError, ImportError):  # pragma: no cover - no bundled OpenBLAS
            fn = None
        _GGEV3.append(fn)
    return _GGEV3[0]


def _ggev3(fn, A, E):
    """``dggev3`` on copies of ``(A, E)`` (eigenvalues only)."""
    n = A.shape[0]
    a = np.array(A, dtype=float, order="F")
    b = np.array(E, dtype=float, order="F")
    ar, ai, beta = np.zeros(n), np.zeros(n), np.zeros(n)
    dummy = np.zeros(1)
    info = ctypes.c_int(0)
    ld = _ref(max(n, 1))

    def call(work, lwork):
        fn(
            b"N",
            b"N",
            _ref(n),
            a.ctypes.data_as(_DBL),
            ld,
            b.ctypes.data_as(_DBL),
            ld,
            ar.ctypes.data_as(_DBL),
            ai.ctypes.data_as(_DBL),
            beta.ctypes.data_as(_DBL),
            dummy.ctypes.data_as(_DBL),
            _ref(1),
            dummy.ctypes.data_as(_DBL),
            _ref(1),
            work.ctypes.data_as(_DBL),
            _ref(lwork),
            ctypes.byref(info),
            1,
            1,
        )

    query = np.zeros(1)
    call(query, -1)
    if info.value != 0:  # pragma: no cover - a bad workspace query
        return None
    lwork = max(int(query[0]), 8 * n, 1)
    call(np.zeros(lwork), lwork)
    return (ar, ai, beta) if info.value == 0 else None


def qz_eigenvalues(A, E):
    """``(alphar, alphai, beta)`` of the regular pencil ``sE - A`` by the fastest route
    available (see the module notes), or None when none of them applies or converged
    (the caller then uses ``scipy.linalg.lapack.dggev``)."""
    n = A.shape[0]
    if n >= QZ3_FROM:
        fn = _dggev3()
        if fn is not None:
            out = _ggev3(fn, A, E)
            if out is not None:
                return out
    # a generic E shows a nonzero corner entry at once (no n x n temporary)
    if (n < 2 or E[n - 1, 0] == 0.0) and not np.tril(E, -1).any():
        return _triangular(A, E)
    return None
