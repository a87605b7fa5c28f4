"""Reports of a descriptor system: controllability, observability and everything at once.

:class:`ControllabilityReport` and :class:`ObservabilityReport` are the results of
:func:`controllability_report` and :func:`observability_report` (the latter computed on the
dual system); :class:`StructureReport` combines them with the structure, the infinite poles
and the zeros (:func:`structure_report`).  The verdicts are those of the ``is_*`` functions
of :mod:`descriptor.analysis` (same thresholds, same computations).
"""

from dataclasses import dataclass

import numpy as np

from .._coerce import as_descriptor
from .._results import complex_list, format_values, frozen, yes_no
from ..pencil import PencilStructure, pencil_structure
from ..pencil._scaling import time_scale
from ..pencil.controllability import separate_uncontrollable
from ..pencil.decisions import gap_text, narrowest
from ..pencil.infinity import (
    InfinitePoleStructure,
    impulse_controllable,
    infinite_poles,
    infinite_structure,
)
from ..pencil.regularity import check_regular
from ..pencil.zeros import SystemZeros, zero_data, zeros_of
from ..tolerance import rank_tolerance
from ._common import (
    DEFAULT_OFFSET,
    check_offset,
    is_discrete,
    matrices,
    mode_floor,
    prepare_ctrb,
    unstable_mask,
)

__all__ = [
    "ControllabilityReport",
    "controllability_report",
    "ObservabilityReport",
    "observability_report",
    "StructureReport",
    "structure_report",
]


class _ModesReport:
    """Behaviour shared by :class:`ControllabilityReport` and its dual
    :class:`ObservabilityReport` (private base, no fields of its own).

    A subclass is a frozen dataclass with the fields ``n``, ``rank_E``, the rank at infinity
    (``rank_EB`` or ``rank_EC``), the finite modes (``uncontrollable_eigenvalues`` or
    ``unobservable_eigenvalues``), the R-, impulse and stabilization verdicts, ``discrete``,
    ``offset`` and ``tol``, in this order.  Its vocabulary names them: ``_ABLE``
    (``"controllable"``), ``_UNABLE`` (``"uncontrollable"``), ``_RANK`` (the rank field),
    ``_PAIR`` (the matrix of the rank, ``"[E, B]"``), ``_STAB`` (``"stabilizable"``) and
    ``_TITLE`` (the heading of ``str``).  All the texts and the dictionary follow from it.
    """

    _ABLE = _UNABLE = _RANK = _PAIR = _STAB = _TITLE = ""

    def _get(self, name):
        return getattr(self, name)

    @property
    def _modes(self):
        return self._get(f"{self._UNABLE}_eigenvalues")

    def _at_infinity(self):
        return self._get(self._RANK) == self.n

    def _complete(self):
        return self._get(f"r_{self._ABLE}") and self._at_infinity()

    def _unstable_modes(self):
        w = self._modes
        if self.offset_floor is None:  # a user's (absolute) offset
            return w[unstable_mask(w, self.discrete, self.offset)]
        return w[unstable_mask(w, self.discrete, None, self.offset_floor)]

    def to_dict(self):
        """JSON-serializable dictionary (complex numbers as ``{"re": x, "im": y}``)."""
        able, unable = self._ABLE, self._UNABLE
        return {
            "n": int(self.n),
            "rank_E": int(self.rank_E),
            self._RANK: int(self._get(self._RANK)),
            f"r_{able}": bool(self._get(f"r_{able}")),
            f"impulse_{able}": bool(self._get(f"impulse_{able}")),
            f"{able}_at_infinity": bool(self._at_infinity()),
            f"c_{able}": bool(self._complete()),
            self._STAB: bool(self._get(self._STAB)),
            f"{unable}_eigenvalues": complex_list(self._modes),
            f"unstable_{unable}_eigenvalues": complex_list(self._unstable_modes()),
            "discrete": bool(self.discrete),
            "offset": float(self.offset),
            "tol": float(self.tol),
        }

    def _lines(self):
        able, unable = self._ABLE, self._UNABLE
        return [
            f"R-{able}: {yes_no(self._get(f'r_{able}'))}; {unable} finite modes: "
            f"{format_values(self._modes)}",
            f"impulse {able}: {yes_no(self._get(f'impulse_{able}'))}",
            f"{able} at infinity (rank {self._PAIR} = {self._get(self._RANK)} of {self.n}): "
            f"{yes_no(self._at_infinity())}",
            f"C-{able}: {yes_no(self._complete())}",
            f"{self._STAB}: {yes_no(self._get(self._STAB))}",
        ]

    @property
    def narrowest_decision(self):
        """The rank decision whose threshold is closest to a singular value (or None)."""
        return narrowest(self.decisions)

    def __str__(self):
        gap = gap_text(self.decisions)
        return "\n".join(
            [f"{self._TITLE} (rank tolerance {self.tol:.3g})"]
            + ["  " + line for line in self._lines() + ([gap] if gap else [])]
        )

    def __repr__(self):
        able, unable = self._ABLE, self._UNABLE
        return (
            f"{type(self).__name__}(r_{able}={self._get(f'r_{able}')}, "
            f"impulse_{able}={self._get(f'impulse_{able}')},\n"
            f"    {able}_at_infinity={self._at_infinity()}, "
            f"c_{able}={self._complete()}, {self._STAB}={self._get(self._STAB)},\n"
            f"    {unable}_eigenvalues={format_values(self._modes)}, "
            f"n={self.n}, rank_E={self.rank_E}, {self._RANK}={self._get(self._RANK)})"
        )


@dataclass(frozen=True, eq=False, repr=False)
class ControllabilityReport(_ModesReport):
    """Controllability of a descriptor system (result of :func:`controllability_report`).

    Attributes
    ----------
    n, rank_E : int
        Order and rank of ``E``.
    rank_EB : int
        ``rank [E, B]``.
    uncontrollable_eigenvalues : ndarray of complex, read-only
        The uncontrollable finite modes (input-decoupling zeros) with multiplicity: the
        finite eigenvalues of ``[sE - A, B]``, sorted as :func:`descriptor.pencil.sort_eigenvalues`.
    r_controllable, impulse_controllable, stabilizable : bool
        The verdicts (see :func:`is_r_controllable`, :func:`is_impulse_controllable`,
        :func:`is_stabilizable`).
    discrete : bool
        True for a discrete-time system (stability region ``|z| < 1``).
    offset : float
        Stability-boundary offset used for ``stabilizable``: absolute when given by the
        user, the relative default :data:`descriptor.analysis._common.DEFAULT_OFFSET`
        otherwise (see ``offset_floor``).
    tol : float
        Rank threshold of the problem (data ``A, E`` and ``B`` scaled by a power of two to
        the norm of the pencil, so that the units of the inputs do not matter).
    offset_floor : float or None
        None for a user's (absolute) offset; otherwise the default is relative: a mode is
        stable when ``Re lambda < -(offset |lambda| + offset_floor)`` (continuous time),
        ``offset_floor`` the eigenvalue resolution ``100 n eps ||A|| / ||E||``.
    decisions : tuple of RankDecision
        The rank decisions of the verdicts (the split of ``sE - A``, the staircase of
        ``[sE - A, B]``, the ranks at infinity; see :mod:`descriptor.pencil.decisions`);
        ``str(report)`` names the narrowest.
    """

    _ABLE, _UNABLE, _RANK, _PAIR = "controllable", "uncontrollable", "rank_EB", "[E, B]"
    _STAB, _TITLE = "stabilizable", "Controllability"

    n: int
    rank_E: int
    rank_EB: int
    uncontrollable_eigenvalues: np.ndarray
    r_controllable: bool
    impulse_controllable: bool
    stabilizable: bool
    discrete: bool
    offset: float
    tol: float
    offset_floor: object = None
    decisions: tuple = ()

    @property
    def controllable_at_infinity(self):
        """``rank [E, B] = n``."""
        return self._at_infinity()

    @property
    def c_controllable(self):
        """R-controllable and controllable at infinity."""
        return self._complete()

    @property
    def unstable_uncontrollable_eigenvalues(self):
        """The uncontrollable finite modes that are not stable (they prevent
        stabilization)."""
        return self._unstable_modes()


@dataclass(frozen=True, eq=False, repr=False)
class ObservabilityReport(_ModesReport):
    """Observability of a descriptor system (result of :func:`observability_report`).

    Attributes
    ----------
    n, rank_E : int
        Order and rank of ``E``.
    rank_EC : int
        ``rank [E; C]``.
    unobservable_eigenvalues : ndarray of complex, read-only
        The unobservable finite modes (output-decoupling zeros) with multiplicity: the
        finite eigenvalues of ``[sE - A; C]``.
    r_observable, impulse_observable, detectable : bool
        The verdicts (see :func:`is_r_observable`, :func:`is_impulse_observable`,
        :func:`is_detectable`).
    discrete : bool
        True for a discrete-time system.
    offset : float
        Stability-boundary offset used for ``detectable`` (see ``offset_floor``).
    tol : float
        Rank threshold of the problem (data ``A, E`` and ``C`` scaled by a power of two to
        the norm of the pencil).
    offset_floor : float or None
        See :class:`ControllabilityReport`.
    decisions : tuple of RankDecision
        The rank decisions of the verdicts (on the dual data), see
        :class:`ControllabilityReport`.
    """

    _ABLE, _UNABLE, _RANK, _PAIR = "observable", "unobservable", "rank_EC", "[E; C]"
    _STAB, _TITLE = "detectable", "Observability"

    n: int
    rank_E: int
    rank_EC: int
    unobservable_eigenvalues: np.ndarray
    r_observable: bool
    impulse_observable: bool
    detectable: bool
    discrete: bool
    offset: float
    tol: float
    offset_floor: object = None
    decisions: tuple = ()

    @property
    def observable_at_infinity(self):
        """``rank [E; C] = n``."""
        return self._at_infinity()

    @property
    def c_observable(self):
        """R-observable and observable at infinity."""
        return self._complete()

    @property
    def unstable_unobservable_eigenvalues(self):
        """The unobservable finite modes that are not stable (they prevent detection)."""
        return self._unstable_modes()


def _ctrb_fields(p, discrete, offset, what):
    """The fields of a controllability (observability) report of the
    :class:`~descriptor.analysis._common.CtrbProblem` ``p``: decisions on the
    time-normalized data, modes and offset floor in the units of the data."""
    A, E, B, tol, ptol, c = p.A, p.E, p.B, p.tol, p.pencil_tol, p.time_scale
    sep = separate_uncontrollable(A, E, B, tol, what, ptol)
    modes = sep.uncontrollable / c
    inf = infinite_structure(A, E, B, tol)
    floor = None if offset is not None else mode_floor(p.user_A, E)
    unstable = bool(np.any(unstable_mask(modes, discrete, offset, floor or 0.0)))
    return {
        "n": int(A.shape[0]),
        "rank_E": inf.rank_E,
        "rank_EB": inf.rank_EB,
        "modes": frozen(modes),
        "r": modes.size == 0,
        "impulse": inf.impulse_controllable,
        "stab": bool(inf.impulse_controllable and not unstable),
        "discrete": bool(discrete),
        "offset": float(DEFAULT_OFFSET if offset is None else offset),
        "tol": float(tol),
        "offset_floor": floor,
        "decisions": sep.decisions + inf.decisions,
    }


def controllability_report(sys, *, atol=None, rtol=None, offset=None):
    """All controllability notions of a descriptor system, with the uncontrollable modes.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B``.
    offset : float, optional
        Stability-boundary offset for ``stabilizable`` (see :func:`is_stabilizable`).

    Returns
    -------
    ControllabilityReport
        Verdicts ``r_controllable``, ``impulse_controllable``, ``controllable_at_infinity``,
        ``c_controllable``, ``stabilizable``; the ``uncontrollable_eigenvalues``; ``rank_E``,
        ``rank_EB``; ``to_dict()`` for JSON.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The verdicts are those of the ``is_*`` functions (same threshold, same computations):
    the finite eigenvalues of ``[sE - A, B]`` (orthogonal staircase and the direct rank
    test at the remaining eigenvalues, see :func:`is_r_controllable`), the compressed
    impulse test ``rank [U2^T A V2, U2^T B] = n - rank E`` and ``rank [E, B]``; the pole
    placement functions of :mod:`descriptor.design` act on the same computations.

    References
    ----------
    E. L. Yip and R. F. Sincovec, IEEE Trans. Automat. Control 26 (1981) 702-707.
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.
    L. Dai, *Singular Control Systems*, Springer 1989.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.diag([-1.0, -2.0, 1.0]); E = np.diag([1.0, 1.0, 0.0])
    >>> B = np.array([[1.0], [0.0], [1.0]])
    >>> rep = ds.controllability_report(ds.dss(A, B, np.ones((1, 3)), 0, E))
    >>> rep.r_controllable, rep.uncontrollable_eigenvalues.real.round(8).tolist()
    (False, [-2.0])
    >>> rep.impulse_controllable, rep.rank_EB, rep.c_controllable, rep.stabilizable
    (True, 3, False, True)
    """
    offset = check_offset(offset)
    p = prepare_ctrb(sys, atol, rtol, "controllability_report")
    f = _ctrb_fields(p, is_discrete(p.sys), offset, "controllability_report")
    return ControllabilityReport(
        n=f["n"],
        rank_E=f["rank_E"],
        rank_EB=f["rank_EB"],
        uncontrollable_eigenvalues=f["modes"],
        r_controllable=f["r"],
        impulse_controllable=f["impulse"],
        stabilizable=f["stab"],
        discrete=f["discrete"],
        offset=f["offset"],
        tol=f["tol"],
        offset_floor=f["offset_floor"],
        decisions=f["decisions"],
    )


def observability_report(sys, *, atol=None, rtol=None, offset=None):
    """All observability notions of a descriptor system, with the unobservable modes.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, C``.
    offset : float, optional
        Stability-boundary offset for ``detectable`` (see :func:`is_stabilizable`).

    Returns
    -------
    ObservabilityReport

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    Computed as the controllability report of the dual system ``(A^T, E^T, C^T)`` with the
    threshold of the original data (Cobb 1984: the notions are dual to each other).

    References
    ----------
    D. Cobb, IEEE Trans. Automat. Control 29 (1984) 1076-1082.

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> E = np.eye(2, k=1); B = np.ones((2, 1))
    >>> rep = ds.observability_report(ds.dss(np.eye(2), B, [[0, 1]], 0, E))
    >>> rep.r_observable, rep.impulse_observable, rep.rank_EC, rep.detectable
    (True, False, 1, False)
    """
    offset = check_offset(offset)
    p = prepare_ctrb(sys, atol, rtol, "observability_report", dual=True)
    f = _ctrb_fields(p, is_discrete(p.sys), offset, "observability_report")
    return ObservabilityReport(
        n=f["n"],
        rank_E=f["rank_E"],
        rank_EC=f["rank_EB"],
        unobservable_eigenvalues=f["modes"],
        r_observable=f["r"],
        impulse_observable=f["impulse"],
        detectable=f["stab"],
        discrete=f["discrete"],
        offset=f["offset"],
        tol=f["tol"],
        offset_floor=f["offset_floor"],
        decisions=f["decisions"],
    )


def _structure_dict(st):
    out = {
        "shape": list(st.shape),
        "normal_rank": int(st.normal_rank),
        "regular": bool(st.regular),
        "index": None if st.index is None else int(st.index),
        "finite_eigenvalues": complex_list(st.finite_eigenvalues),
        "infinite_divisors": [int(h) for h in st.infinite_divisors],
        "right_indices": [int(k) for k in st.right_indices],
        "left_indices": [int(k) for k in st.left_indices],
        "tol": float(st.tol),
    }
    if st.regular:
        out["n_finite"] = int(st.n_finite)
        out["n_impulsive"] = int(st.n_impulsive)
        out["n_nondynamic"] = int(st.n_nondynamic)
    return out


def _timebase_text(dt):
    if dt is None:
        return "unspecified timebase"
    if dt is True:
        return "discrete time (unspecified sampling time)"
    if dt == 0:
        return "continuous time"
    return f"discrete time, dt = {dt:g}"


@dataclass(frozen=True, eq=False, repr=False)
class StructureReport:
    """Structure, controllability, observability, zeros and infinite poles of a system
    (result of :func:`structure_report`).

    Attributes
    ----------
    nstates, ninputs, noutputs : int
        Dimensions.
    dt : None, True or float
        Timebase (python-control's convention).
    structure : PencilStructure
        Kronecker structure of ``sE - A`` (:func:`structure`).
    impulse_free : bool
        Index at most 1 (:func:`is_impulse_free`).
    infinite_poles : InfinitePoleStructure
        Infinite poles of the realization and of ``G`` (:func:`infinite_pole_structure`).
    controllability : ControllabilityReport
    observability : ObservabilityReport
    zeros : SystemZeros
    """

    nstates: int
    ninputs: int
    noutputs: int
    dt: object
    structure: PencilStructure
    impulse_free: bool
    infinite_poles: InfinitePoleStructure
    controllability: ControllabilityReport
    observability: ObservabilityReport
    zeros: SystemZeros

    @property
    def index(self):
        """Index of the pencil (largest Jordan block at infinity)."""
        return int(self.structure.index)

    @property
    def proper(self):
        """True when the transfer matrix is proper (:func:`is_proper`)."""
        return self.infinite_poles.proper

    def to_dict(self):
        """JSON-serializable dictionary of the whole report."""
        st = self.structure
        return {
            "nstates": int(self.nstates),
            "ninputs": int(self.ninputs),
            "noutputs": int(self.noutputs),
            "dt": self.dt if self.dt is None or self.dt is True else float(self.dt),
            "structure": {
                **_structure_dict(st),
                "poles": complex_list(st.finite_eigenvalues),
                "impulse_free": bool(self.impulse_free),
                "proper": bool(self.proper),
            },
            "infinite_poles": self.infinite_poles.to_dict(),
            "controllability": self.controllability.to_dict(),
            "observability": self.observability.to_dict(),
            "zeros": self.zeros.to_dict(),
        }

    def __str__(self):
        st = self.structure
        ips = self.infinite_poles

        def plural(k, word):
            return f"{k} {word}" + ("" if k == 1 else "s")

        head = (
            f"Descriptor system: {plural(self.nstates, 'state')}, "
            f"{plural(self.ninputs, 'input')}, {plural(self.noutputs, 'output')}, "
            f"{_timebase_text(self.dt)}"
        )
        pencil = [
            f"Pencil sE - A (rank tolerance {st.tol:.3g})",
            f"  regular: yes; index {self.index}; rank E = {self.controllability.rank_E}",
            f"  finite poles ({st.n_finite}): {format_values(st.finite_eigenvalues)}",
            f"  Jordan blocks at infinity: {list(st.infinite_divisors)} "
            f"({st.n_nondynamic} non-dynamic, {plural(st.n_impulsive, 'impulsive mode')})",
            *[f"  {line}" for line in st.tolerance_text()],
            f"  impulse-free: {yes_no(self.impulse_free)}",
            f"  transfer matrix proper: {yes_no(self.proper)}"
            + (
                ""
                if self.proper
                else f" (poles at infinity of orders {list(ips.transfer_pole_orders)}, "
                f"polynomial part of degree {ips.polynomial_degree})"
            ),
        ]
        return "\n".join(
            [head, *pencil, str(self.controllability), str(self.observability), str(self.zeros)]
        )

    def __repr__(self):
        return (
            f"StructureReport(nstates={self.nstates}, ninputs={self.ninputs}, "
            f"noutputs={self.noutputs}, index={self.index}, impulse_free={self.impulse_free}, "
            f"proper={self.proper},\n    controllability={self.controllability!r},\n"
            f"    observability={self.observability!r},\n    zeros={self.zeros!r})"
        )


def structure_report(sys, *, atol=None, rtol=None, offset=None):
    """Everything :mod:`descriptor.analysis` knows about a system, in one report.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system.
    atol, rtol : float, optional
        Tolerances; each part uses the threshold of its own data (see the module notes).
    offset : float, optional
        Stability-boundary offset for stabilizability and detectability.

    Returns
    -------
    StructureReport
        ``structure``, ``impulse_free``, ``infinite_poles`` (with ``proper``),
        ``controllability``, ``observability`` and ``zeros``; ``str(report)`` is a readable
        summary, ``report.to_dict()`` a JSON-serializable dictionary.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at one of the thresholds.

    Notes
    -----
    The parts are exactly those of :func:`structure`, :func:`is_impulse_free`,
    :func:`infinite_pole_structure`, :func:`controllability_report`,
    :func:`observability_report` and :func:`system_zeros` with the same arguments.

    References
    ----------
    L. Dai, *Singular Control Systems*, Springer 1989.
    A. Varga, DescriptorSystems.jl, ``gpoleinfo`` and ``gzeroinfo`` (similar summaries).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])   # G(s) = s
    >>> rep = ds.structure_report(G)
    >>> rep.index, rep.impulse_free, rep.proper, rep.controllability.c_controllable
    (2, False, False, True)
    >>> print(str(rep).splitlines()[0])
    Descriptor system: 2 states, 1 input, 1 output, continuous time
    """
    sys = as_descriptor(sys, "structure_report")
    offset = check_offset(offset)
    A, B, C, D, E = matrices(sys)
    # the decisions in the time-normalized unit (A, B -> c A, c B; exact), as every
    # function of the analysis layer makes them (see prepare_ctrb and system_zeros)
    c = time_scale(A, E, atol, rtol)
    An = c * A
    tol_s = rank_tolerance(An, E, atol=atol, rtol=rtol)
    check_regular(An, E, tol_s, "structure_report")
    st = pencil_structure(A, E, atol=atol, rtol=rtol)
    impulse_free = impulse_controllable(An, E, np.zeros((A.shape[0], 0)), tol_s)
    # the zeros on the data shared with system_zeros and DescriptorStateSpace.zeros
    Az, Bz, Cz, Dz, Ez, tz = zero_data(A, B, C, D, E, atol, rtol)
    tol_z = rank_tolerance(Az, Ez, Bz, Cz, Dz, atol=atol, rtol=rtol)
    ctrb = controllability_report(sys, atol=atol, rtol=rtol, offset=offset)
    obsv = observability_report(sys, atol=atol, rtol=rtol, offset=offset)
    return StructureReport(
        nstates=int(sys.nstates),
        ninputs=int(sys.ninputs),
        noutputs=int(sys.noutputs),
        dt=sys.dt,
        structure=st,
        impulse_free=bool(impulse_free),
        infinite_poles=infinite_poles(A, B, C, E, atol, rtol, "structure_report"),
        controllability=ctrb,
        observability=obsv,
        zeros=zeros_of(
            Az,
            Bz,
            Cz,
            Dz,
            Ez,
            tol_z,
            atol,
            rtol,
            (ctrb.uncontrollable_eigenvalues, obsv.unobservable_eigenvalues),
            time_scale=tz,
        ),
    )
