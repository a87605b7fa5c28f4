"""Models of real actuators, sensors and joint friction for :func:`sliding.simulate`.

The paper's simulation (and every default run of :func:`sliding.simulate`) has ideal
hardware: the torque the controller computes acts at once and without limit, it reads the
exact joint angles and velocities and the exact multiplier, and the joints have no
friction.  Three small frozen records describe what a real arm adds; they are passed as
``simulate(..., actuator=Actuator(...), sensors=Sensors(...), friction=Friction(...))``
(sampled controllers only) and every one of them is off unless given.

:class:`Actuator`
    Torque saturation ``|u_i| <= torque_limit_i`` and a slew-rate limit
    ``|u_k - u_(k-1)| <= rate_limit * Ts`` per sample (the drive's current loop).
:class:`Sensors`
    Encoder quantization of ``q`` (``encoder_counts`` per revolution), the velocity the
    controller sees (a backward difference of the quantized angles by default), a force
    sensor with a first-order lag, a constant bias and white Gaussian noise (seeded), and a
    computation delay between sampling and the torque reaching the joints.
:class:`Friction`
    Coulomb friction, regularized by ``tanh(q' / width)``, and viscous friction, acting in
    the plant (the controller knows nothing about it).

The order of the operations in one sample ``t_k = k Ts`` (documented in full in
:class:`Sensors` and :class:`Actuator`)::

    reading      q_m = Delta round(q / Delta),  Delta = 2 pi / encoder_counts
                 dq_m = (q_m(t_k) - q_m(t_(k-1))) / Ts          (velocity="difference")
                 lam_m = lam_f(t_k) + bias + noise_k           (lam_f: lagged lambda(t_k^-))
    control      u_cmd_k = controller(t_k, q_m, dq_m, lam_m, z)
    delay        the command reaches the drive d Ts + r later (d samples and r < Ts)
    drive        a_k = sat(a_(k-1) + clip(u_cmd_(k-d) - a_(k-1), +-rate_limit Ts))
    plant        D q'' + B q' + G = a + tau_f(q') + J^T lambda

:data:`REALISTIC` holds typical values for a 1 kg-scale two-link arm sampled at 1 kHz
(the paper's arm, :mod:`sliding.paper`); ``simulate(..., **REALISTIC)`` turns everything
on.
"""

import math
import types
from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, as_real
from .exceptions import ArgumentError, DimensionError

__all__ = ["Actuator", "Sensors", "Friction", "REALISTIC"]


def _per_joint(value, name, *, allow_zero=False, positive=True):
    """``value`` as a float or a tuple of floats (validated; ``None`` passes through)."""
    if value is None:
        return None
    if isinstance(value, str | bytes):
        raise ArgumentError(f"{name} must be a real number or a sequence of them, got {value!r}")
    if np.ndim(value) == 0:
        return as_positive(value, name, allow_zero=allow_zero) if positive else as_real(value, name)
    if np.ndim(value) != 1 or len(value) == 0:
        raise ArgumentError(f"{name} must be a real number or a flat sequence, got {value!r}")
    if positive:
        return tuple(as_positive(v, name, allow_zero=allow_zero) for v in value)
    return tuple(as_real(v, name) for v in value)


def _broadcast(value, size, name, what):
    """A validated scalar or tuple as an array of ``size`` entries (``what``: joints...)."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(size, float(arr))
    if arr.shape != (size,):
        raise DimensionError(f"{name} has {arr.size} entries; the robot has {size} {what}")
    return arr.copy()


@dataclass(frozen=True)
class Actuator:
    """A torque drive with saturation and a slew-rate limit (sampled controllers).

    Parameters
    ----------
    torque_limit : float or sequence of float, optional
        ``|u_i| <= torque_limit_i`` (N m, positive; one value for every joint or one per
        joint).  ``None``: no saturation.
    rate_limit : float or sequence of float, optional
        Largest torque change per second (N m / s, positive): between two samples the
        applied torque moves by at most ``rate_limit * Ts``.  ``None``: no limit.

    Raises
    ------
    ArgumentError
        A limit that is not a positive finite number (or a flat sequence of them).
    DimensionError
        (when simulated) a per-joint sequence whose length is not the robot's ``n``.

    Notes
    -----
    The applied torque ``a_k`` (held on ``[t_k, t_(k+1))``, delayed as :class:`Sensors`
    says) follows the commanded ``u_k`` through

    .. math::

        a_k = \\operatorname{sat}_{\\bar u}\\bigl(a_{k-1} + \\operatorname{clip}(u_k -
        a_{k-1}, -R\\,T_s, R\\,T_s)\\bigr),

    saturation ``sat`` per joint at ``torque_limit`` ``bar u`` and rate ``R``; the drive
    starts with ``a_(-1) = sat(u_0)`` (holding the first command, so a run does not begin
    with a slew from zero).  Below the limits ``a_k = u_k`` exactly.  The result of
    :func:`sliding.simulate` keeps both: ``u`` is the applied torque, ``u_commanded`` the
    controller's output.  This is the usual model of a current-controlled DC or brushless
    drive (torque constant times a saturated current whose loop has a finite slew rate),
    see Siciliano et al. (2009), Sec. 5.1.

    References
    ----------
    B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, *Robotics: Modelling, Planning and
    Control*, Springer, 2009, Sections 5.1-5.2 (actuators and drives).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding.hardware import Actuator
    >>> act = Actuator(torque_limit=5.0, rate_limit=1000.0)
    >>> act.apply(np.array([10.0, -0.5]), np.array([0.0, 0.0]), 1e-3).tolist()
    [1.0, -0.5]
    >>> Actuator(torque_limit=5.0).apply(np.array([10.0, -0.5]), None, 1e-3).tolist()
    [5.0, -0.5]
    """

    torque_limit: object = None
    rate_limit: object = None

    def __post_init__(self):
        object.__setattr__(self, "torque_limit", _per_joint(self.torque_limit, "torque_limit"))
        object.__setattr__(self, "rate_limit", _per_joint(self.rate_limit, "rate_limit"))

    @classmethod
    def realistic(cls):
        """Typical drive of a 1 kg-scale two-link arm: 30 N m, full range in 2 ms.

        Returns
        -------
        Actuator
            ``torque_limit = 30`` N m per joint, ``rate_limit = 1.5e4`` N m / s.

        Raises
        ------
        ArgumentError
            Never (fixed values).

        Notes
        -----
        The paper's arm (``(m1 + m2) l1^2 = 0.8`` kg m^2, ``l1 = 1`` m) needs about 7.8 N m
        at the shoulder against gravity and its run peaks at 10 and 22 N m (the elbow also
        presses the tip on the circle with ``lambda_d = 10``): 30 N m is a gearmotor sized
        with a margin over the paper's demand, so saturation shows in transients and in
        chattering only.  ``1.5e4`` N m / s is the full range in 2 ms, a current loop of a
        few hundred hertz (Siciliano et al., 2009, Sec. 5.1).

        References
        ----------
        B. Siciliano et al., *Robotics: Modelling, Planning and Control*, Springer, 2009.

        Examples
        --------
        >>> from sliding.hardware import Actuator
        >>> Actuator.realistic()
        Actuator(torque_limit=30.0, rate_limit=15000.0)
        """
        return cls(torque_limit=30.0, rate_limit=1.5e4)

    def limits(self, n):
        """``(torque_limit, rate_limit)`` as arrays of ``n`` entries (``None`` when off).

        Parameters
        ----------
        n : int
            Number of joints.

        Returns
        -------
        tuple of (ndarray or None)

        Raises
        ------
        DimensionError
            A per-joint sequence of another length.

        Examples
        --------
        >>> from sliding.hardware import Actuator
        >>> [v.tolist() for v in Actuator(torque_limit=[1.0, 2.0], rate_limit=5.0).limits(2)]
        [[1.0, 2.0], [5.0, 5.0]]
        """
        tl = (
            None
            if self.torque_limit is None
            else _broadcast(self.torque_limit, n, "torque_limit", "joints")
        )
        rl = (
            None
            if self.rate_limit is None
            else _broadcast(self.rate_limit, n, "rate_limit", "joints")
        )
        return tl, rl

    def apply(self, u_cmd, u_prev, sample_time):
        """The applied torque for the command ``u_cmd`` after ``u_prev`` (see the Notes).

        Parameters
        ----------
        u_cmd : ndarray, (n,)
            Commanded torque.
        u_prev : ndarray or None
            Torque applied in the previous sample (``None``: the first sample, no rate
            limit).
        sample_time : float
            ``Ts`` (s).

        Returns
        -------
        ndarray, (n,)

        Raises
        ------
        DimensionError
            A per-joint limit of another length than ``u_cmd``.

        Examples
        --------
        >>> import numpy as np
        >>> from sliding.hardware import Actuator
        >>> Actuator(rate_limit=10.0).apply(np.array([1.0]), np.array([0.0]), 0.01).tolist()
        [0.1]
        """
        tl, rl = self.limits(np.size(u_cmd))
        a = np.array(u_cmd, dtype=float)
        if rl is not None and u_prev is not None:
            step = rl * sample_time
            a = u_prev + np.clip(a - u_prev, -step, step)
        if tl is not None:
            a = np.clip(a, -tl, tl)
        return a


_VELOCITY = ("difference", "exact")


@dataclass(frozen=True)
class Sensors:
    """Encoders, a force sensor and the computation delay of a sampled controller.

    Parameters
    ----------
    encoder_counts : int or sequence of int, optional
        Encoder counts per revolution of each joint (positive).  The controller reads
        ``q_m = Delta round(q / Delta)``, ``Delta = 2 pi / encoder_counts`` (rad): the
        nearest count, error at most ``Delta / 2``.  ``None``: exact angles.
    velocity : {"difference", "exact"}, optional
        The velocity the controller reads: ``"difference"`` the backward difference
        ``(q_m(t_k) - q_m(t_(k-1))) / Ts`` of the *read* angles (at ``t_0`` the initial
        velocity ``q'(0)``, zero for a start at rest), as a real controller without a
        tachometer computes it; ``"exact"`` the true ``q'(t_k)`` (a tachometer).  Default:
        ``"difference"`` when ``encoder_counts`` is given, ``"exact"`` otherwise.
    force_noise : float or sequence of float, optional
        Standard deviation of the white Gaussian noise added to each force reading (units
        of ``lambda``; ``>= 0``, default 0).  Independent from sample to sample and from
        one constraint to the other.
    force_bias : float or sequence of float, optional
        Constant offset of the force reading (units of ``lambda``; default 0).
    force_lag : float, optional
        Time constant (s, positive) of a first-order low-pass between the true force and
        the reading, ``tau lam_f' = lambda - lam_f``, integrated with the plant (``lam_f``
        starts at the first reading, ``lam0_measured`` of :func:`sliding.simulate`).
        ``None``: the reading is ``lambda(t_k^-)``.  Exclusive with the ``sensor_tau``
        keyword of :func:`sliding.simulate`.
    delay : float, optional
        Computation delay (s, ``>= 0``, default 0): the command computed from the readings
        at ``t_k`` reaches the drive at ``t_k + delay``.  ``delay = d Ts + r`` with
        ``0 <= r < Ts``: the applied torque switches inside the sample interval, at
        ``t_k + r``, to the drive's response to ``u_cmd_(k-d)``.
    delay_samples : int, optional
        The same in samples (``>= 0``, default 0): ``delay = delay_samples * Ts``.  Give
        ``delay`` or ``delay_samples``, not both.
    seed : int, numpy.random.SeedSequence or numpy.random.Generator, optional
        Seed of the force noise (default 0: every run with the same options gives the same
        readings).  A ``Generator`` is used as it is (its state advances).

    Raises
    ------
    ArgumentError
        A count that is not a positive integer, a negative noise, a nonpositive lag, a
        negative delay, both ``delay`` and ``delay_samples``, an unknown ``velocity``, a
        seed numpy cannot use.
    DimensionError
        (when simulated) per-joint or per-constraint sequences of the wrong length.

    Notes
    -----
    The force reading at ``t_k`` is ``lam_m = lam_f(t_k) + bias + sigma w_k`` with
    ``w_k ~ N(0, 1)`` drawn from ``numpy.random.default_rng(seed)`` (``m`` per sample, in
    order), ``lam_f`` the lagged force (``lambda(t_k^-)`` without lag, the multiplier the
    previous torque produced: the reading cannot contain the torque it is used to compute).
    The noise is added after the lag: it models the sensor electronics and the converter.
    The delay is applied to the command; with ``delay`` ``d Ts + r``, ``r > 0``, the
    torque on ``[t_k, t_k + r)`` is the drive's previous value, so the recorded ``u`` (the
    torque at ``t_k^+``) is the response to ``u_cmd_(k-d-1)``; with ``r = 0`` it is the
    response to ``u_cmd_(k-d)``.  Before the first command arrives the drive holds the
    response to ``u_cmd_0``.  The controller's acceleration input (``ddq``, for
    controllers that declare it) is the exact ``q''(t_k^-)``.

    References
    ----------
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*, 3rd
    ed., Addison-Wesley, 1998, Ch. 4 (computation delay) and Ch. 10 (quantization).
    B. Siciliano, O. Khatib (eds.), *Springer Handbook of Robotics*, 2008, Ch. 20
    (encoders, force/torque sensors).

    Examples
    --------
    >>> import math
    >>> from sliding.hardware import Sensors
    >>> s = Sensors(encoder_counts=4096)
    >>> s.velocity_mode, round(float(s.encoder_step(2)[0]) * 4096 / (2 * math.pi), 12)
    ('difference', 1.0)
    >>> round(float(s.quantize([0.001, 0.0])[0] / s.encoder_step(2)[0]), 12)
    1.0
    >>> Sensors(delay_samples=2).delay_split(1e-3)
    (2, 0.0)
    """

    encoder_counts: object = None
    velocity: object = None
    force_noise: object = 0.0
    force_bias: object = 0.0
    force_lag: object = None
    delay: float = 0.0
    delay_samples: int = 0
    seed: object = 0

    def __post_init__(self):
        counts = self.encoder_counts
        if counts is not None:
            seq = [counts] if np.ndim(counts) == 0 else list(np.ravel(counts))
            if not seq or isinstance(counts, str | bytes):
                raise ArgumentError(f"encoder_counts must be a positive integer, got {counts!r}")
            for c in seq:
                if isinstance(c, bool) or not isinstance(c, int | np.integer) or c <= 0:
                    raise ArgumentError(f"encoder_counts must be positive integers, got {counts!r}")
            counts = int(seq[0]) if np.ndim(counts) == 0 else tuple(int(c) for c in seq)
            object.__setattr__(self, "encoder_counts", counts)
        if self.velocity is not None and self.velocity not in _VELOCITY:
            raise ArgumentError(f"velocity must be one of {_VELOCITY}, got {self.velocity!r}")
        object.__setattr__(
            self, "force_noise", _per_joint(self.force_noise, "force_noise", allow_zero=True)
        )
        object.__setattr__(
            self, "force_bias", _per_joint(self.force_bias, "force_bias", positive=False)
        )
        if self.force_lag is not None:
            object.__setattr__(self, "force_lag", as_positive(self.force_lag, "force_lag"))
        object.__setattr__(self, "delay", as_positive(self.delay, "delay", allow_zero=True))
        ds = self.delay_samples
        if isinstance(ds, bool) or not isinstance(ds, int | np.integer) or ds < 0:
            raise ArgumentError(f"delay_samples must be a nonnegative integer, got {ds!r}")
        object.__setattr__(self, "delay_samples", int(ds))
        if self.delay and self.delay_samples:
            raise ArgumentError("give delay (s) or delay_samples, not both")
        seed = self.seed
        if not isinstance(seed, np.random.Generator):
            try:
                np.random.default_rng(seed)
            except (TypeError, ValueError):
                raise ArgumentError(
                    f"seed must be an int, a SeedSequence or a Generator, got {seed!r}"
                ) from None

    @classmethod
    def realistic(cls, seed=0):
        """Typical sensing of a 1 kg-scale two-link arm at 1 kHz (see the Notes).

        Parameters
        ----------
        seed : int, optional
            Seed of the force noise.

        Returns
        -------
        Sensors
            ``encoder_counts = 2**16``, velocity by backward difference, ``force_noise =
            0.02``, ``force_bias = 0.05``, ``force_lag = 1e-3`` s, ``delay_samples = 1``.

        Raises
        ------
        ArgumentError
            A seed numpy cannot use.

        Notes
        -----
        A 16-bit absolute joint encoder (``Delta = 9.6e-5`` rad; differenced at 1 kHz a
        velocity step of 0.096 rad/s); a force/torque sensor of the Mini40 class with
        0.05 N noise and an uncompensated offset of 0.14 N: for the paper's circle the
        normal force is ``2 r lambda`` N (``r = 1.385`` m), so 0.02 and 0.05 in units of
        ``lambda``; its 160 Hz anti-aliasing filter (1 ms); one sample of computation delay,
        the torque computed at ``t_k`` being written to the drive at ``t_(k+1)`` (Franklin
        et al., 1998, Sec. 4.3).

        References
        ----------
        G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
        3rd ed., Addison-Wesley, 1998.

        Examples
        --------
        >>> from sliding.hardware import Sensors
        >>> Sensors.realistic().encoder_counts
        65536
        """
        return cls(
            encoder_counts=2**16,
            velocity="difference",
            force_noise=0.02,
            force_bias=0.05,
            force_lag=1e-3,
            delay_samples=1,
            seed=seed,
        )

    @property
    def velocity_mode(self):
        """The velocity reading in use: ``"difference"`` or ``"exact"`` (see ``velocity``)."""
        if self.velocity is not None:
            return self.velocity
        return "difference" if self.encoder_counts is not None else "exact"

    def encoder_step(self, n):
        """The encoder resolution ``2 pi / encoder_counts`` per joint (``None`` when off).

        Parameters
        ----------
        n : int
            Number of joints.

        Returns
        -------
        ndarray, (n,) or None

        Raises
        ------
        DimensionError
            Per-joint counts of another length.

        Examples
        --------
        >>> from sliding.hardware import Sensors
        >>> Sensors(encoder_counts=[4, 8]).encoder_step(2).round(4).tolist()
        [1.5708, 0.7854]
        """
        if self.encoder_counts is None:
            return None
        return 2.0 * math.pi / _broadcast(self.encoder_counts, n, "encoder_counts", "joints")

    def quantize(self, q):
        """The encoder reading of the angles ``q``: ``Delta round(q / Delta)``.

        Parameters
        ----------
        q : sequence of float
            Joint angles (rad).

        Returns
        -------
        ndarray
            ``q`` itself (as an array) when ``encoder_counts`` is ``None``.

        Raises
        ------
        DimensionError
            Per-joint counts of another length than ``q``.

        Examples
        --------
        >>> from sliding.hardware import Sensors
        >>> Sensors(encoder_counts=4).quantize([1.0, -2.0]).round(4).tolist()
        [1.5708, -1.5708]
        """
        q = np.asarray(q, dtype=float)
        step = self.encoder_step(q.size)
        return q.copy() if step is None else step * np.round(q / step)

    def delay_split(self, sample_time):
        """The delay as ``(d, r)``: ``d`` whole samples and ``r`` s, ``0 <= r < Ts``.

        Parameters
        ----------
        sample_time : float
            ``Ts`` (s).

        Returns
        -------
        tuple of (int, float)
            ``r`` is set to 0 when it is within ``1e-9 Ts`` of a whole sample.

        Raises
        ------
        ArgumentError
            Never for a validated record.

        Examples
        --------
        >>> from sliding.hardware import Sensors
        >>> d, r = Sensors(delay=2.5e-3).delay_split(1e-3)
        >>> d, round(r, 12)
        (2, 0.0005)
        """
        if self.delay_samples:
            return self.delay_samples, 0.0
        ratio = self.delay / sample_time
        d = int(math.floor(ratio + 1e-9))
        r = (ratio - d) * sample_time
        if r <= 1e-9 * sample_time:
            r = 0.0
        return d, r

    def generator(self):
        """The noise generator: ``numpy.random.default_rng(seed)`` (or ``seed`` itself).

        Returns
        -------
        numpy.random.Generator

        Raises
        ------
        ArgumentError
            Never for a validated record.

        Examples
        --------
        >>> from sliding.hardware import Sensors
        >>> a = Sensors(seed=3).generator().standard_normal()
        >>> a == Sensors(seed=3).generator().standard_normal()
        True
        """
        if isinstance(self.seed, np.random.Generator):
            return self.seed
        return np.random.default_rng(self.seed)

    @property
    def is_ideal(self):
        """True when the record changes nothing (no quantization, noise, bias, lag, delay)."""
        return (
            self.encoder_counts is None
            and self.velocity_mode == "exact"
            and not np.any(self.force_noise)
            and not np.any(self.force_bias)
            and self.force_lag is None
            and not self.delay
            and not self.delay_samples
        )


@dataclass(frozen=True)
class Friction:
    """Joint friction in the plant: regularized Coulomb plus viscous.

    Parameters
    ----------
    coulomb : float or sequence of float, optional
        Coulomb level ``F_c`` per joint (N m, ``>= 0``, default 0).
    viscous : float or sequence of float, optional
        Viscous coefficient ``F_v`` per joint (N m s / rad, ``>= 0``, default 0).
    width : float or sequence of float, optional
        Regularization velocity ``w`` of the Coulomb term (rad/s, positive, default
        ``1e-2``): at ``|q'| = w`` the friction is ``tanh(1) = 76 %`` of ``F_c``, at
        ``3 w`` 99.5 %.

    Raises
    ------
    ArgumentError
        A negative level, a nonpositive width.
    DimensionError
        (when simulated) per-joint sequences of the wrong length.

    Notes
    -----
    The friction torque acting on joint ``i`` is

    .. math::

        \\tau_{f,i} = -F_{c,i} \\tanh(\\dot q_i / w_i) - F_{v,i} \\dot q_i ,

    so ``q'^T tau_f <= 0``: it dissipates energy at the rate ``sum_i (F_c tanh(q'/w) q' +
    F_v q'^2)``.  The ``tanh`` replaces the discontinuous ``sgn`` so that the plant stays a
    smooth ODE (no stick-slip events); its slope ``F_c / w`` at rest is a stiff viscous
    term that the default ``w`` keeps well inside the explicit integrators' stability
    region at 1 kHz.

    References
    ----------
    B. Armstrong-Helouvry, P. Dupont, C. Canudas de Wit, "A survey of models, analysis
    tools and compensation methods for the control of machines with friction",
    Automatica 30 (1994) 1083-1138.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding.hardware import Friction
    >>> f = Friction(coulomb=0.3, viscous=0.1)
    >>> f.torque(np.array([1.0, -1.0])).round(4).tolist()
    [-0.4, 0.4]
    """

    coulomb: object = 0.0
    viscous: object = 0.0
    width: object = 1e-2

    def __post_init__(self):
        object.__setattr__(self, "coulomb", _per_joint(self.coulomb, "coulomb", allow_zero=True))
        object.__setattr__(self, "viscous", _per_joint(self.viscous, "viscous", allow_zero=True))
        object.__setattr__(self, "width", _per_joint(self.width, "width"))

    @classmethod
    def realistic(cls):
        """Typical friction of a small geared joint: 0.3 N m Coulomb, 0.1 N m s/rad viscous.

        Returns
        -------
        Friction
            ``coulomb = 0.3``, ``viscous = 0.1``, ``width = 1e-2``.

        Raises
        ------
        ArgumentError
            Never (fixed values).

        Notes
        -----
        1 % of the 30 N m range of :meth:`Actuator.realistic` in Coulomb friction and
        0.1 N m at 1 rad/s in viscous friction (the paper's run moves the shoulder at up
        to 1.16 rad/s): the order of the values identified on small geared arms
        (Armstrong-Helouvry et al., 1994).

        References
        ----------
        B. Armstrong-Helouvry et al., Automatica 30 (1994) 1083-1138.

        Examples
        --------
        >>> from sliding.hardware import Friction
        >>> Friction.realistic()
        Friction(coulomb=0.3, viscous=0.1, width=0.01)
        """
        return cls(coulomb=0.3, viscous=0.1, width=1e-2)

    def coefficients(self, n):
        """``(F_c, F_v, w)`` as arrays of ``n`` entries.

        Parameters
        ----------
        n : int
            Number of joints.

        Returns
        -------
        tuple of ndarray

        Raises
        ------
        DimensionError
            Per-joint sequences of another length.

        Examples
        --------
        >>> from sliding.hardware import Friction
        >>> [v.tolist() for v in Friction(coulomb=[1.0, 2.0]).coefficients(2)]
        [[1.0, 2.0], [0.0, 0.0], [0.01, 0.01]]
        """
        return (
            _broadcast(self.coulomb, n, "coulomb", "joints"),
            _broadcast(self.viscous, n, "viscous", "joints"),
            _broadcast(self.width, n, "width", "joints"),
        )

    def torque(self, dq):
        """The friction torque ``tau_f(q')`` (N m) of the Notes.

        Parameters
        ----------
        dq : ndarray, (n,)
            Joint velocities (rad/s).

        Returns
        -------
        ndarray, (n,)

        Raises
        ------
        DimensionError
            Per-joint sequences of another length than ``dq``.

        Examples
        --------
        >>> import numpy as np
        >>> from sliding.hardware import Friction
        >>> Friction(coulomb=1.0, width=0.1).torque(np.array([0.1])).round(4).tolist()
        [-0.7616]
        """
        dq = np.asarray(dq, dtype=float)
        fc, fv, w = self.coefficients(dq.size)
        return -fc * np.tanh(dq / w) - fv * dq

    @property
    def is_zero(self):
        """True when both levels are zero (the plant is frictionless)."""
        return not np.any(self.coulomb) and not np.any(self.viscous)


#: Typical hardware of a 1 kg-scale two-link arm sampled at 1 kHz (the paper's arm):
#: ``simulate(..., **REALISTIC)`` (read-only mapping of the keywords ``actuator``,
#: ``sensors`` and ``friction``; the values and their reasons are in
#: :meth:`Actuator.realistic`, :meth:`Sensors.realistic` and :meth:`Friction.realistic`).
REALISTIC = types.MappingProxyType(
    {
        "actuator": Actuator.realistic(),
        "sensors": Sensors.realistic(),
        "friction": Friction.realistic(),
    }
)
