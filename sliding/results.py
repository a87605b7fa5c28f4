"""The results of a simulation: :class:`SimulationResult` and its :class:`SimulationMetrics`.

:func:`sliding.simulate` returns a :class:`SimulationResult` (the recorded signals, one row
per sample, and the metrics computed from them); the sampling and the meaning of each row
are described in the module notes of :mod:`sliding.plant`.
"""

from dataclasses import dataclass, field

import numpy as np

__all__ = ["SimulationResult", "SimulationMetrics"]


@dataclass(frozen=True)
class SimulationMetrics:
    """Summary metrics of a simulation (all computed from the recorded samples).

    Attributes
    ----------
    max_tracking_error, rms_tracking_error : ndarray, (n,)
        ``max_t |q - q_d|`` and its RMS, per joint (rad).
    final_force_error : ndarray, (m,)
        ``|lambda - lambda_d|`` at the final time.
    max_force_error, rms_force_error : ndarray, (m,)
        Over the whole run.
    rms_torque : ndarray, (n,)
        RMS of ``u`` per joint.
    control_energy : float
        ``int u^T u dt`` (trapezoidal on the samples; exact for a zero-order hold).
    chattering : ndarray, (n,)
        Total variation ``sum_k |u_{k+1} - u_k|`` per joint.
    constraint_drift : float
        ``max_t max |psi(q)|``.
    velocity_drift : float
        ``max_t max |J(q) q'|``.
    """

    max_tracking_error: np.ndarray
    rms_tracking_error: np.ndarray
    final_force_error: np.ndarray
    max_force_error: np.ndarray
    rms_force_error: np.ndarray
    rms_torque: np.ndarray
    control_energy: float
    chattering: np.ndarray
    constraint_drift: float
    velocity_drift: float

    def as_dict(self):
        """Plain ``dict`` of floats / lists (for tables and JSON)."""
        out = {}
        for k, v in self.__dict__.items():
            out[k] = v.tolist() if isinstance(v, np.ndarray) else float(v)
        return out

    def __repr__(self):
        def fmt(v):
            return np.array2string(np.asarray(v), precision=4) if np.ndim(v) else f"{v:.4g}"

        body = ", ".join(f"{k}={fmt(v)}" for k, v in self.__dict__.items())
        return f"SimulationMetrics({body})"


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time series and metrics of one simulation (frozen).

    Attributes
    ----------
    t : ndarray, (N,)
        Sample instants (sampled mode) or output instants (continuous mode).
    q, dq : ndarray, (N, n)
    lam : ndarray, (N, m)
        Plant multipliers with the torque ``u`` of the same row applied (``lambda(t_k^+)``).
    lam_measured : ndarray, (N, m)
        What the controller saw.
    u : ndarray, (N, n)
        Torque applied from that instant on.
    s : ndarray or None, (N, n - m)
        Sliding surface, when the controller reports one.
    motion_error : ndarray, (N, n)
        ``q - q_d``.
    force_error : ndarray, (N, m)
        ``lambda - lambda_d``.
    e_f : ndarray or None
        The controller's accumulated force error (its state), when reported.
    q_d, lam_d : ndarray
        Reference.
    psi, Jdq : ndarray
        Constraint residuals ``psi(q)`` (N, m) and ``J(q) q'`` (N, m).
    metrics : SimulationMetrics
    info : dict
        Realization and solver details: ``mode``, ``sample_time``, ``sensor_tau``,
        ``method``, ``rtol``, ``atol``, ``baumgarte``, ``projection``, ``wall_time``,
        ``n_rhs`` (plant right-hand-side evaluations), ``n_controller`` (controller
        evaluations), ``max_loop_gain``; with hardware options (:mod:`sliding.hardware`)
        also ``actuator``, ``sensors``, ``friction``, ``contact`` (``"rigid"`` or
        ``"compliant"``), ``contact_model``, ``contact_switches``, ``delay_samples``,
        ``delay_fraction``.
    u_commanded : ndarray, (N, n)
        The controller's output; equal to ``u`` (the applied torque) unless an
        :class:`~sliding.hardware.Actuator` or a delay is simulated.
    q_measured, dq_measured : ndarray, (N, n)
        The joint angles and velocities the controller read (``q``, ``dq`` without
        :class:`~sliding.hardware.Sensors`).
    """

    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    lam: np.ndarray
    lam_measured: np.ndarray
    u: np.ndarray
    s: object
    motion_error: np.ndarray
    force_error: np.ndarray
    e_f: object
    q_d: np.ndarray
    lam_d: np.ndarray
    psi: np.ndarray
    Jdq: np.ndarray
    metrics: SimulationMetrics
    info: dict = field(default_factory=dict)
    u_commanded: object = None
    q_measured: object = None
    dq_measured: object = None

    def __repr__(self):
        m = self.metrics
        return (
            f"SimulationResult({self.info.get('mode', '?')}, t=[{self.t[0]:g}, {self.t[-1]:g}], "
            f"N={self.t.size}, max_tracking_error={np.round(m.max_tracking_error, 5).tolist()}, "
            f"final_force_error={np.round(m.final_force_error, 5).tolist()}, "
            f"constraint_drift={m.constraint_drift:.2e}, "
            f"wall_time={self.info.get('wall_time', float('nan')):.3g} s)"
        )


# --------------------------------------------------------------------------- helpers


def _metrics(t, q, dq, lam, u, q_d, lam_d, psi, Jdq):
    em = q - q_d
    ef = lam - lam_d
    if t.size > 1:
        w = np.gradient(t)  # trapezoid-like weights for RMS
        w = w / np.sum(w)
    else:
        w = np.ones(1)

    def rms(x):
        return np.sqrt(np.sum(w[:, None] * x**2, axis=0))

    if t.size > 1:
        dt = np.diff(t)
        energy = float(np.sum(dt * np.sum(u[:-1] ** 2, axis=1)))
    else:
        energy = 0.0
    return SimulationMetrics(
        max_tracking_error=np.max(np.abs(em), axis=0),
        rms_tracking_error=rms(em),
        final_force_error=np.abs(ef[-1]),
        max_force_error=np.max(np.abs(ef), axis=0),
        rms_force_error=rms(ef),
        rms_torque=rms(u),
        control_energy=energy,
        chattering=np.sum(np.abs(np.diff(u, axis=0)), axis=0),
        constraint_drift=float(np.max(np.abs(psi))),
        velocity_drift=float(np.max(np.abs(Jdq))),
    )
