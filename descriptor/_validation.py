"""Input validation shared by the whole package (typed errors, never deep tracebacks)."""

import numbers

import numpy as np

from .exceptions import ArgumentError, ComplexDataError, DimensionError, NonFiniteError

__all__ = [
    "as_matrix",
    "as_square_pencil",
    "as_pencil",
    "is_scalar",
    "nonnegative_number",
    "is_empty",
    "system_data",
]


def as_matrix(value, name, *, shape=None, allow_complex=False):
    """Return ``value`` as a 2-D float (or complex) array after checking it.

    Parameters
    ----------
    value : array_like
        Matrix data; a scalar becomes 1x1, a 1-D sequence a single row.
    name : str
        Name used in error messages (``"A"``, ``"E"``, ...).
    shape : tuple of (int or None), optional
        Required shape; ``None`` entries are free.
    allow_complex : bool, optional
        Accept complex data (default False).

    Raises
    ------
    ComplexDataError, NonFiniteError, DimensionError, ArgumentError
    """
    try:
        arr = np.array(value)
    except Exception as exc:  # pragma: no cover - exotic inputs
        raise ArgumentError(f"{name} cannot be converted to an array: {exc}") from None
    if arr.dtype == object or arr.dtype.kind in "USV":
        try:
            arr = arr.astype(complex if allow_complex else float)
        except (TypeError, ValueError):
            raise ArgumentError(f"{name} must be a numeric matrix, got {value!r}") from None
    if arr.dtype.kind == "c":
        if not allow_complex:
            if np.any(arr.imag != 0):
                raise ComplexDataError(f"{name} has complex entries; real data are required")
            arr = arr.real
    elif arr.dtype.kind not in "biuf":
        raise ArgumentError(f"{name} must be a numeric matrix, got dtype {arr.dtype}")
    arr = arr.astype(complex if arr.dtype.kind == "c" else float)
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(1, -1)
    elif arr.ndim > 2:
        raise DimensionError(f"{name} must be a matrix (2-D), got an array of shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    if shape is not None:
        for k, (want, got) in enumerate(zip(shape, arr.shape, strict=True)):
            if want is not None and want != got:
                what = "rows" if k == 0 else "columns"
                raise DimensionError(
                    f"{name} must have {want} {what}, got shape {arr.shape} "
                    f"(expected {tuple('*' if s is None else s for s in shape)})"
                )
    return arr


def as_pencil(A, E):
    """Validate the pencil ``sE - A``: same shape, real, finite. Returns float arrays."""
    A = as_matrix(A, "A")
    E = as_matrix(E, "E")
    if A.shape != E.shape:
        raise DimensionError(f"A and E must have the same shape, got {A.shape} and {E.shape}")
    return A, E


def as_square_pencil(A, E):
    """Validate a square pencil ``sE - A``."""
    A, E = as_pencil(A, E)
    if A.shape[0] != A.shape[1]:
        raise DimensionError(f"the pencil must be square, got shape {A.shape}")
    return A, E


def is_scalar(value):
    """True for a Python or NumPy real/complex scalar (not a 0-d array of objects)."""
    return isinstance(value, numbers.Number) or (np.ndim(value) == 0 and np.isscalar(value))


def nonnegative_number(value, name):
    """``float(value)``, or ArgumentError naming ``name`` unless it is a finite number >= 0."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a number >= 0, got {value!r}") from None
    if not np.isfinite(x) or x < 0:
        raise ArgumentError(f"{name} must be a finite number >= 0, got {value!r}")
    return x


def is_empty(M):
    try:
        return np.size(M) == 0
    except (ValueError, TypeError):  # ragged data: let as_matrix raise the typed error
        return False


def system_data(A, B, C, D, E):
    """Validate ``A, B, C, D, E`` and return float arrays of consistent shapes."""
    if E is None:
        raise ArgumentError("E is required: dss(A, B, C, D, E); for E = I pass numpy.eye(n)")
    if np.ndim(E) == 0:
        raise ArgumentError(
            f"E must be an n x n matrix, got the scalar {E!r}.  The 5th positional argument "
            "of dss is E (MATLAB's dss(A, B, C, D, E) order), not the sampling time of "
            "python-control's ss(A, B, C, D, dt): pass the timebase by keyword, "
            "dss(A, B, C, D, E, dt=...); for a one-state system write E as [[e]]"
        )

    A = np.zeros((0, 0)) if is_empty(A) else as_matrix(A, "A")
    n = A.shape[0]
    if A.shape != (n, n):
        raise DimensionError(f"A must be square (n x n), got shape {A.shape}")
    E = np.zeros((0, 0)) if (n == 0 and is_empty(E)) else as_matrix(E, "E")
    if E.shape != (n, n):
        raise DimensionError(f"E must have the shape of A, ({n}, {n}), got shape {E.shape}")

    def oriented(M, name, column):
        try:
            arr = np.asarray(M)
        except (ValueError, TypeError):
            return as_matrix(M, name)  # raises the typed error
        if arr.ndim == 1 and arr.size == n:
            M = np.reshape(arr, (n, 1) if column else (1, n))
        return as_matrix(M, name)

    if n == 0:
        D = as_matrix(D, "D")
        for M, name in ((B, "B"), (C, "C")):
            if not is_empty(M):
                raise DimensionError(f"{name} must be empty for a system without states (A)")
        p, m = D.shape
        return A, np.zeros((0, m)), np.zeros((p, 0)), D, E

    B = oriented(B, "B", column=True)
    if B.shape[0] != n:
        raise DimensionError(f"B must have {n} rows (n x m), got shape {B.shape}")
    C = oriented(C, "C", column=False)
    if C.shape[1] != n:
        raise DimensionError(f"C must have {n} columns (p x n), got shape {C.shape}")
    m, p = B.shape[1], C.shape[0]
    if is_scalar(D) and D == 0:
        D = np.zeros((p, m))
    D = as_matrix(D, "D")
    if D.shape != (p, m):
        raise DimensionError(
            f"D must have shape (p, m) = ({p}, {m}) (p rows of C, m columns of B), "
            f"got shape {D.shape}"
        )
    return A, B, C, D, E
