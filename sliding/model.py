"""Constrained rigid robots built from a symbolic description.

A :class:`ConstrainedRobot` is an ``n``-joint rigid robot whose end-effector obeys ``m``
holonomic constraints.  From the kinetic and potential energy (or the inertia matrix and
the potential), the forward kinematics and the constraint it *derives* with sympy

* the inertia matrix ``D(q)``, the Coriolis/centrifugal matrix ``B(q, q')`` from the
  Christoffel symbols (so that ``D' - 2B`` is skew-symmetric, Property 2 of the paper),
  and the gravity vector ``G(q) = dV/dq``;
* the constraint ``psi(q) = phi(H(q))``, its Jacobian ``J(q)`` and ``J'(q, q')``;
* the regressor ``Y(q, q', v, a)`` with ``D a + B(q, q') v + G = Y alpha`` (Property 1,
  checked: the construction fails with :class:`~sliding.exceptions.ParameterLinearityError`
  when the dynamics are not linear in the declared parameters);
* the partition into independent coordinates ``q1`` and dependent ones ``q2`` (``J2``
  invertible at the operating point), ``L(q) = P [I; -J2^-1 J1]`` from the implicit
  function theorem (no explicit ``sigma``), ``L'`` by symbolic differentiation, the reduced
  model (14) with ``B1 = D L' + B L`` and the reduced regressor ``Y1(q, q', qr1', qr1'')``
  of Property 3 (``dY1/dalpha`` of the left-hand side of (18)).

The expressions are turned into numeric functions once, at construction
(``sympy.lambdify`` with ``cse=True`` and the numpy printer; the scalar elementary
functions are bound to :mod:`math` and the functions are called with Python floats, which
halves the cost of a call against numpy scalars -- see ``benchmarks/bench_sliding.py``).
The symbolic expressions stay available in :attr:`ConstrainedRobot.symbolic` and
:attr:`ConstrainedRobot.reduced_symbolic`.  Derived and compiled models are cached by their
symbolic description (the numeric constants are arguments of the compiled code), so
building the same robot twice, or with other lengths, costs a few milliseconds.  Small
constraint expressions are ``trigsimp``-ed first (the paper's circle becomes its (28)).

Sign convention: the equations of motion are

.. math::

    D(q)\\,\\ddot q + B(q,\\dot q)\\,\\dot q + G(q) = u + J(q)^T \\lambda ,
    \\qquad \\psi(q) = 0,

with ``lambda`` the Lagrange multipliers (``f = J^T lambda`` is the joint-space constraint
force, (7) of the paper).
"""

import math

import numpy as np
import scipy.linalg as sla
import sympy as sp

from descriptor.tolerance import default_rtol

from ._numerics import as_positive, as_vector, solve_small
from .derivation import (
    _as_column,
    _as_symbols,
    _compile,
    _compile_reduced,
    _derive,
    _reduce,
)
from .exceptions import (
    ArgumentError,
    DimensionError,
    ModelError,
    OffManifoldError,
    SimulationError,
    SingularPartitionError,
)

__all__ = ["ConstrainedRobot"]

#: Cache of derived and compiled models, keyed by the symbolic description.
_MODEL_CACHE = {}
#: Cache of reduced models, keyed by (model key, independent coordinates).
_PARTITION_CACHE = {}


# --------------------------------------------------------------------------- the model


class ConstrainedRobot:
    """An ``n``-joint rigid robot with ``m`` holonomic end-effector constraints.

    Parameters
    ----------
    coordinates : sequence of sympy.Symbol, length n
        Joint coordinates ``q``.
    parameters : sequence of sympy.Symbol, length r
        The parameters ``alpha`` in which the dynamics are linear (masses, grouped
        inertia parameters such as the paper's ``alpha, beta, eta``).
    kinetic_energy : sympy.Expr, optional
        ``T(q, q')``, a quadratic form in ``velocities``.  Give this or ``inertia``.
    velocities : sequence of sympy.Symbol, optional
        The velocity symbols used in ``kinetic_energy`` (required with it; created as
        ``<q>_dot`` otherwise).
    inertia : (n, n) sympy matrix, optional
        The inertia matrix ``D(q)`` instead of the kinetic energy.
    potential_energy : sympy.Expr, optional
        ``V(q)`` (default 0).
    constraint : sequence of sympy.Expr, length m
        ``phi(p)`` in the ``position`` symbols when ``kinematics`` is given, otherwise
        ``psi(q)`` directly.
    kinematics : sequence of sympy.Expr, optional
        Forward kinematics ``p = H(q)``.
    position : sequence of sympy.Symbol, optional
        The symbols ``p`` used in ``constraint`` (required with ``kinematics``).
    constants : mapping of sympy.Symbol to float, optional
        Numeric values of every other symbol (lengths, gravity, radius, ...).  They are
        arguments of the compiled functions, not baked in, so models that differ only in
        these values share the compiled code.
    nominal : sequence of float, optional
        Default parameter values used when a numeric method gets no ``alpha``.  With an
        ``operating_point`` they must give a positive definite ``D`` there
        (:meth:`check_inertia`).
    operating_point : sequence of float, optional
        A configuration on the manifold (checked) at which the partition is chosen.
    independent : sequence of int, optional
        Indices of the independent coordinates ``q1`` (length ``n - m``).  By default the
        dependent coordinates are the ``m`` columns chosen first by a QR factorization with
        column pivoting of ``J(operating_point)`` (the best-conditioned ``J2``).
    name : str, optional
    constraint_tol : float, optional
        Largest ``|psi(q)|`` accepted on the manifold (default ``1e-8``).
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``J`` and ``J2`` (the toolbox policy of
        :mod:`descriptor.tolerance`: ``max(atol, rtol * ||J||_1)``, by default
        ``rtol = descriptor.tolerance.default_rtol(n)``, ``100 n eps``).  ``||J||_1`` is
        the geometry's own scale: the largest 1-norm of ``J`` at the operating point and at
        four fixed configurations within one unit of it, so that a Jacobian that vanishes
        at a singular operating point is not judged relative to itself.

    Raises
    ------
    ModelError
        Malformed description (unknown symbols, a kinetic energy that is not a quadratic
        form in the velocities, a non-symmetric inertia matrix, missing arguments).
    ParameterLinearityError
        The dynamics are not linear and homogeneous in ``parameters``.
    OffManifoldError
        ``operating_point`` violates the constraint.
    SingularPartitionError
        ``J`` has not full row rank at the operating point, or the chosen ``J2`` is
        singular there.
    DimensionError, ArgumentError
        Wrong lengths or values of ``operating_point``, ``independent``, ``nominal``
        (``nominal`` whose inertia matrix is not positive definite at the operating point).

    Notes
    -----
    ``B`` comes from the Christoffel symbols, which makes ``D' - 2B`` skew-symmetric
    (Property 2); ``L`` satisfies ``J L = 0`` (Property 5) because
    ``J P [I; -J2^-1 J1] = J1 - J2 J2^-1 J1 = 0``, so ``sigma`` of (10) is never needed
    explicitly; ``L' = sum_k dL/dq_k q'_k`` is differentiated symbolically (it equals
    ``P [0; -J2^-1 J' L]``, from differentiating ``J L = 0``).  The reduced regressor is
    ``Y1 = d/dalpha (D L qr1'' + B1 qr1' + G)``; it equals the regressor of the full model
    at ``v = L qr1'``, ``a = L qr1'' + L' qr1'`` since
    ``D L qr1'' + (D L' + B L) qr1' + G = D a + B v + G``.  ``L`` is a function of the full
    ``q`` (on the manifold it is the ``L(q1)`` of (11)); the controller evaluates it at the
    measured joints.

    References
    ----------
    J.-J. E. Slotine and W. Li, *Applied Nonlinear Control*, Prentice Hall, 1991, Ch. 9
    (Christoffel symbols, skew-symmetry, linear parametrization).  N. H. McClamroch and
    D. Wang, "Feedback stabilization and tracking of constrained robots", IEEE TAC 33(5),
    1988 (reduced model by the implicit function theorem).

    Examples
    --------
    Two prismatic joints move a point mass that is held on the line ``x = y``:

    >>> import sympy as sp
    >>> from sliding import ConstrainedRobot
    >>> x, y, dx, dy, mass, g = sp.symbols("x y dx dy mass g")
    >>> robot = ConstrainedRobot(
    ...     [x, y], [mass], velocities=[dx, dy],
    ...     kinetic_energy=mass * (dx**2 + dy**2) / 2, potential_energy=mass * g * y,
    ...     constraint=[x - y], constants={g: 9.81}, operating_point=[0.0, 0.0])
    >>> robot.n, robot.m, robot.independent, robot.dependent
    (2, 1, (1,), (0,))
    >>> robot.L([0.0, 0.0]).ravel().tolist()
    [1.0, 1.0]
    """

    def __init__(
        self,
        coordinates,
        parameters,
        *,
        kinetic_energy=None,
        velocities=None,
        inertia=None,
        potential_energy=0,
        constraint,
        kinematics=None,
        position=None,
        constants=None,
        nominal=None,
        operating_point=None,
        independent=None,
        name="robot",
        constraint_tol=1e-8,
        atol=None,
        rtol=None,
    ):
        q = _as_symbols(coordinates, "coordinates")
        params = _as_symbols(parameters, "parameters")
        n = len(q)
        if n == 0:
            raise ModelError("the robot needs at least one coordinate")
        if not params:
            raise ModelError("at least one parameter is needed (the dynamics are Y alpha)")
        if (kinetic_energy is None) == (inertia is None):
            raise ModelError("give exactly one of kinetic_energy and inertia")
        if velocities is None:
            if kinetic_energy is not None:
                raise ModelError("kinetic_energy needs the velocity symbols (velocities=...)")
            dq = tuple(sp.Symbol(f"{s.name}_dot") for s in q)
        else:
            dq = _as_symbols(velocities, "velocities")
            if len(dq) != n:
                raise ModelError(f"{n} coordinates need {n} velocities, got {len(dq)}")
        constants = {} if constants is None else dict(constants)
        consts = _as_symbols(constants.keys(), "constants")
        overlap = (
            set(q) & set(dq)
            | (set(q) | set(dq)) & set(params)
            | set(consts) & (set(q) | set(dq) | set(params))
        )
        if overlap:
            raise ModelError(f"symbols used in two roles: {sorted(map(str, overlap))}")
        # constraint
        H = None
        if kinematics is not None:
            if position is None:
                raise ModelError("kinematics needs the position symbols (position=...)")
            p_syms = _as_symbols(position, "position")
            H = _as_column(kinematics, "kinematics")
            if H.shape[0] != len(p_syms):
                raise ModelError(
                    f"kinematics has {H.shape[0]} entries but position has {len(p_syms)} symbols"
                )
            phi = _as_column(constraint, "constraint")
            psi = sp.ImmutableMatrix(phi.xreplace(dict(zip(p_syms, H, strict=True))))
        else:
            if position is not None:
                raise ModelError("position symbols are only used together with kinematics")
            psi = _as_column(constraint, "constraint")
        m = psi.shape[0]
        if not 1 <= m < n:
            raise ModelError(f"need 1 <= m < n constraints, got m={m} for n={n} coordinates")
        T_in = None if kinetic_energy is None else sp.sympify(kinetic_energy)
        D_in = None if inertia is None else sp.ImmutableMatrix(inertia)
        V_in = sp.sympify(potential_energy)
        allowed = set(q) | set(dq) | set(params) | set(consts)
        used = set().union(*(e.free_symbols for e in (T_in, D_in, V_in, psi, H) if e is not None))
        unknown = used - allowed
        if unknown:
            raise ModelError(
                f"symbols without a role or value: {sorted(map(str, unknown))}; declare them "
                "as coordinates, velocities, parameters or constants"
            )
        key = sp.srepr((q, dq, params, consts, T_in, D_in, V_in, psi, H))
        cached = _MODEL_CACHE.get(key)
        if cached is None:
            sym = _derive(q, dq, params, consts, T_in, D_in, V_in, psi, H)
            cached = (sym, _compile(sym))
            _MODEL_CACHE[key] = cached
        self._sym, self._f = cached
        self._key = key
        self.name = str(name)
        self.n, self.m, self.r = n, m, len(params)
        try:
            self._c = np.array([float(constants[s]) for s in consts], dtype=float)
        except (TypeError, ValueError):
            raise ModelError("constants must map symbols to real numbers") from None
        if not np.all(np.isfinite(self._c)):
            raise ModelError("constants must be finite numbers")
        self._cl = self._c.tolist()
        self._constants = {s: float(constants[s]) for s in consts}
        self.nominal = None if nominal is None else as_vector(nominal, self.r, "nominal")
        self.constraint_tol = as_positive(constraint_tol, "constraint_tol")
        self._atol, self._rtol = atol, rtol
        if (atol is not None and atol < 0) or (rtol is not None and rtol < 0):
            raise ArgumentError(f"tolerances must be nonnegative, got atol={atol}, rtol={rtol}")
        self._tol_abs = 0.0 if atol is None else float(atol)
        if rtol is None:
            rtol = 0.0 if self._tol_abs > 0 else default_rtol(n)
        self._tol_rel = float(rtol)
        self.operating_point = None
        self._J_scale = 0.0
        if operating_point is not None:
            q0 = as_vector(operating_point, n, "operating_point")
            self.check_on_manifold(q0)
            self.operating_point = q0
            if self.nominal is not None:
                self.check_inertia(q0, self.nominal, name="nominal")
            # the scale of the rank decisions on J and J2 (one threshold per problem)
            self._J_scale = self._jacobian_scale(q0)
        self._set_partition(independent)

    def _jacobian_scale(self, q0):
        """The size of ``J`` for this geometry: ``max ||J(q)||_1`` over ``q0`` and four
        fixed configurations ``q0 + d`` (``d`` with entries in ``[-1, 1]``).

        The rank decisions on ``J`` and ``J2`` are relative to this number.  Taken at
        ``q0`` alone it would vanish with ``J(q0)`` at a singular operating point (the
        paper's arm folded, ``q2* = pi``: ``||J(q0)|| ~ 1e-16``, rank "full" relative to
        itself); at generic configurations nearby it is the size the geometry gives ``J``
        (``2 l1 l2`` for the paper's circle).  Samples where ``psi`` is undefined or not
        finite are skipped.
        """
        scale = float(np.max(np.sum(np.abs(self.jacobian(q0)), axis=0)))
        # fixed offsets (the same for every robot with n joints): a reproducible scale
        for d in np.random.default_rng(0).uniform(-1.0, 1.0, (4, self.n)):
            try:
                J = self._k_psiJ(q0 + d)[1]
            except (ArithmeticError, ValueError, TypeError):
                continue
            norm1 = float(np.max(np.sum(np.abs(np.asarray(J, dtype=float)), axis=0)))
            if math.isfinite(norm1):
                scale = max(scale, norm1)
        return scale

    # ---------------------------------------------------------------- partition

    def _set_partition(self, independent):
        n, m = self.n, self.m
        if independent is None:
            if self.operating_point is None:
                raise ArgumentError(
                    "give operating_point (to choose the independent coordinates) or independent"
                )
            J0 = self.jacobian(self.operating_point)
            _, R, piv = sla.qr(J0, pivoting=True)
            tol = max(self._tol_abs, self._tol_rel * self._J_scale)
            rank = int(np.sum(np.abs(np.diag(R)) > tol))
            if rank < m:
                raise SingularPartitionError(
                    f"the constraint Jacobian has rank {rank} < m = {m} at the operating "
                    "point (redundant constraints or a singular configuration)"
                )
            dependent = tuple(sorted(int(i) for i in piv[:m]))
            indep = tuple(i for i in range(n) if i not in dependent)
        else:
            try:
                indep = tuple(int(i) for i in independent)
            except (TypeError, ValueError):
                raise ArgumentError(
                    f"independent must be a sequence of indices, got {independent!r}"
                ) from None
            if len(indep) != n - m:
                raise DimensionError(
                    f"independent must list n - m = {n - m} coordinates, got {len(indep)}"
                )
            if len(set(indep)) != len(indep) or any(not 0 <= i < n for i in indep):
                raise ArgumentError(
                    f"independent must be distinct indices in 0..{n - 1}, got {indep}"
                )
            dependent = tuple(i for i in range(n) if i not in indep)
        self.independent = indep
        self.dependent = dependent
        self._i1 = np.array(indep, dtype=int)
        self._i2 = np.array(dependent, dtype=int)
        self._i1l = list(indep)
        self._i2l = list(dependent)
        if self.operating_point is not None:
            self._check_J2(self.jacobian(self.operating_point))
        pkey = (self._key, indep)
        cached = _PARTITION_CACHE.get(pkey)
        if cached is None:
            J2 = sp.Matrix(self._sym.J)[:, list(dependent)]
            singular = sp.expand(J2.det()) == 0
            if not singular:
                red = _reduce(self._sym, indep, dependent)
                singular = red.L.has(sp.zoo, sp.nan, sp.oo)
            if singular:
                raise SingularPartitionError(
                    f"J2 (columns {dependent} of the constraint Jacobian) is singular at every "
                    "configuration: these coordinates cannot be the dependent ones",
                    dependent=dependent,
                )
            cached = (red, _compile_reduced(self._sym, red))
            _PARTITION_CACHE[pkey] = cached
        self._red, (self._f_lkin, self._f_lkin1, self._f_ctrl) = cached

    def with_partition(self, independent):
        """The same robot (shared compiled code) with other independent coordinates."""
        other = object.__new__(type(self))
        other.__dict__.update(self.__dict__)
        other._set_partition(independent)
        return other

    # ---------------------------------------------------------------- symbolic access

    @property
    def symbolic(self):
        """The :class:`~sliding.derivation.SymbolicModel` (constants as symbols, see
        :attr:`constants`)."""
        return self._sym

    @property
    def constants(self):
        """Mapping of the constant symbols to their numeric values."""
        return dict(self._constants)

    @property
    def parameters(self):
        """The parameter symbols ``alpha``."""
        return self._sym.parameters

    def substitutions(self, alpha=None):
        """Substitution dict ``{constant: value, parameter: value}`` for the expressions."""
        subs = dict(self._constants)
        subs.update(zip(self._sym.parameters, map(float, self._alpha(alpha)), strict=True))
        return subs

    @property
    def reduced_symbolic(self):
        """The :class:`~sliding.derivation.ReducedSymbolicModel` of the current partition."""
        return self._red

    # ---------------------------------------------------------------- numerics

    def _alpha(self, alpha):
        if alpha is None:
            if self.nominal is None:
                raise ArgumentError(f"{self.name} has no nominal parameters: pass alpha")
            return self.nominal
        return as_vector(alpha, self.r, "alpha")

    def _q(self, q):
        return as_vector(q, self.n, "q")

    def _dq(self, dq):
        return as_vector(dq, self.n, "dq")

    # fast kernels (validated float arrays in; used by the controller and the plant) ----

    def _k_plant(self, q, dq, p_list):
        D, h, J, c, psi = self._f["plant"](q.tolist(), dq.tolist(), p_list, self._cl)
        return D, h[0], J, c[0], psi[0]

    def _k_psiJ(self, q):
        psi, J = self._f["psiJ"](q.tolist(), self._cl)
        return psi[0], J

    def _k_Y(self, q, dq, v, a):
        return self._f["Y"](q.tolist(), dq.tolist(), v.tolist(), a.tolist(), self._cl)

    def _k_D(self, q, p_list):
        return self._f["D"](q.tolist(), p_list, self._cl)

    def _check_J2(self, J):
        """Raise :class:`SingularPartitionError` if ``J2`` is singular (toolbox rank policy).

        The threshold is ``max(atol, rtol * max(||J||_1, ||J(q0)||_1))`` with ``q0`` the
        operating point (the scale of the problem, so that a Jacobian that vanishes as a
        whole is not declared full rank relative to itself); for ``m = 1`` the singular
        value of ``J2`` is ``|J2|``, for ``m > 1`` it is computed by an SVD.
        """
        Jl = J.tolist()
        if self.m == 1:  # one row: the column sums are the entries (the hot path)
            norm1 = max(map(abs, Jl[0]))
        else:
            norm1 = max(sum(abs(row[j]) for row in Jl) for j in range(self.n))
        tol = max(self._tol_abs, self._tol_rel * max(norm1, self._J_scale))
        if self.m == 1:
            ok = abs(Jl[0][self._i2l[0]]) > tol
        else:
            ok = float(sla.svdvals(J[:, self._i2])[-1]) > tol
        if not ok:
            raise SingularPartitionError(
                f"J2 (columns {self.dependent} of the constraint Jacobian) is singular at this "
                "configuration: these coordinates cannot be the dependent ones here",
                dependent=self.dependent,
            )

    def _k_ctrl(self, q, dq, dqr, ddqr):
        """``(J, L, Y1(q, q', qr1', qr1''))`` in one call (the sliding-mode law's kernel)."""
        try:
            J, L, Y1 = self._f_ctrl(q.tolist(), dq.tolist(), dqr.tolist(), ddqr.tolist(), self._cl)
        except ZeroDivisionError:
            self._check_J2(self._k_psiJ(q)[1])
            raise  # pragma: no cover - _check_J2 raises first
        self._check_J2(J)
        return J, L, Y1

    def _k_L_Ldot_on(self, q, dq1):
        """``(J, L, L')`` at ``q`` with ``q' = L q1'`` (a point moving on the manifold)."""
        try:
            J, L, Ld = self._f_lkin1(q.tolist(), dq1.tolist(), self._cl)
        except ZeroDivisionError:
            self._check_J2(self._k_psiJ(q)[1])
            raise  # pragma: no cover - _check_J2 raises first
        self._check_J2(J)
        return J, L, Ld

    def _k_L_Ldot(self, q, dq):
        """``(J, L, L')`` at ``(q, q')`` from the compiled symbolic ``L`` and ``L'``."""
        try:
            J, Jd, L, Ld = self._f_lkin(q.tolist(), dq.tolist(), self._cl)
        except ZeroDivisionError:
            J = self._k_psiJ(q)[1]
            self._check_J2(J)
            raise  # pragma: no cover - _check_J2 raises first
        self._check_J2(J)
        return J, L, Ld

    # public numerics -------------------------------------------------------------

    def inertia(self, q, alpha=None):
        """Inertia matrix ``D(q)``, shape (n, n).

        ``D`` is linear in ``alpha`` and evaluated for any ``alpha`` (its columns for the
        unit vectors, say); whether ``alpha`` is a physical parameter set (``D`` positive
        definite) is checked by :meth:`check_inertia`, which the simulators call.
        """
        return self._k_D(self._q(q), self._alpha(alpha).tolist())

    def coriolis(self, q, dq, alpha=None):
        """Coriolis/centrifugal matrix ``B(q, q')`` (Christoffel form), shape (n, n)."""
        return self._f["B"](
            self._q(q).tolist(), self._dq(dq).tolist(), self._alpha(alpha).tolist(), self._cl
        )

    def gravity(self, q, alpha=None):
        """Gravity vector ``G(q)``, shape (n,)."""
        return self._f["G"](self._q(q).tolist(), self._alpha(alpha).tolist(), self._cl)[0]

    def bias(self, q, dq, alpha=None):
        """``B(q, q') q' + G(q)``, shape (n,)."""
        return self.plant_terms(q, dq, alpha)[1]

    def plant_terms(self, q, dq, alpha=None):
        """``(D, B q' + G, J, J' q', psi)`` in one call (the simulator's kernel)."""
        return self._k_plant(self._q(q), self._dq(dq), self._alpha(alpha).tolist())

    def constraint(self, q):
        """Constraint residual ``psi(q)``, shape (m,)."""
        return self._k_psiJ(self._q(q))[0]

    def jacobian(self, q):
        """Constraint Jacobian ``J(q) = d psi / dq``, shape (m, n)."""
        return self._k_psiJ(self._q(q))[1]

    def jacobian_dot(self, q, dq):
        """``J'(q, q') = sum_k dJ/dq_k q'_k``, shape (m, n)."""
        return self._f["kin"](self._q(q).tolist(), self._dq(dq).tolist(), self._cl)[1]

    def forward_kinematics(self, q):
        """``p = H(q)`` (only when the model was built with ``kinematics``)."""
        if "H" not in self._f:
            raise ArgumentError(f"{self.name} was built without forward kinematics")
        return self._f["H"](self._q(q).tolist(), self._cl)[0]

    def energy(self, q, dq, alpha=None):
        """Kinetic and potential energy ``(T, V)``."""
        T, V = self._f["energy"](
            self._q(q).tolist(), self._dq(dq).tolist(), self._alpha(alpha).tolist(), self._cl
        )
        return float(T), float(V)

    def regressor(self, q, dq, v, a):
        """``Y(q, q', v, a)`` with ``D a + B(q, q') v + G = Y alpha``, shape (n, r)."""
        n = self.n
        return self._k_Y(self._q(q), self._dq(dq), as_vector(v, n, "v"), as_vector(a, n, "a"))

    def L(self, q):
        """``L(q) = P [I; -J2^-1 J1]``, shape (n, n - m) (the matrix of (11))."""
        q = self._q(q)
        return self._k_L_Ldot(q, np.zeros(self.n))[1]

    def L_dot(self, q, dq):
        """``L'(q, q') = P [0; -J2^-1 J' L]``, shape (n, n - m)."""
        return self._k_L_Ldot(self._q(q), self._dq(dq))[2]

    def reduced_regressor(self, q, dq, dqr1, ddqr1):
        """``Y1(q, q', qr1', qr1'')`` with ``D L qr1'' + B1 qr1' + G = Y1 alpha`` (18)."""
        k = self.n - self.m
        q, dq = self._q(q), self._dq(dq)
        dqr1, ddqr1 = as_vector(dqr1, k, "dqr1"), as_vector(ddqr1, k, "ddqr1")
        _, L, Ld = self._k_L_Ldot(q, dq)
        return self._k_Y(q, dq, L @ dqr1, L @ ddqr1 + Ld @ dqr1)

    # manifold --------------------------------------------------------------------

    def check_inertia(self, q, alpha=None, *, name="alpha"):
        """Raise :class:`ArgumentError` unless ``D(q, alpha)`` is positive definite.

        Parameters
        ----------
        q : sequence of float
            The configuration (the initial one of a simulation, the operating point).
        alpha : sequence of float, optional
            The parameters (default ``nominal``).
        name : str, optional
            The argument named in the message.

        Returns
        -------
        float
            The smallest eigenvalue of ``D`` relative to ``||D||_2``.

        Raises
        ------
        ArgumentError
            The smallest eigenvalue of the symmetric ``D`` is not above
            ``default_rtol(n) ||D||_2`` (``100 n eps`` of the matrix's own scale, the
            toolbox's tolerance policy): no physical arm has these parameters (a negative
            or zero mass or inertia), and the constrained dynamics would be meaningless
            or singular.
        DimensionError, NonFiniteError
            ``q`` or ``alpha`` of the wrong length or not finite.

        Examples
        --------
        >>> from sliding import paper
        >>> robot = paper.robot()
        >>> robot.check_inertia(robot.operating_point, [0.8, 0.32, 0.4]) > 0
        True
        >>> robot.check_inertia(robot.operating_point, [-1.0, 0.0, 0.0])
        Traceback (most recent call last):
        ...
        sliding.exceptions.ArgumentError: alpha = [-1.0, 0.0, 0.0] is not a physical ...
        """
        q = self._q(q)
        a = self._alpha(alpha)
        D = np.asarray(self._k_D(q, a.tolist()), dtype=float)
        ev = np.linalg.eigvalsh(0.5 * (D + D.T))
        scale = float(np.max(np.abs(ev)))
        if not ev[0] > default_rtol(self.n) * scale:
            raise ArgumentError(
                f"{name} = {a.tolist()} is not a physical parameter set for {self.name}: the "
                f"inertia matrix D(q) at q = {q.tolist()} is not positive definite (smallest "
                f"eigenvalue {ev[0]:.3g}, ||D||_2 = {scale:.3g}); masses and inertias must be "
                "positive"
            )
        return float(ev[0] / scale)

    def check_on_manifold(self, q, dq=None, *, tol=None):
        """Raise :class:`OffManifoldError` unless ``psi(q) = 0`` (and ``J q' = 0``)."""
        tol = self.constraint_tol if tol is None else as_positive(tol, "tol", allow_zero=True)
        q = self._q(q)
        res = float(np.max(np.abs(self.constraint(q))))
        if res > tol:
            raise OffManifoldError(
                f"the configuration {q.tolist()} is off the constraint manifold: "
                f"|psi(q)| = {res:.3g} > {tol:.3g}",
                residual=res,
            )
        if dq is not None:
            dq = as_vector(dq, self.n, "dq")
            J = self.jacobian(q)
            vres = float(np.max(np.abs(J @ dq)))
            vtol = tol * max(1.0, float(np.max(np.abs(J))) * float(np.max(np.abs(dq))))
            if vres > vtol:
                raise OffManifoldError(
                    f"the velocity {dq.tolist()} violates J(q) q' = 0: |J q'| = {vres:.3g}",
                    residual=vres,
                )

    def complete(self, q1, guess=None, *, tol=1e-13, maxiter=50):
        """Configuration on the manifold with the independent coordinates ``q1``.

        Solves ``psi(q) = 0`` for the dependent coordinates ``q2 = sigma(q1)`` by Newton's
        method from ``guess`` (default: the operating point).

        Raises
        ------
        OffManifoldError
            Newton's method does not converge (no solution near ``guess``).
        SingularPartitionError
            ``J2`` becomes singular on the way.
        """
        q1 = as_vector(q1, self.n - self.m, "q1")
        if guess is None:
            if self.operating_point is None:
                raise ArgumentError("complete() needs a guess (the robot has no operating point)")
            guess = self.operating_point
        q = self._q(guess).copy()
        q[self._i1] = q1
        return self._newton_dependent(q, tol, maxiter)

    def _newton_dependent(self, q, tol=1e-13, maxiter=50, return_jacobian=False):
        res = np.inf
        for _ in range(maxiter):
            psi, J = self._k_psiJ(q)
            res = max(abs(v) for v in psi.tolist())
            scale = 1.0 + max(abs(v) for v in q.tolist())
            if res <= tol * scale:
                return (q, J) if return_jacobian else q
            self._check_J2(J)
            step = solve_small(J[:, self._i2], psi)
            q[self._i2] -= step
            if max(map(abs, step.tolist())) <= tol * scale:
                return (q, self._k_psiJ(q)[1]) if return_jacobian else q
        raise OffManifoldError(
            f"no point of the manifold found near {q.tolist()} (|psi| = {res:.3g})",
            residual=res,
        )

    def accelerations(self, q, dq, u, alpha=None, *, baumgarte=0.0):
        """Solve the constrained dynamics for ``(q'', lambda)``.

        ``[[D, -J^T], [J, 0]] [q''; lambda] = [u - B q' - G; -J' q' - 2 w J q' - w^2 psi]``
        with ``w = baumgarte`` (0: the exact acceleration-level constraint).

        Raises
        ------
        SimulationError
            The KKT matrix is singular (``J`` rank-deficient or ``D`` singular).
        """
        q, dq = self._q(q), self._dq(dq)
        D, h, J, c, psi = self.plant_terms(q, dq, alpha)
        u = as_vector(u, self.n, "u")
        w = float(baumgarte)
        gamma = -c - 2.0 * w * (J @ dq) - w * w * psi
        return kkt_solve(D, J, u - h, gamma)

    def __repr__(self):
        return (
            f"ConstrainedRobot({self.name!r}, n={self.n}, m={self.m}, r={self.r}, "
            f"independent={self.independent}, dependent={self.dependent})"
        )


def require_robot(robot, name="robot"):
    """Raise :class:`ArgumentError` unless ``robot`` is a :class:`ConstrainedRobot`."""
    if not isinstance(robot, ConstrainedRobot):
        raise ArgumentError(
            f"{name} must be a ConstrainedRobot (e.g. sliding.paper.robot()), got "
            f"{type(robot).__name__}"
        )
    return robot


def kkt_solve(D, J, rhs_dyn, rhs_con):
    """Solve ``[[D, -J^T], [J, 0]] [x; lam] = [rhs_dyn; rhs_con]``.

    Raises
    ------
    SimulationError
        The matrix is singular.
    """
    n, m = D.shape[0], J.shape[0]
    K = np.empty((n + m, n + m))
    K[:n, :n] = D
    K[:n, n:] = -J.T
    K[n:, :n] = J
    K[n:, n:] = 0.0
    try:
        sol = solve_small(K, np.concatenate((rhs_dyn, rhs_con)))
    except np.linalg.LinAlgError:
        raise SimulationError(
            "the constrained dynamics are singular (J rank-deficient or D singular)",
            reason="singular_dynamics",
        ) from None
    return sol[:n], sol[n:]
