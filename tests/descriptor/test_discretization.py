"""Discretization (descriptor.sample_system, DescriptorStateSpace.sample).

References: python-control / scipy ``cont2discrete`` on the equal ``StateSpace`` of an
impulse-free system (zoh, foh, impulse, gbt family); the defining substitution
``G_d(z) = G((z - 1) / (T (alpha z + 1 - alpha)))`` evaluated directly (Tustin, improper
systems included); the continuous step response (python-control on the equal state-space
system) at the sampling instants (zoh); the exact prewarping identity
``G_d(exp(j w Ts)) = G(j w)``.
"""

import control as ct
import numpy as np
import pytest

import descriptor as ds
from descriptor.exceptions import (
    ArgumentError,
    DimensionError,
    ImpulsiveSystemError,
    SingularPencilError,
    TimebaseError,
)

s = ct.tf("s")
ZS = np.array([0.4 + 0.7j, -0.6 + 0.3j, 1.5 - 0.2j])


def index1_system(rng, n=5, r=3, m=2, p=2):
    """A random impulse-free system (rank E = r, nonsingular algebraic block), hidden."""
    E = np.diag(np.r_[rng.uniform(0.5, 2, r), np.zeros(n - r)])
    A = rng.standard_normal((n, n))
    A[:r, :r] -= 2 * np.eye(r)
    A[r:, r:] += 3 * np.eye(n - r)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    Z, _ = np.linalg.qr(rng.standard_normal((n, n)))
    B, C, D = rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m))
    return ds.dss(Q @ A @ Z, Q @ B, C @ Z, D, Q @ E @ Z)


def gd_close(Gd, ref, zs=ZS, rtol=1e-10):
    a, b = Gd(zs, squeeze=False), ref(zs, squeeze=False)
    return float(np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))) <= rtol


@pytest.mark.parametrize("method", ["zoh", "foh", "tustin", "euler", "backward_diff"])
@pytest.mark.parametrize("seed", range(2))
def test_matches_python_control_on_the_equal_state_space(method, seed):
    G = index1_system(np.random.default_rng(seed))
    ref_method = {"tustin": "bilinear"}.get(method, method)
    if method == "foh":
        import scipy.signal as sig

        P = ds.to_ss(G)
        ad, bd, cd, dd, _ = sig.cont2discrete((P.A, P.B, P.C, P.D), 0.2, method="foh")
        ref = ct.ss(ad, bd, cd, dd, 0.2)
    else:
        ref = ct.sample_system(ds.to_ss(G), 0.2, ref_method)
    Gd = ds.sample_system(G, 0.2, method)
    assert Gd.dt == 0.2 and Gd.isdtime()
    assert gd_close(Gd, ref)


def test_impulse_invariance_on_a_strictly_proper_index1_system():
    # x1' = -x1 + x2, 0 = -x2 + u, y = x1: G = 1/(s+1), D_eff = 0
    G = ds.dss([[-1.0, 1.0], [0.0, -1.0]], [[0.0], [1.0]], [[1.0, 0.0]], 0, np.diag([1.0, 0.0]))
    Gd = ds.sample_system(G, 0.1, "impulse")
    ref = ct.sample_system(ct.ss(-1, 1, 1, 0), 0.1, "impulse")
    assert gd_close(Gd, ref)


def test_zoh_step_response_at_the_samples_equals_the_continuous_one():
    G = index1_system(np.random.default_rng(5), m=1, p=1)
    Ts = 0.05
    T = np.arange(40) * Ts
    yc = ct.step_response(ds.to_ss(G), T=T).outputs
    yd = ds.step_response(ds.sample_system(G, Ts), T=T).outputs
    np.testing.assert_allclose(yd, yc, rtol=1e-9, atol=1e-12)


def test_zoh_state_is_the_continuous_state_at_the_samples():
    # a consistent initial state of the continuous system maps across unchanged
    G = index1_system(np.random.default_rng(8), m=1, p=1)
    Ts = 0.1
    Gd = ds.sample_system(G, Ts)
    A, E = np.asarray(G.A), np.asarray(G.E)
    U = np.linalg.svd(E)[0]
    # consistent x0 (u = 0): the algebraic equations U2' A x0 = 0
    M = U[:, 3:].T @ A
    basis = np.linalg.svd(M)[2][2:].T  # null space of U2' A
    x0 = basis @ np.array([1.0, -0.5, 0.3])
    T = np.arange(6) * Ts
    xd = ds.forced_response(Gd, T=T, U=0.0, X0=x0, return_x=True).states
    xc = ds.forced_response(G, T=T, U=0.0, X0=x0, return_x=True).states
    np.testing.assert_allclose(xd, xc, rtol=1e-8, atol=1e-10)


@pytest.mark.parametrize(
    "K",
    [2 + 0.5 * s, 1 + 0.2 * s + 0.3 / s, (s**2 + 3 * s + 1) / (s + 4), s**2],
    ids=["PD", "PID", "improper", "s2"],
)
def test_tustin_is_the_bilinear_substitution_for_improper_systems(K):
    Ts = 0.1
    Kc = ds.dss(K)
    Kd = ds.sample_system(Kc, Ts, "tustin")
    for z in ZS:
        sz = (2 / Ts) * (z - 1) / (z + 1)
        assert abs(complex(Kd(z)) - complex(K(sz))) <= 1e-10 * max(1.0, abs(complex(K(sz))))


def test_tustin_of_a_PD_controller_is_causal():
    Kd = ds.sample_system(ds.dss(2 + 0.5 * s), 0.1, "tustin")
    assert Kd.is_proper()
    # the two infinite eigenvalues of the realization of Kp + Kd s go to z = -1
    np.testing.assert_allclose(Kd.poles(), [-1.0, -1.0], atol=1e-6)
    np.testing.assert_allclose(ds.minimal_realization(Kd).poles(), [-1.0], atol=1e-12)


def test_prewarping_matches_at_the_prewarp_frequency():
    G = ds.dss(1 / (s**2 + 0.4 * s + 25))
    Ts, w = 0.1, 5.0
    Gd = ds.sample_system(G, Ts, "tustin", prewarp_frequency=w)
    assert abs(complex(Gd(np.exp(1j * w * Ts))) - complex(G(1j * w))) < 1e-10 * abs(G(1j * w))
    Gn = ds.sample_system(G, Ts, "tustin")
    assert abs(complex(Gn(np.exp(1j * w * Ts))) - complex(G(1j * w))) > 1e-3 * abs(G(1j * w))


def test_euler_of_an_improper_system_is_non_causal():
    Gd = ds.sample_system(ds.dss(s), 0.1, "euler")  # (z - 1) / Ts
    z = 0.3 + 0.2j
    assert abs(complex(Gd(z)) - (z - 1) / 0.1) < 1e-12
    assert not Gd.is_proper()


def test_gbt_with_an_eigenvalue_at_one_over_alpha_T():
    # pole at s = 2/Ts: z = infinity for Tustin; the result is exact and non-causal
    Ts = 0.1
    G = ds.dss(1 / (s - 2 / Ts))
    Gd = ds.sample_system(G, Ts, "tustin")
    for z in ZS:
        sz = (2 / Ts) * (z - 1) / (z + 1)
        assert abs(complex(Gd(z)) - 1 / (sz - 2 / Ts)) < 1e-9 * abs(1 / (sz - 2 / Ts))


def test_matched_siso():
    G = ds.dss(2 * (s + 3) / ((s + 1) * (s + 5)))
    Ts = 0.1
    Gd = ds.sample_system(G, Ts, "matched")
    np.testing.assert_allclose(np.sort(Gd.poles().real), np.sort(np.exp(np.array([-5, -1]) * Ts)))
    np.testing.assert_allclose(complex(Gd(1.0)).real, 2 * 3 / 5, rtol=1e-10)


def test_control_sample_system_calls_sample():
    G = index1_system(np.random.default_rng(2), m=1, p=1)
    Gd = ct.sample_system(G, 0.3)
    assert isinstance(Gd, ds.DescriptorStateSpace) and Gd.dt == 0.3
    assert G.sample(0.3).dt == 0.3
    assert Gd.name.endswith("$sampled")
    named = G.sample(0.3, name="P_d", inputs=["v"])
    assert named.name == "P_d" and named.input_labels == ["v"]


# ------------------------------------------------------------------ bad input
def test_bad_sampling_time():
    G = ds.dss(1 / (s + 1))
    for Ts in (0, -1, np.inf, "x"):
        with pytest.raises(ArgumentError, match="sampling time"):
            ds.sample_system(G, Ts)


def test_unknown_method():
    with pytest.raises(ArgumentError, match="unknown discretization method"):
        ds.sample_system(ds.dss(1 / (s + 1)), 0.1, "magic")


def test_zoh_of_an_impulsive_system():
    with pytest.raises(ImpulsiveSystemError, match="impulse-free"):
        ds.sample_system(ds.dss(s), 0.1, "zoh")


def test_discrete_input_and_bad_options():
    Gd = ds.dss([[0.5]], [[1.0]], [[1.0]], 0, [[1.0]], dt=0.1)
    with pytest.raises(TimebaseError):
        ds.sample_system(Gd, 0.1)
    G = ds.dss(1 / (s + 1))
    with pytest.raises(ArgumentError, match="prewarp"):
        ds.sample_system(G, 0.1, "zoh", prewarp_frequency=1.0)
    with pytest.raises(ArgumentError, match="alpha"):
        ds.sample_system(G, 0.1, "gbt")
    with pytest.raises(ArgumentError, match="strictly proper"):
        ds.sample_system(ds.dss(1 + 1 / (s + 1)), 0.1, "impulse")
    with pytest.raises(DimensionError, match="SISO"):
        ds.sample_system(ds.append(G, G), 0.1, "matched")


def test_singular_at_the_threshold():
    G = ds.dss(np.diag([1.0, 1e-8]), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 1e-9]))
    with pytest.raises(SingularPencilError):
        ds.sample_system(G, 0.1, atol=1e-3)
