"""DescriptorStateSpace and the factory dss.

A descriptor (singular, generalized) state-space system is

.. math::

    E \\dot x = A x + B u, \\qquad y = C x + D u

in continuous time (``dt = 0``) and ``E x[k+1] = A x[k] + B u[k]``, ``y[k] = C x[k] + D u[k]``
in discrete time (``dt = True`` or a positive sampling time, as in python-control).  ``E``
may be singular; the pencil ``sE - A`` must be regular (``det(sE - A)`` not identically
zero), so that the transfer matrix ``G(s) = C (sE - A)^{-1} B + D`` exists.  ``G`` may be
improper (have a polynomial part) when ``E`` is singular.

Why the class derives from ``control.LTI`` and not from ``control.StateSpace``
------------------------------------------------------------------------------
A ``StateSpace`` subclass with an extra ``E`` gets correct frequency responses from the
parent class's dispatch, but about fifteen python-control operations (``*``, ``+``,
``feedback``, ``ss()``, ``tf()``, time responses, ``minreal``, indexing, ...) build a new
``StateSpace`` from ``A, B, C, D`` alone and silently treat ``E`` as the identity.  As an
``LTI`` subclass that implements evaluation, poles, zeros, the operators and feedback
itself, the class works with python-control's frequency-domain functions and makes the
functions that cannot handle it fail loudly instead.  python-control's
``balanced_reduction``, ``modred``, ``h2syn`` and ``hinfsyn`` read ``sys.A ... sys.D``
without a type check: with ``E`` not the identity, reading ``A`` from them raises
:class:`~descriptor.exceptions.UnsupportedOperationError` naming the toolbox's function
(:func:`descriptor.balanced_reduction`, or :meth:`~DescriptorStateSpace.to_ss` first for an
impulse-free plant).  When a ``StateSpace`` or ``TransferFunction`` comes
first, ``control.feedback`` and ``control.interconnect`` fall back to python-control's
nonlinear interconnection, which would ignore ``E``: they raise
:class:`~descriptor.exceptions.UnsupportedOperationError`, whose message names
:func:`descriptor.feedback` and the other exact interconnections.  So do
``control.step_response``, ``impulse_response``, ``initial_response``, ``forced_response``
(with or without a time vector), ``step_info``, ``control.ss``, ``control.tf``, ``lqr``,
``lqe``, ``root_locus_map``, ``bode_plot`` (a list of descriptor systems only) and
``nyquist_plot``, whose messages name :func:`descriptor.step_response` and the others: they
test ``isinstance(sys, StateSpace)`` and refuse anything else, and the type test reads
``sys.__class__``, which raises the typed error in exactly those functions (see
``_compat.guard_type_test`` and ``_compat.EntryPointGuards``).  ``control.stability_margins``
catches every exception: it prints that message (use :func:`descriptor.stability_margins`)
before its own ``ValueError``.  python-control functions that dispatch through the
system's methods give the exact answer: ``control.sample_system`` (``sample``),
``control.minimal_realization`` (``minreal``), ``control.feedback(dsys, other)``
(``feedback``), ``frequency_response``, ``evalfr``, ``bode_plot`` of the response data,
``nyquist_response``, ``poles``, ``zeros``, ``dcgain``, ``damp``, ``series``, ``parallel``
and the operators with a ``StateSpace``, ``TransferFunction`` or array first (python-control
returns ``NotImplemented``, the reflected method runs).
"""

import numbers

import numpy as np
import scipy.linalg as sla
from control import config
from control.lti import LTI

from . import _compat
from ._coerce import converted_names
from ._validation import system_data
from .exceptions import (
    ArgumentError,
    DimensionError,
    IllPosedError,
    NonFiniteError,
    UnsupportedAttributeError,
)
from .pencil._slicot import ag08bd
from .pencil.evaluation import schur_form, transfer_at
from .pencil.regularity import is_regular_pencil, singular_pencil_error
from .pencil.zeros import zero_data
from .tolerance import rank_tolerance

__all__ = ["DescriptorStateSpace", "dss"]

# Sentinel: "dt not given" (python-control: default_dt, or None for a static gain).
_DEFAULT_DT = object()


def _check_dt(dt, static=False):
    """Validate a timebase and return it in python-control's form."""
    if dt is _DEFAULT_DT:
        return None if static else config.defaults["control.default_dt"]
    if dt is None or dt is True:
        return dt
    if dt is False:
        return 0
    if isinstance(dt, (numbers.Real, np.number)) and not isinstance(dt, np.bool_):
        value = int(dt) if isinstance(dt, numbers.Integral) else float(dt)
        if np.isfinite(value) and value >= 0:
            return value
    raise ArgumentError(
        f"invalid timebase dt={dt!r}: use 0 (continuous time), True (discrete time, "
        "unspecified sampling time), a positive sampling time, or None (unspecified)"
    )


def _readonly(M):
    M = np.array(M, dtype=float)  # own copy
    M.flags.writeable = False
    return M


class DescriptorStateSpace(_compat.EntryPointGuards, LTI):
    """Descriptor state-space system ``E x' = A x + B u, y = C x + D u``.

    Create systems with :func:`dss`; the constructor takes the five matrices in
    MATLAB's ``dss`` order.

    Parameters
    ----------
    A, E : (n, n) array_like
        The pencil ``sE - A`` (``E`` may be singular; the pencil must be regular).
    B : (n, m) array_like
    C : (p, n) array_like
    D : (p, m) array_like
        A scalar 0 is broadcast to ``(p, m)``.
    dt : None, True or float, optional
        Timebase as in python-control: 0 continuous time (default, from
        ``control.config.defaults['control.default_dt']``), True or a positive number for
        discrete time, None unspecified (the default for a system without states).
    inputs, outputs, states : int or list of str, optional
        Signal names (python-control conventions: ``u[i]``, ``y[i]``, ``x[i]`` by default).
    name : str, optional
        System name (a generic ``sys[k]`` by default).
    repr_format : str, optional
        ``'info'``, ``'eval'`` or ``'latex'`` (see ``control.iosys_repr``).
    atol, rtol : float, optional
        Tolerances of the regularity test (see :mod:`descriptor.tolerance`).

    Attributes
    ----------
    A, B, C, D, E : numpy.ndarray
        Read-only arrays (use ``sys.A.copy()`` for a writable copy).
    dt, nstates, ninputs, noutputs, name, input_labels, output_labels, state_labels
        As in python-control.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError, ArgumentError
        Malformed data (the message names the matrix and the expected shape).
    SingularPencilError
        ``det(sE - A)`` vanishes identically.

    Notes
    -----
    The transfer matrix is ``G(s) = C (sE - A)^{-1} B + D``; for singular ``E`` it may be
    improper (``G(s) = s`` is realized by ``E = [[0, 1], [0, 0]]``, ``A = I``,
    ``B = [[0], [-1]]``, ``C = [[1, 0]]``, ``D = 0``).  Arithmetic with other systems,
    arrays and scalars returns a ``DescriptorStateSpace`` and is exact: no operation
    inverts ``E`` or ``D`` (see :mod:`descriptor.interconnect`).

    *Regularity* is checked once, at construction from matrices: a certificate first,
    ``sigma_min(s0 E - A) > n tol (1 + |s0|)`` at the real point
    ``s0 = 0.618 ||A||_1 / ||E||_1`` (one SVD; it proves that every pencil within the
    threshold ``tol`` is regular), and the orthogonal staircase of
    :func:`descriptor.pencil.is_regular` only when the certificate is inconclusive.  Systems
    made by arithmetic, indexing and conversions are regular by construction and are not
    tested again; :func:`~descriptor.feedback` and :func:`~descriptor.inv` test their result
    (see :mod:`descriptor.interconnect`).

    Evaluation ``sys(s)`` reduces ``(A, E)`` once to the real generalized Schur form
    ``Q^T A Z = T_A`` (quasi-triangular), ``Q^T E Z = T_E`` (triangular) by the QZ algorithm
    and then solves the block triangular systems ``(s T_E - T_A) X = Q^T B`` for all points
    at once by a vectorised, blocked back substitution (matrix products over all points;
    2 x 2 diagonal blocks by Gaussian elimination with partial pivoting): ``O(n^3)`` once
    and ``O(n^2 m)`` per point, backward stable, no inverse formed.  A point where
    ``sE - A`` is singular to working precision (a pivot below
    ``10 n eps (|s| ||E||_1 + ||A||_1)``) gives ``inf`` and a ``RuntimeWarning``, as
    python-control's ``StateSpace`` does.

    References
    ----------
    G. C. Verghese, B. C. Levy, T. Kailath, "A generalized state-space for singular
    systems", IEEE Trans. Automat. Control 26 (1981) 811-831.
    C. B. Moler, G. W. Stewart, "An algorithm for generalized matrix eigenvalue
    problems", SIAM J. Numer. Anal. 10 (1973) 241-256 (QZ).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[1, 0], [0, 1]], [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> complex(G(2j))   # G(s) = s
    2j
    >>> G.nstates, G.ninputs, G.noutputs, G.isctime()
    (2, 1, 1, True)
    >>> G.poles().size   # no finite poles
    0
    """

    def __init__(
        self,
        A,
        B,
        C,
        D,
        E,
        dt=_DEFAULT_DT,
        *,
        inputs=None,
        outputs=None,
        states=None,
        name=None,
        repr_format=None,
        atol=None,
        rtol=None,
    ):
        A, B, C, D, E = system_data(A, B, C, D, E)
        self._init_from_arrays(
            A,
            B,
            C,
            D,
            E,
            _check_dt(dt, static=A.shape[0] == 0),
            names={"inputs": inputs, "outputs": outputs, "states": states, "name": name},
            repr_format=repr_format,
            check_regular=True,
            atol=atol,
            rtol=rtol,
        )

    # ------------------------------------------------------------------ construction
    def _init_from_arrays(
        self,
        A,
        B,
        C,
        D,
        E,
        dt,
        *,
        names=None,
        repr_format=None,
        check_regular=True,
        atol=None,
        rtol=None,
    ):
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        if check_regular and not is_regular_pencil(A, E, atol=atol, rtol=rtol):
            raise singular_pencil_error(A, E, "dss", atol, rtol)
        self._A, self._B, self._C, self._D, self._E = (_readonly(M) for M in (A, B, C, D, E))
        self._cache = {}
        names = {} if names is None else names
        kw = {k: v for k, v in names.items() if v is not None}
        kw["dt"] = dt
        name, inputs, outputs, states, dt = _compat.process_iosys_keywords(
            kw, {"inputs": m, "outputs": p, "states": n}
        )
        for label, given, size in (
            ("inputs", inputs, m),
            ("outputs", outputs, p),
            ("states", states, n),
        ):
            if isinstance(given, list) and len(given) != size:
                raise DimensionError(
                    f"{len(given)} {label} names given for a system with {size} {label}"
                )
            if isinstance(given, (int, np.integer)) and given != size:
                raise DimensionError(f"{label}={given} given for a system with {size} {label}")
        super().__init__(
            inputs=inputs,
            outputs=outputs,
            states=states,
            name=name,
            dt=dt,
            repr_format=repr_format,
        )

    @classmethod
    def _from_arrays(cls, A, B, C, D, E, dt, *, check_regular, names=None, atol=None, rtol=None):
        """Build a system from already validated float arrays (internal)."""
        sys = cls.__new__(cls)
        sys._init_from_arrays(
            np.asarray(A, float),
            np.asarray(B, float),
            np.asarray(C, float),
            np.asarray(D, float),
            np.asarray(E, float),
            dt,
            names=names,
            check_regular=check_regular,
            atol=atol,
            rtol=rtol,
        )
        return sys

    # ------------------------------------------------------------------ data
    @property
    def A(self):
        """State matrix (read-only)."""
        _compat.guard_e_blind_read(self._E)
        return self._A

    B = property(lambda self: self._B, doc="Input matrix (read-only).")
    C = property(lambda self: self._C, doc="Output matrix (read-only).")
    D = property(lambda self: self._D, doc="Feedthrough matrix (read-only).")
    E = property(lambda self: self._E, doc="Descriptor matrix (read-only, may be singular).")

    def _data(self):
        return self._A, self._B, self._C, self._D, self._E

    def __setstate__(self, state):
        # copy.deepcopy and pickle restore writable arrays: keep the data read-only
        self.__dict__.update(state)
        for key in ("_A", "_B", "_C", "_D", "_E"):
            getattr(self, key).flags.writeable = False

    # ------------------------------------------------------------------ evaluation
    def _schur(self, balanced=False):
        """The Schur form of :func:`~descriptor.pencil.evaluation.schur_form` (of the
        balanced pencil with ``balanced``), computed once."""
        key = "schur balanced" if balanced else "schur"
        if key not in self._cache:
            self._cache[key] = schur_form(self._A, self._E, self._B, self._C, balanced)
        return self._cache[key]

    def _evaluate(self, x, warn_infinite=True):
        """``G(x_k)`` for a 1-D complex array ``x``: array of shape ``(p, m, len(x))``.

        The QZ form of the data; a point whose pivot falls below the threshold of the
        pencil's norms (a pole, or in badly scaled units of the states or equations a
        regular point whose pivots are all small) is evaluated again on the balanced pencil
        (:meth:`_schur`), and is a pole only if it is one there too."""
        n, m, p = self.nstates, self.ninputs, self.noutputs
        npts = x.size
        if n == 0:
            return np.broadcast_to(self._D[:, :, None], (p, m, npts)).astype(complex)
        out, singular = transfer_at(self._schur(False), self._D, x)
        if np.any(singular):
            again, still = transfer_at(self._schur(True), self._D, x[singular])
            out[:, :, singular] = again
            singular[singular] = still
        if np.any(singular):
            if warn_infinite:
                import warnings

                warnings.warn("singular matrix in frequency response", RuntimeWarning, stacklevel=3)
            out[:, :, singular] = complex(np.inf, np.nan)
        return out

    def __call__(self, x, squeeze=None, warn_infinite=True):
        """Evaluate the transfer matrix at complex point(s) ``x`` (``s`` or ``z``).

        Parameters
        ----------
        x : complex or 1-D array_like of complex
            Finite evaluation point(s).
        squeeze : bool, optional
            python-control's rule (``config.defaults['control.squeeze_frequency_response']``):
            by default a SISO system gives an array shaped like ``x``, a MIMO system an
            array of shape ``(p, m)`` or ``(p, m, len(x))``.
        warn_infinite : bool, optional
            Warn when ``x`` is a pole (default True).

        Returns
        -------
        complex or numpy.ndarray

        Raises
        ------
        DimensionError
            ``x`` has more than one dimension.
        NonFiniteError
            ``x`` contains ``inf`` or ``nan``.

        Examples
        --------
        >>> import descriptor as ds
        >>> G = ds.dss([[-1]], [[1]], [[1]], [[0]], [[1]])   # 1 / (s + 1)
        >>> [round(float(abs(v)), 6) for v in G([0, 1j])]
        [1.0, 0.707107]
        """
        x_arr = np.atleast_1d(np.asarray(x)).astype(complex, copy=False)
        if x_arr.ndim > 1:
            raise DimensionError(
                f"evaluation points must be a scalar or a 1-D array, got shape {x_arr.shape}"
            )
        if not np.all(np.isfinite(x_arr)):
            raise NonFiniteError("evaluation points must be finite (no inf or nan)")
        out = self._evaluate(x_arr, warn_infinite=warn_infinite)
        return _compat.process_frequency_response(self, x, out, squeeze=squeeze)

    def dcgain(self, warn_infinite=False):
        """Zero-frequency gain ``G(0)`` (continuous) or ``G(1)`` (discrete time).

        Returns ``inf`` (with a warning when ``warn_infinite``) at a pole, as
        python-control does.  A real array (or scalar for SISO systems).

        Examples
        --------
        >>> import descriptor as ds
        >>> G = ds.dss([[-2]], [[1]], [[1]], [[0]], [[1]])
        >>> float(G.dcgain())
        0.5
        """
        value = self(0 if self.isctime() else 1, warn_infinite=warn_infinite)
        value = np.asarray(value)
        if np.all(np.logical_or(np.isreal(value), np.isnan(value.imag))):
            value = value.real
        return value[()] if value.ndim == 0 else value

    def _isstatic(self):
        """True when the system has no dynamics: no states, or ``E = 0`` (then ``A`` is
        nonsingular and ``G(s) = D - C A^{-1} B`` is constant).  python-control's protocol
        (read by its automatic time vector)."""
        return self.nstates == 0 or not np.any(self._E)

    # ------------------------------------------------------------------ structure
    def structure(self, *, atol=None, rtol=None):
        """Kronecker structure of ``sE - A``; see :func:`descriptor.analysis.structure`.

        Examples
        --------
        >>> import descriptor as ds
        >>> G = ds.dss([[1, 0], [0, 1]], [[0], [-1]], [[1, 0]], [[0]], [[0, 1], [0, 0]])
        >>> G.structure().infinite_divisors
        (2,)
        """
        from .analysis import structure

        return structure(self, atol=atol, rtol=rtol)

    def is_regular(self, *, atol=None, rtol=None):
        """True when ``det(sE - A)`` is not identically zero.

        Every :class:`DescriptorStateSpace` is regular at the tolerance it was built with;
        this re-checks at the given tolerances (:func:`descriptor.pencil.is_regular`).
        """
        from .pencil import is_regular

        return is_regular(self._A, self._E, atol=atol, rtol=rtol)

    def index(self, *, atol=None, rtol=None):
        """Index (largest Jordan block at infinity); see :func:`descriptor.analysis.index`.

        Examples
        --------
        >>> import descriptor as ds
        >>> ds.dss([[1, 0], [0, 1]], [[0], [-1]], [[1, 0]], [[0]], [[0, 1], [0, 0]]).index()
        2
        """
        from .analysis import index

        return index(self, atol=atol, rtol=rtol)

    def is_impulse_free(self, *, atol=None, rtol=None):
        """True when the index is at most 1; see :func:`descriptor.analysis.is_impulse_free`."""
        from .analysis import is_impulse_free

        return is_impulse_free(self, atol=atol, rtol=rtol)

    def is_proper(self, *, atol=None, rtol=None):
        """True when ``G(s)`` has no polynomial part; see :func:`descriptor.analysis.is_proper`.

        Examples
        --------
        >>> import descriptor as ds
        >>> ds.dss([[1, 0], [0, 1]], [[0], [-1]], [[1, 0]], [[0]], [[0, 1], [0, 0]]).is_proper()
        False
        """
        from .analysis import is_proper

        return is_proper(self, atol=atol, rtol=rtol)

    def infinite_poles(self, *, atol=None, rtol=None):
        """Infinite pole structure; see :func:`descriptor.analysis.infinite_pole_structure`."""
        from .analysis import infinite_pole_structure

        return infinite_pole_structure(self, atol=atol, rtol=rtol)

    # ------------------------------------------------------------------ poles and zeros
    def poles(self, *, atol=None, rtol=None):
        """Finite poles: the finite eigenvalues of the pencil ``sE - A``.

        Infinite eigenvalues are never returned (no ``inf`` or ``nan``); their number is
        decided by rank tests of the pencil layer, not by thresholding QZ's ``beta``.

        Returns
        -------
        numpy.ndarray of complex

        Examples
        --------
        >>> import descriptor as ds
        >>> G = ds.dss([[-1, 0], [0, 1]], [[1], [1]], [[1, 1]], [[0]], [[1, 0], [0, 0]])
        >>> G.poles().round(12).tolist()
        [(-1+0j)]
        """
        key = ("poles", atol, rtol)
        if key not in self._cache:
            if self.nstates == 0:
                values = np.zeros(0, dtype=complex)
            else:
                from .pencil import pencil_structure

                st = pencil_structure(self._A, self._E, atol=atol, rtol=rtol)
                if not st.regular:
                    # regular when built (dss), singular at the threshold: no finite poles
                    # to return, rather than an empty list that would look like an answer
                    raise IllPosedError(
                        f"poles: the pencil sE - A is singular at the rank threshold "
                        f"{st.tol:.3g} (normal rank {st.normal_rank} < {self.nstates}), "
                        "although it was accepted as regular: its finite eigenvalues are not "
                        "determined in these units; balance the system (descriptor.balance) "
                        "or give atol/rtol"
                    )
                values = np.asarray(st.finite_eigenvalues, dtype=complex).ravel()
            self._cache[key] = values
        return self._cache[key].copy()

    def balance(self, *, thresh=0.0, scaling=False):
        """Diagonally balanced strictly equivalent system; see :func:`descriptor.balance`.

        Examples
        --------
        >>> import descriptor as ds
        >>> G = ds.dss([[-1e4, 1e4], [0, -1.0]], [[0], [1e-4]], [[1.0, 0]], 0, [[1e-3, 0], [0, 1]])
        >>> bool(abs(G.balance()(1j) - G(1j)) < 1e-12 * abs(G(1j)))
        True
        """
        from .scaling import balance

        return balance(self, thresh=thresh, scaling=scaling)

    def zeros(self, *, atol=None, rtol=None):
        """Finite invariant zeros: the finite zeros of the system pencil, for every shape.

        The zeros are the finite eigenvalues of the regular part (in the Kronecker sense)
        of the system pencil ``S(s) = [[A - sE, B], [C, D]]``, extracted by SLICOT AG08BD
        (``slycot.ag08bd``, through the checked wrapper of the pencil layer) for square and
        non-square systems.  They include the input and output decoupling zeros of
        non-minimal realizations (invariant zeros), as ``control.StateSpace.zeros``.  A
        system without inputs has the zeros of ``[A - sE; C]``, its output decoupling zeros
        (the unobservable finite modes); a system without outputs those of
        ``[A - sE, B]``, its input decoupling zeros (the uncontrollable finite modes); with
        neither, the zeros are the finite poles.  This is what SLICOT AB08ND / AG08BD
        compute with ``M = 0`` or ``P = 0`` and what DescriptorSystems.jl ``gzero``
        returns.

        Parameters
        ----------
        atol, rtol : float, optional
            Rank tolerance (see :mod:`descriptor.tolerance`); converted to AG08BD's
            relative tolerance ``tol / max_k ||M_k||_1`` over the data of
            :func:`descriptor.pencil.zeros.zero_data`, shared with
            :func:`descriptor.system_zeros`.  With the default tolerance that is the
            system pencil balanced by powers of two in the units of the equations, states,
            inputs, outputs *and time* (Ward's log least-squares objective with a free time
            factor ``t``: ``t A, t B`` and zeros ``t z``, divided by ``t`` again), an exact
            strict equivalence: the zeros do not depend on the unit of time
            (``A, B -> a A, a B`` multiplies them by ``a``) nor on a diagonal scaling of the
            realization.  With an explicit tolerance the data as given, with ``B 2^kb``,
            ``C 2^kc``, ``D 2^(kb + kc)`` at the scale of ``(A, E)`` (not with a user
            ``atol``, which is absolute in the units of the data).

        Returns
        -------
        numpy.ndarray of complex

        Raises
        ------
        SlycotError
            AG08BD reports a failure.

        Notes
        -----
        slycot's AG08BD wrapper does not accept empty ``B`` or ``C``; for ``m = 0``
        (``p = 0``) a zero column (row) is appended to ``[B; D]`` (``[C, D]``).  It adds a
        right (left) Kronecker block ``L_0`` (``L_0^T``) to ``S(s)`` and leaves its regular
        part, hence the finite zeros, unchanged.  A system without states has a constant
        system pencil and no finite zero.

        References
        ----------
        A. Varga, SLICOT routine AG08BD; P. Misra, P. Van Dooren, A. Varga, "Computation of
        structural invariants of generalized state-space systems", Automatica 30 (1994).
        A. Varga, DescriptorSystems.jl ``gzero``.

        Examples
        --------
        >>> import numpy as np
        >>> import descriptor as ds
        >>> G = ds.dss([[-1]], [[1]], [[1]], [[1]], [[1]])   # (s + 2) / (s + 1)
        >>> G.zeros().round(12).tolist()
        [(-2+0j)]
        >>> H = ds.dss(np.diag([-1.0, -4.0]), np.zeros((2, 0)), [[1, 0]], np.zeros((1, 0)),
        ...            np.eye(2))                         # no input; mode -4 unobservable
        >>> H.zeros().round(12).tolist()
        [(-4+0j)]
        """
        n, m, p = self.nstates, self.ninputs, self.noutputs
        if n == 0:
            return np.zeros(0, dtype=complex)
        # the data of descriptor.pencil.zeros.zero_data, shared with system_zeros: with the
        # default tolerance the system pencil balanced by powers of two in the units of the
        # equations, states, inputs, outputs and time (an exact strict equivalence in the
        # variable t s: zeros times t), so that no rank decision depends on these units
        A, B, C, D, E, t = zero_data(*self._data(), atol, rtol)
        scale = max(np.linalg.norm(M, 1) for M in (A, E, B, C, D) if M.size)
        tol_abs = rank_tolerance(A, E, B, C, D, atol=atol, rtol=rtol)
        tol = min(tol_abs / scale, 0.5) if scale > 0 else 0.0
        if m == 0:  # a zero input column: an L_0 block, the finite zeros are unchanged
            B, D, m = np.zeros((n, 1)), np.zeros((p, 1)), 1
        if p == 0:  # a zero output row: an L_0^T block
            C, D, p = np.zeros((1, n)), np.zeros((1, m)), 1
        out = ag08bd(A, E, B, C, D, tol=tol, equil=False)
        Af, Ef = out["Af"], out["Ef"]
        if Af.size == 0:
            return np.zeros(0, dtype=complex)
        values = sla.eigvals(Af, Ef).astype(complex) / t
        return values[np.isfinite(values)]  # Ef is nonsingular: a guard, never a filter

    # ------------------------------------------------------------------ printing
    @property
    def params(self):
        """Not available: raises :class:`~descriptor.exceptions.UnsupportedOperationError`.

        python-control reads ``params`` only when it builds a nonlinear interconnection
        (``control.feedback(P, G)`` with a ``StateSpace`` ``P`` first, or
        ``control.interconnect``), which would ignore ``E``; the error says what to use
        instead.
        """
        raise UnsupportedAttributeError(
            "python-control treats this descriptor system as a nonlinear I/O system here "
            "(control.feedback / control.interconnect with a StateSpace or TransferFunction "
            "first), which would ignore E; use descriptor.feedback(sys1, sys2), "
            "descriptor.series / descriptor.parallel / descriptor.append, or put the "
            "descriptor system first (G.feedback(P), G * P)"
        )

    def __str__(self):
        kind = (
            "continuous time"
            if self.isctime(strict=True)
            else ("discrete time" if self.isdtime(strict=True) else "unspecified timebase")
        )
        out = [
            f"<{type(self).__name__}>: {self.name}",
            f"Inputs ({self.ninputs}): {self.input_labels}",
            f"Outputs ({self.noutputs}): {self.output_labels}",
            f"States ({self.nstates}): {self.state_labels}",
            f"dt = {self.dt} ({kind})",
            "",
        ]
        for label, M in zip("EABCD", (self._E, self._A, self._B, self._C, self._D), strict=True):
            out.append(f"{label} = " + "\n    ".join(str(M).splitlines()))
            out.append("")
        return "\n".join(out[:-1])

    def _repr_eval_(self):
        mats = ",\n".join(repr(np.asarray(M)) for M in self._data())
        out = f"{type(self).__name__}(\n{mats},\ndt={self.dt!r}"
        labels = _compat.label_repr(self)
        if labels:
            out += ",\n" + labels
        return out + ")"

    def _repr_html_(self):
        """HTML/LaTeX representation for notebooks (python-control's ``latex`` format).

        Shows the equations and the matrices ``E, A, B, C, D``; returns None (text repr)
        when ``nstates + max(ninputs, noutputs)`` exceeds
        ``config.defaults['statesp.latex_maxsize']``, as ``StateSpace`` does.
        """
        fmt, maxsize = _compat.latex_settings()
        if self.nstates + max(self.noutputs, self.ninputs) > maxsize:
            return None

        def mat(M):
            if M.size == 0:
                return r"\left[\,\right]"
            rows = [" & ".join(format(float(v), fmt) for v in row) for row in M]
            return (
                r"\left[\begin{array}{"
                + "r" * M.shape[1]
                + "}"
                + r" \\ ".join(rows)
                + r"\end{array}\right]"
            )

        if self.isdtime(strict=True):
            eq = r"E\,x[k+1] = A\,x[k] + B\,u[k], \quad y[k] = C\,x[k] + D\,u[k]"
        else:
            eq = r"E\,\dot x = A\,x + B\,u, \quad y = C\,x + D\,u"
        body = (
            rf"$$ {eq} $$"
            + "\n$$ "
            + r",\quad ".join(
                f"{k} = {mat(M)}"
                for k, M in zip("EABCD", (self._E, self._A, self._B, self._C, self._D), strict=True)
            )
            + r" $$"
        )
        return _compat.info_repr(self, html=True) + "\n" + body

    # ------------------------------------------------------------------ operators
    def __neg__(self):
        A, B, C, D, E = self._data()
        return DescriptorStateSpace._from_arrays(A, B, -C, -D, E, self.dt, check_regular=False)

    def __add__(self, other):
        from ._arithmetic import binary

        return binary("add", self, other)

    def __radd__(self, other):
        from ._arithmetic import binary

        return binary("add", other, self)

    def __sub__(self, other):
        from ._arithmetic import binary

        return binary("sub", self, other)

    def __rsub__(self, other):
        from ._arithmetic import binary

        return binary("sub", other, self)

    def __mul__(self, other):
        from ._arithmetic import binary

        return binary("mul", self, other)

    def __rmul__(self, other):
        from ._arithmetic import binary

        return binary("mul", other, self)

    def __truediv__(self, other):
        from ._arithmetic import binary

        return binary("div", self, other)

    def __rtruediv__(self, other):
        from ._arithmetic import binary

        return binary("div", other, self)

    def __pow__(self, k):
        """Integer power (``sys**-1`` is the inverse system)."""
        from ._arithmetic import identity
        from .interconnect import inv

        if isinstance(k, (bool, np.bool_)) or not isinstance(k, (numbers.Integral)):
            raise ArgumentError(f"the exponent must be an integer, got {k!r}")
        if self.ninputs != self.noutputs:
            raise DimensionError(
                f"powers need a square system, this one is {self.noutputs} x {self.ninputs}"
            )
        if k == 0:
            return identity(self.ninputs, self.dt)
        base = self if k > 0 else inv(self)
        out = base
        for _ in range(abs(int(k)) - 1):
            out = out * base
        return out

    def __getitem__(self, key):
        """Subsystem ``sys[outputs, inputs]`` (integers, slices, lists or signal names)."""
        if not isinstance(key, tuple) or len(key) != 2:
            raise ArgumentError("index a system with a pair: sys[outputs, inputs]")
        out_idx, out_labels, in_idx, in_labels = _compat.subsystem_indices(self, key)
        A, B, C, D, E = self._data()
        return DescriptorStateSpace._from_arrays(
            A,
            B[:, in_idx],
            C[out_idx, :],
            D[np.ix_(out_idx, in_idx)],
            E,
            self.dt,
            check_regular=False,
            names={
                "name": _compat.extended_name(self.name, "indexed"),
                "inputs": in_labels,
                "outputs": out_labels,
                "states": self.state_labels,
            },
        )

    # ------------------------------------------------------------------ methods
    def feedback(self, other=1, sign=-1, *, atol=None, rtol=None):
        """Feedback interconnection (see :func:`descriptor.feedback`)."""
        from .interconnect import feedback

        return feedback(self, other, sign, atol=atol, rtol=rtol)

    def append(self, other):
        """Append inputs and outputs of ``other`` (see :func:`descriptor.append`)."""
        from .interconnect import append

        return append(self, other)

    def inv(self, *, atol=None, rtol=None):
        """Inverse system (see :func:`descriptor.inv`)."""
        from .interconnect import inv

        return inv(self, atol=atol, rtol=rtol)

    def to_ss(self, *, atol=None, rtol=None):
        """Exactly equal ``control.StateSpace`` (see :func:`descriptor.to_ss`)."""
        from .convert import to_ss

        return to_ss(self, atol=atol, rtol=rtol)

    def to_tf(self, *, atol=None, rtol=None):
        """Exactly equal ``control.TransferFunction`` (see :func:`descriptor.to_tf`)."""
        from .convert import to_tf

        return to_tf(self, atol=atol, rtol=rtol)

    def minreal(self, tol=None):
        """Minimal realization (see :func:`descriptor.minimal_realization`).

        Called by ``control.minimal_realization(sys, tol)``; ``tol`` is a relative tolerance.
        """
        from .realization import minimal_realization

        return minimal_realization(self, tol)

    def sample(
        self,
        Ts,
        method="zoh",
        alpha=None,
        prewarp_frequency=None,
        name=None,
        copy_names=True,
        **kwargs,
    ):
        """Discretize with sampling time ``Ts`` (see :func:`descriptor.sample_system`).

        Called by ``control.sample_system(sys, Ts, ...)`` (python-control's signature).
        """
        from .discretization import sample_system

        return sample_system(
            self,
            Ts,
            method,
            alpha=alpha,
            prewarp_frequency=prewarp_frequency,
            name=name,
            copy_names=copy_names,
            **kwargs,
        )


def dss(
    *args, dt=_DEFAULT_DT, inputs=None, outputs=None, states=None, name=None, atol=None, rtol=None
):
    """dss(A, B, C, D, E, dt=0, *, inputs=None, outputs=None, states=None, name=None)

    Create a descriptor system ``E x' = A x + B u, y = C x + D u`` (MATLAB's order).

    Also ``dss(sys)`` converts a ``control.StateSpace`` (``E = I``), a
    ``control.TransferFunction`` (proper or improper, SISO or MIMO: an exact descriptor
    realization, see :func:`descriptor.convert.tf_to_dss`) or copies a
    ``DescriptorStateSpace``.

    Parameters
    ----------
    A, B, C, D, E : array_like
        System matrices; ``A`` and ``E`` are n x n, ``B`` n x m, ``C`` p x n, ``D`` p x m
        (scalar 0 broadcast).  ``E`` must be a matrix: a scalar in its place is rejected,
        since python-control's ``ss(A, B, C, D, dt)`` puts the sampling time there.
    dt : None, True or float, optional
        Timebase (keyword, or a 6th positional argument as in MATLAB's ``dss``): 0
        continuous (default), True or a positive sampling time for discrete time.  With
        ``dss(sys)`` the timebase of ``sys`` is kept unless given.
    inputs, outputs, states : int or list of str, optional
        Signal names.  With ``dss(sys)`` the names of ``sys`` are kept.
    name : str, optional
        System name.  ``dss(sys)`` keeps the name of a descriptor system and, as
        python-control's ``ss(tf)``, appends ``$converted`` to a non-generic name of a
        converted ``StateSpace`` or ``TransferFunction``.
    atol, rtol : float, optional
        Tolerances of the regularity test.

    Returns
    -------
    DescriptorStateSpace

    Raises
    ------
    ArgumentError
        Wrong number or type of arguments, a scalar where ``E`` belongs, a bad ``dt``.
    DimensionError, NonFiniteError, ComplexDataError
        Malformed matrices (the message names the matrix and the expected shape).
    SingularPencilError
        The pencil ``sE - A`` is not regular.

    Notes
    -----
    Regularity is decided once, at the threshold ``max(atol, rtol * max(||A||_1,
    ||E||_1))`` of the tolerance policy (:mod:`descriptor.tolerance`), as described in
    :class:`DescriptorStateSpace`; conversions of ``StateSpace`` and ``TransferFunction``
    objects are regular by construction and are not tested.  A pencil judged singular is
    not balanced behind the user's back (a diagonal scaling cannot tell a small entry that
    is data from one that is rounding noise), but the error says when it would be regular
    once its rows and columns are balanced (:func:`descriptor.pencil.balance_pencil`, an
    exact diagonal equivalence): then the units of the data may be the problem, and the
    system can be built from the balanced matrices.

    References
    ----------
    G. C. Verghese, B. C. Levy, T. Kailath, "A generalized state-space for singular
    systems", IEEE Trans. Automat. Control 26 (1981) 811-831.
    MATLAB Control System Toolbox documentation, ``dss`` (the argument order
    ``dss(A, B, C, D, E)``, ``dss(A, B, C, D, E, Ts)``).
    python-control documentation, ``control.ss`` (timebase ``dt`` and signal names).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> G = ds.dss((s**3 + 1) / (s + 2))          # improper: a descriptor realization
    >>> abs(complex(G(1j)) - complex(((s**3 + 1) / (s + 2))(1j))) < 1e-12
    True
    >>> P = ds.dss([[-1]], [[1]], [[1]], [[0]], [[1]], dt=0.1, name='P')
    >>> P.dt, P.name
    (0.1, 'P')
    """
    names = {"inputs": inputs, "outputs": outputs, "states": states, "name": name}
    if len(args) == 1:
        from control import StateSpace, TransferFunction

        sys = args[0]
        if isinstance(sys, DescriptorStateSpace):
            defaults = {
                "name": sys.name,
                "inputs": sys.input_labels,
                "outputs": sys.output_labels,
                "states": sys.state_labels,
            }
            A, B, C, D, E = sys._data()
        elif isinstance(sys, StateSpace):
            defaults = converted_names(sys)
            n = sys.nstates
            A, B, C, D, E = system_data(sys.A, sys.B, sys.C, sys.D, np.eye(n))
        elif isinstance(sys, TransferFunction):
            from .convert import tf_to_dss

            realization = tf_to_dss(sys)
            defaults = converted_names(sys)
            defaults["states"] = None
            A, B, C, D, E = realization._data()
        else:
            raise ArgumentError(
                "dss(sys) needs a DescriptorStateSpace, control.StateSpace or "
                f"control.TransferFunction, got {type(sys).__name__}"
            )
        merged = {k: (v if v is not None else defaults.get(k)) for k, v in names.items()}
        return DescriptorStateSpace._from_arrays(
            A,
            B,
            C,
            D,
            E,
            sys.dt if dt is _DEFAULT_DT else _check_dt(dt),
            check_regular=False,
            names=merged,
        )
    if len(args) == 6:
        if dt is not _DEFAULT_DT:
            raise ArgumentError("dt given twice (6th positional argument and keyword)")
        *args, dt = args
    if len(args) == 4:
        raise ArgumentError(
            "dss(A, B, C, D, E) needs E (MATLAB's order); for E = I pass numpy.eye(n), or "
            "convert a state-space system with dss(control.ss(A, B, C, D))"
        )
    if len(args) != 5:
        raise ArgumentError(
            f"dss takes (A, B, C, D, E[, dt]) or (sys), got {len(args)} positional arguments"
        )
    return DescriptorStateSpace(
        *args, dt=dt, inputs=inputs, outputs=outputs, states=states, name=name, atol=atol, rtol=rtol
    )
