"""Model files and built-in example models.

A model file holds the matrices of ``E x' = A x + B u, y = C x + D u`` under the names

==========  =========================================================================
name        content
==========  =========================================================================
``A``       ``n x n`` (required)
``B``       ``n x m`` (required)
``C``       ``p x n`` (required)
``D``       ``p x m`` (optional, default 0)
``E``       ``n x n`` (optional, default the identity)
``dt``      timebase (optional, default 0 = continuous time): a positive sampling
            time, or -1 (MATLAB's convention; ``true`` in JSON) for discrete time with
            an unspecified sampling time
``name``    system name (optional)
==========  =========================================================================

in one of three formats, chosen by the extension:

``.npz``
    NumPy archive (``numpy.savez``), read with ``numpy.load(allow_pickle=False)``.
``.mat``
    MATLAB file (levels 4 and 5 / v7, ``scipy.io.loadmat``; v7.3 HDF5 files are not
    supported), e.g. written by ``save('model.mat', 'A', 'B', 'C', 'D', 'E')``.
``.json``
    ``{"A": [[...], ...], "B": ..., "C": ..., "D": ..., "E": ..., "dt": 0, "name": "..."}``.

Loading never unpickles anything.  Any other name in the file is refused, so that a typo
(``"e"`` for ``"E"``) cannot silently give ``E = I``.  Every problem (unreadable file,
unknown extension, missing or malformed matrix, NaN, singular pencil) raises
:class:`~descriptor.exceptions.ModelFileError` with a one-line message that starts with
the file name.

The built-in examples (:func:`list_examples`, :func:`load_example`) let a new user try the
analysis without a file.
"""

import json
import math
import os
import zipfile

import numpy as np

from .exceptions import DescriptorError, ModelFileError

__all__ = [
    "load_model",
    "load_model_matrices",
    "save_model",
    "list_examples",
    "load_example",
    "MODEL_KEYS",
]

#: The names a model file may contain.
MODEL_KEYS = ("A", "B", "C", "D", "E", "dt", "name")
_REQUIRED = ("A", "B", "C")
_FORMATS = (".npz", ".mat", ".json")
_MAT_META = ("__header__", "__version__", "__globals__")


def _format_of(path):
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in _FORMATS:
        raise ModelFileError(
            f"{os.fspath(path)}: unknown model file extension {ext or '(none)'!r}; "
            "use .npz, .mat or .json"
        )
    return ext


def _one_line(text):
    return " ".join(str(text).split())


# --------------------------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------------------------


def _read_npz(path):
    try:
        with open(path, "rb") as fh:
            magic = fh.read(4)
    except OSError as exc:
        raise ModelFileError(f"{path}: cannot read the file: {_one_line(exc)}") from None
    if magic != b"PK\x03\x04" and magic != b"PK\x05\x06":
        raise ModelFileError(f"{path}: cannot read the .npz archive: not a zip file")
    try:
        with np.load(path, allow_pickle=False) as data:
            if not isinstance(data, np.lib.npyio.NpzFile):  # pragma: no cover - .npy content
                raise ModelFileError(f"{path}: not a NumPy .npz archive")
            out = {}
            for key in data.files:
                out[key] = data[key]
            return out
    except ModelFileError:
        raise
    except ValueError as exc:
        if "pickle" in str(exc).lower():
            raise ModelFileError(
                f"{path}: the archive holds Python objects (pickled data), which are not "
                "loaded; store plain numeric arrays"
            ) from None
        raise ModelFileError(f"{path}: cannot read the .npz archive: {_one_line(exc)}") from None
    except (OSError, EOFError, zipfile.BadZipFile) as exc:
        raise ModelFileError(f"{path}: cannot read the .npz archive: {_one_line(exc)}") from None


def _read_mat(path):
    import scipy.io
    import scipy.sparse

    try:
        raw = scipy.io.loadmat(path, squeeze_me=False, mat_dtype=False, struct_as_record=True)
    except NotImplementedError:
        raise ModelFileError(
            f"{path}: MATLAB v7.3 (HDF5) files are not supported; save with "
            "save(file, 'A', 'B', 'C', 'D', 'E', '-v7')"
        ) from None
    except Exception as exc:  # scipy raises ValueError, TypeError, MatReadError, OSError...
        raise ModelFileError(f"{path}: cannot read the MATLAB file: {_one_line(exc)}") from None
    out = {}
    for key, value in raw.items():
        if key in _MAT_META:
            continue
        if scipy.sparse.issparse(value):
            value = value.toarray()
        out[key] = value
    return out


def _read_json(path):
    try:
        with open(path, encoding="utf-8") as fh:
            data = json.load(fh)
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{path}: cannot read the file: {_one_line(exc)}") from None
    except json.JSONDecodeError as exc:
        raise ModelFileError(f"{path}: not valid JSON: {_one_line(exc)}") from None
    if not isinstance(data, dict):
        raise ModelFileError(
            f"{path}: not a model: expected a JSON object with the keys A, B, C "
            f"(and optionally D, E, dt, name), got a {type(data).__name__}"
        )
    return data


def _name_value(value, path):
    if isinstance(value, str):
        return value
    arr = np.asarray(value)
    if arr.dtype.kind == "U" and arr.size == 1:
        return str(arr.ravel()[0])
    if arr.dtype.kind == "U" and arr.size == 0:
        return ""
    raise ModelFileError(f"{path}: 'name' must be a string, got {type(value).__name__}")


def _dt_value(value, path):
    if value is None or value is True:
        return value
    if value is False:
        return 0
    arr = np.asarray(value)
    if arr.dtype.kind == "b" and arr.size == 1:
        return True if bool(arr.ravel()[0]) else 0
    if arr.dtype.kind not in "iuf" or arr.size != 1:
        raise ModelFileError(
            f"{path}: 'dt' must be a number (0 continuous, > 0 sampling time, -1 discrete "
            "with unspecified sampling time), got " + _one_line(repr(value))[:60]
        )
    dt = float(arr.ravel()[0])
    if dt == -1:
        return True
    if not math.isfinite(dt) or dt < 0:
        raise ModelFileError(f"{path}: 'dt' must be 0, a positive sampling time or -1, got {dt!r}")
    return 0 if dt == 0 else dt


def _matrix_value(value, key, path):
    if isinstance(value, (str, bytes, dict)):
        raise ModelFileError(f"{path}: {key} must be a numeric matrix, got {type(value).__name__}")
    try:
        arr = np.asarray(value)
    except ValueError as exc:
        raise ModelFileError(f"{path}: {key} is not a matrix: {_one_line(exc)}") from None
    if arr.dtype == object or arr.dtype.kind in "USVO":
        raise ModelFileError(f"{path}: {key} must be a numeric matrix (got non-numeric data)")
    if arr.ndim > 2:
        raise ModelFileError(f"{path}: {key} must be a matrix (2-D), got shape {arr.shape}")
    return arr


def _matrices_from_mapping(data, path):
    unknown = sorted(str(k) for k in data if k not in MODEL_KEYS)
    if unknown:
        raise ModelFileError(
            f"{path}: unknown name(s) {', '.join(unknown)}; a model file holds only "
            f"{', '.join(MODEL_KEYS)}"
        )
    missing = [k for k in _REQUIRED if k not in data]
    if missing:
        raise ModelFileError(
            f"{path}: not a model: missing {', '.join(missing)} (a model needs A, B and C; "
            "D and E are optional)"
        )
    mats = {k: _matrix_value(data[k], k, path) for k in ("A", "B", "C", "D", "E") if k in data}
    A = mats["A"]
    if A.size == 0:
        raise ModelFileError(f"{path}: A is empty; a model needs at least one state")
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ModelFileError(f"{path}: A must be a square matrix, got shape {A.shape}")
    n = A.shape[0]
    E = mats.get("E", np.eye(n))
    D = mats.get("D", 0)
    dt = _dt_value(data["dt"], path) if "dt" in data else 0
    name = _name_value(data["name"], path) if "name" in data else None
    return {"A": A, "B": mats["B"], "C": mats["C"], "D": D, "E": E, "dt": dt, "name": name}


def _model_from_mapping(data, path):
    from .system import dss

    m = _matrices_from_mapping(data, path)
    try:
        return dss(m["A"], m["B"], m["C"], m["D"], m["E"], dt=m["dt"], name=m["name"] or None)
    except DescriptorError as exc:
        raise ModelFileError(f"{path}: {_one_line(exc)}") from exc


def _read_file(path):
    shown = os.fspath(path)
    fmt = _format_of(path)
    if not os.path.isfile(path):
        what = "is a directory" if os.path.isdir(path) else "does not exist"
        raise ModelFileError(f"{shown}: the file {what}")
    reader = {".npz": _read_npz, ".mat": _read_mat, ".json": _read_json}[fmt]
    return reader(shown), shown


def load_model_matrices(path):
    """Read the matrices of a model file without building a system.

    The file is read and checked as by :func:`load_model` (format, names, numeric data),
    but the pencil ``sE - A`` is not required to be regular and the shapes of ``B``, ``C``
    and ``D`` are not checked against ``A``: this is how ``descriptor analyze`` shows the
    Kronecker structure of a singular model.

    Parameters
    ----------
    path : str or os.PathLike
        The model file (``.npz``, ``.mat`` or ``.json``).

    Returns
    -------
    dict
        ``A``, ``B``, ``C``, ``D``, ``E`` (float arrays; ``D = 0`` and ``E = I`` when
        absent), ``dt`` and ``name`` (None when absent).

    Raises
    ------
    ModelFileError
        The file cannot be read or is not a model (see :func:`load_model`).

    References
    ----------
    The file formats of :func:`load_model`.

    Examples
    --------
    >>> import os, tempfile
    >>> from descriptor.io import load_model_matrices
    >>> path = os.path.join(tempfile.mkdtemp(), "singular.json")
    >>> with open(path, "w") as f:
    ...     _ = f.write('{"A": [[0]], "B": [[1]], "C": [[1]], "E": [[0]]}')
    >>> m = load_model_matrices(path)
    >>> m["A"].tolist(), m["E"].tolist(), m["dt"]
    ([[0.0]], [[0.0]], 0)
    """
    data, shown = _read_file(path)
    m = _matrices_from_mapping(data, shown)
    for key in ("A", "B", "C", "D", "E"):
        m[key] = np.asarray(m[key], dtype=float)
    return m


def load_model(path):
    """Read a descriptor system from a ``.npz``, ``.mat`` or ``.json`` model file.

    Parameters
    ----------
    path : str or os.PathLike
        The file; its extension selects the format (see the module documentation).

    Returns
    -------
    DescriptorStateSpace

    Raises
    ------
    ModelFileError
        The file cannot be read, has an unknown extension, is not a model (``A``, ``B`` or
        ``C`` missing, unknown names), or holds malformed data (wrong shapes, NaN or Inf,
        complex or non-numeric entries, a bad ``dt``, a singular pencil ``sE - A``).  The
        message is one line and starts with the file name; the error of the system
        constructor, when there is one, is chained as ``__cause__``.

    Notes
    -----
    ``.npz`` files are read with ``numpy.load(allow_pickle=False)`` and ``.mat`` files with
    ``scipy.io.loadmat`` (which never unpickles); object arrays are refused.  Sparse MATLAB
    matrices are converted to dense arrays.  Without ``dt`` a model is continuous time.

    References
    ----------
    The MATLAB MAT-file format (levels 4 and 5), as read by ``scipy.io.loadmat``; MATLAB's
    convention ``Ts = -1`` for a discrete-time model with an unspecified sampling time.

    Examples
    --------
    >>> import os, tempfile
    >>> import descriptor as ds
    >>> from descriptor.io import load_model, save_model
    >>> sys = ds.dss([[-1.0]], [[1.0]], [[1.0]], 0, [[1.0]], dt=0.1)
    >>> path = os.path.join(tempfile.mkdtemp(), "model.json")
    >>> save_model(sys, path)
    >>> back = load_model(path)
    >>> back.dt, back.A.tolist()
    (0.1, [[-1.0]])
    """
    data, shown = _read_file(path)
    return _model_from_mapping(data, shown)


# --------------------------------------------------------------------------------------------
# writing
# --------------------------------------------------------------------------------------------


def _dt_for_file(dt):
    if dt is None:
        return None
    if dt is True:
        return -1.0
    return float(dt)


def save_model(sys, path):
    """Write a descriptor system to a ``.npz``, ``.mat`` or ``.json`` model file.

    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` is written with ``E = I``).
    path : str or os.PathLike
        The file; its extension selects the format.  An existing file is replaced.

    Returns
    -------
    None
        The model is written to ``path``; :func:`load_model` reads it back.

    Raises
    ------
    ModelFileError
        Unknown extension, or the file cannot be written.
    ArgumentError
        ``sys`` is not a ``DescriptorStateSpace``, ``StateSpace`` or ``TransferFunction``
        (a transfer function is written as its descriptor realization, :func:`~descriptor.dss`).

    Notes
    -----
    The file holds ``A, B, C, D, E``, ``dt`` (``-1`` for discrete time with an unspecified
    sampling time in ``.npz`` and ``.mat``, ``true`` in JSON; omitted when the timebase is
    unspecified, ``dt=None``, except in JSON which writes ``null``) and ``name``.  JSON
    numbers are written with full precision (``repr`` of the floats), so every format
    round-trips the matrices exactly.  Signal names are not stored.

    References
    ----------
    ``numpy.savez``, ``scipy.io.savemat`` (MAT-file level 5), RFC 8259 (JSON).

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> import descriptor as ds
    >>> from descriptor.io import load_model, save_model
    >>> sys = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]], name="diff")
    >>> path = os.path.join(tempfile.mkdtemp(), "diff.npz")
    >>> save_model(sys, path)
    >>> back = load_model(path)
    >>> bool(np.array_equal(back.E, sys.E)), back.name
    (True, 'diff')
    """
    from ._coerce import as_descriptor

    shown = os.fspath(path)
    fmt = _format_of(path)
    sys = as_descriptor(sys, "save_model")
    mats = {k: np.array(getattr(sys, k), dtype=float) for k in ("A", "B", "C", "D", "E")}
    dt = _dt_for_file(sys.dt)
    name = str(sys.name) if sys.name else ""
    try:
        if fmt == ".npz":
            extra = {} if dt is None else {"dt": np.array(dt)}
            with open(shown, "wb") as fh:
                np.savez(fh, **mats, **extra, name=np.array(name))
        elif fmt == ".mat":
            import scipy.io

            extra = {} if dt is None else {"dt": dt}
            scipy.io.savemat(shown, {**mats, **extra, "name": name}, oned_as="column")
        else:
            doc = {k: M.tolist() for k, M in mats.items()}
            doc["dt"] = True if sys.dt is True else (None if sys.dt is None else float(sys.dt))
            doc["name"] = name
            with open(shown, "w", encoding="utf-8") as fh:
                json.dump(doc, fh, indent=1, allow_nan=False)
                fh.write("\n")
    except OSError as exc:
        raise ModelFileError(f"{shown}: cannot write the file: {_one_line(exc)}") from None


# --------------------------------------------------------------------------------------------
# built-in examples
# --------------------------------------------------------------------------------------------


def _rlc():
    """Series RLC circuit driven by a voltage source, in modified-nodal-like form."""
    from .system import dss

    R, L, Cap = 2.0, 1.0, 0.5
    # x = [i, v_C, v_R, v_L]:  L i' = v_L,  C v_C' = i,  0 = v_R - R i,
    #                          0 = u - v_R - v_L - v_C;  y = [v_C, i]
    E = np.diag([L, Cap, 0.0, 0.0])
    A = np.array(
        [
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 0.0],
            [-R, 0.0, 1.0, 0.0],
            [0.0, -1.0, -1.0, -1.0],
        ]
    )
    B = np.array([[0.0], [0.0], [0.0], [1.0]])
    C = np.array([[0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]])
    return dss(
        A,
        B,
        C,
        0,
        E,
        name="rlc",
        inputs=["u"],
        outputs=["v_C", "i"],
        states=["i", "v_C", "v_R", "v_L"],
    )


def _mass_chain():
    """Two masses on springs, rigidly linked by a holonomic constraint (index 3)."""
    from .system import dss

    m1, m2, k1, k2, c1 = 1.0, 2.0, 3.0, 1.0, 0.5
    # x = [q1, q2, v1, v2, lam]: q' = v,
    #   m1 v1' = -k1 q1 - c1 v1 + k2 (q2 - q1) + lam + u
    #   m2 v2' = -k2 (q2 - q1) - lam
    #   0 = q1 - q2                       (the link: a position constraint)
    # y = [q1, lam] (position and constraint force)
    E = np.diag([1.0, 1.0, m1, m2, 0.0])
    A = np.array(
        [
            [0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0],
            [-k1 - k2, k2, -c1, 0.0, 1.0],
            [k2, -k2, 0.0, 0.0, -1.0],
            [1.0, -1.0, 0.0, 0.0, 0.0],
        ]
    )
    B = np.array([[0.0], [0.0], [1.0], [0.0], [0.0]])
    C = np.array([[1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0]])
    return dss(
        A,
        B,
        C,
        0,
        E,
        name="mass-chain",
        inputs=["u"],
        outputs=["q1", "lambda"],
        states=["q1", "q2", "v1", "v2", "lambda"],
    )


def _differentiator():
    """``G(s) = s``: the smallest improper system (index 2)."""
    from .system import dss

    E = np.array([[0.0, 1.0], [0.0, 0.0]])
    return dss(np.eye(2), [[0.0], [-1.0]], [[1.0, 0.0]], 0, E, name="differentiator")


def _hidden_modes():
    """A non-minimal system: an uncontrollable stable mode, an unobservable unstable mode
    and an impulsive mode the input cannot reach."""
    from .system import dss

    # x1' = -x1 + u (seen), x2' = -2 x2 (no input, seen), x3' = x3 + u (not seen),
    # x5' = x4 + u, 0 = x5 (a chain at infinity of order 2 whose impulsive mode the input
    # does not reach); y = x1 + x2 + x4 + x5, so G(s) = 1/(s + 1) - 1 is proper.
    E = np.zeros((5, 5))
    E[0, 0] = E[1, 1] = E[2, 2] = 1.0
    E[3, 4] = 1.0
    A = np.diag([-1.0, -2.0, 1.0, 1.0, 1.0])
    B = np.array([[1.0], [0.0], [1.0], [1.0], [0.0]])
    C = np.array([[1.0, 1.0, 0.0, 1.0, 1.0]])
    return dss(A, B, C, 0, E, name="hidden-modes")


_EXAMPLES = {
    "rlc": (
        "series RLC circuit (R = 2, L = 1, C = 1/2) in descriptor form, index 1: "
        "outputs the capacitor voltage and the current",
        _rlc,
    ),
    "mass-chain": (
        "two masses on springs joined by a rigid link (a position constraint with its "
        "Lagrange multiplier): index 3; outputs the position and the constraint force",
        _mass_chain,
    ),
    "differentiator": ("G(s) = s: improper, index 2, one impulsive mode", _differentiator),
    "hidden-modes": (
        "a non-minimal system with an uncontrollable mode (-2), an unobservable unstable "
        "mode (1) and an impulsive mode out of reach of the input",
        _hidden_modes,
    ),
}


def list_examples():
    """Names and one-line descriptions of the built-in example descriptor systems.

    Returns
    -------
    dict of str to str
        Example name -> description, in a fixed order; :func:`load_example` builds the
        system.

    Raises
    ------
    None
        The table is built in: nothing is read, nothing can fail.

    Notes
    -----
    ``"rlc"``: a series RLC circuit written with its branch voltages as algebraic
    variables (index 1, proper).  ``"mass-chain"``: two masses on springs joined by a rigid
    link, the position constraint ``q1 = q2`` with its Lagrange multiplier as a state: the
    classical index-3 form of a constrained mechanical system, whose multiplier (the
    constraint force) is an output.  ``"differentiator"``: ``G(s) = s``, the smallest
    improper system (one Jordan block of order 2 at infinity).  ``"hidden-modes"``: a
    non-minimal system with an uncontrollable, an unobservable and an unreachable impulsive
    mode, for the controllability and observability reports.  The source of each model
    states its equations.

    References
    ----------
    K. E. Brenan, S. L. Campbell and L. R. Petzold, *Numerical Solution of Initial-Value
    Problems in Differential-Algebraic Equations*, SIAM (1996) (electrical circuits and
    constrained mechanical systems as DAEs; the index-3 form of a holonomic constraint).
    G. C. Verghese, B. C. Levy and T. Kailath, "A generalized state-space for singular
    systems", IEEE Trans. Automat. Control 26 (1981) 811-831 (impulsive modes, improper
    transfer functions).

    Examples
    --------
    >>> from descriptor.io import list_examples
    >>> "rlc" in list_examples()
    True
    """
    return {name: text for name, (text, _) in _EXAMPLES.items()}


def load_example(name):
    """One of the built-in example descriptor systems (see :func:`list_examples`).

    Parameters
    ----------
    name : str
        One of :func:`list_examples` (``"rlc"``, ``"mass-chain"``, ``"differentiator"``,
        ``"hidden-modes"``).

    Returns
    -------
    DescriptorStateSpace

    Raises
    ------
    ArgumentError
        Unknown name (the message lists the known ones).

    Notes
    -----
    Each call builds a new continuous-time system; the models are described in
    :func:`list_examples`.

    References
    ----------
    K. E. Brenan, S. L. Campbell and L. R. Petzold, *Numerical Solution of Initial-Value
    Problems in Differential-Algebraic Equations*, SIAM (1996).
    G. C. Verghese, B. C. Levy and T. Kailath, IEEE Trans. Automat. Control 26 (1981)
    811-831.

    Examples
    --------
    >>> from descriptor.io import load_example
    >>> import descriptor as ds
    >>> ds.index(load_example("mass-chain"))
    3
    """
    from .exceptions import ArgumentError

    try:
        builder = _EXAMPLES[name][1]
    except (KeyError, TypeError):
        raise ArgumentError(
            f"unknown example {name!r}; the examples are {', '.join(_EXAMPLES)}"
        ) from None
    return builder()
