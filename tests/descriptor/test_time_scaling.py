"""Every verdict is invariant under the unit of time, of the inputs and of the outputs
(issue 17): the default tolerance decides on the time-normalized data.

References: systems of hidden known structure (``test_analysis._build``: a controllable
finite part, uncontrollable modes ``unc``, Jordan chains at infinity ``inf_sizes`` and the
input matrices of the Weierstrass form, hidden by random orthogonal or general
transformations), whose verdicts are exact by construction
(``test_analysis.exact_control_verdicts``); observability is checked on the dual
construction.  The mathematics: ``A -> a A`` multiplies the finite poles, zeros and
uncontrollable modes by ``a`` and changes no structure; ``B -> b B``, ``C -> c C`` change
nothing but ``G`` by a constant.
"""

import os
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import IllConditionedWarning
from descriptor.pencil._scaling import normalizes_time, time_normalization, time_scale

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_analysis import _build, assert_same_eigenvalues, exact_control_verdicts  # noqa: E402
from test_analysis import structures as _structures  # noqa: E402

TIME_UNITS = (1e-9, 1e-6, 1e-3, 1e3, 1e6, 1e9)
HEAVY = settings.default.max_examples > 100
FEW = settings(max_examples=settings.default.max_examples if HEAVY else 25, deadline=None)


def _scaled(G, a=1.0, b=1.0, c=1.0, d=None):
    d = b * c if d is None else d
    return ds.dss(a * G.A, b * G.B, c * G.C, d * G.D, G.E, dt=G.dt)


def _quietly(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        return fn(*args, **kwargs)


def _exact(c):
    want = exact_control_verdicts(c["J"], c["B1"], c["N"], c["B2"])
    unc = np.asarray(c["unc"], dtype=complex)
    want["stab"] = want["impulse"] and bool(np.all(unc.real < 0))
    want["index"] = max(c["inf_sizes"], default=0)
    want["unc"] = unc
    return want


def _structure_verdicts(G):
    st_ = ds.structure(G)
    return {
        "regular": st_.regular,
        "index": ds.index(G),
        "divisors": st_.infinite_divisors,
        "n_finite": st_.n_finite,
        "impulse_free": ds.is_impulse_free(G),
        "proper": ds.is_proper(G),
    }


def assert_scaled_values(computed, reference, a, what):
    """``computed / a`` and ``reference`` are the same multiset, to ``1e-4`` relative:
    the accuracy of a defective eigenvalue of order up to 3 (``eps^(1/3)``), far below any
    difference a lost or spurious value would make."""
    from scipy.optimize import linear_sum_assignment

    x = np.asarray(computed, dtype=complex) / a
    y = np.asarray(reference, dtype=complex)
    assert x.shape == y.shape, f"{what}: {x} vs {y}"
    if x.size:
        cost = np.abs(x[:, None] - y[None, :])
        r, k = linear_sum_assignment(cost)
        assert np.all(cost[r, k] <= 1e-4 * np.maximum(1.0, np.abs(y[k]))), f"{what}: {x} vs {y}"


def structures():
    # no defective finite eigenvalue (they move like eps^(1/k) and make the pole
    # comparison a matter of the cluster tolerance, not of the units)
    return _structures(eigs=(-2.0, -1.0, -0.5, 1.0, 2.0, complex(-1, 1), complex(0.5, 2)))


@FEW
@given(structures(), st.sampled_from(TIME_UNITS), st.integers(-9, 9), st.integers(-9, 9))
def test_controllability_and_structure_do_not_depend_on_units(spec, a, kb, kc):
    G0, c = _build(spec)
    if G0 is None:
        return
    want = _exact(c)
    G = _scaled(G0, a, 10.0**kb, 10.0**kc)
    v = _quietly(_structure_verdicts, G)
    assert v["regular"] and v["index"] == want["index"]
    assert v["divisors"] == tuple(sorted(h for h in c["inf_sizes"]))
    assert v["impulse_free"] is (want["index"] <= 1)
    assert v == _quietly(_structure_verdicts, G0)
    if want["index"] <= 1:
        assert v["proper"]
    got = _quietly(
        lambda: (
            ds.is_r_controllable(G),
            ds.is_impulse_controllable(G),
            ds.is_c_controllable(G),
            ds.is_stabilizable(G),
        )
    )
    assert got == (want["r"], want["impulse"], want["c"], want["stab"])
    rep = _quietly(ds.controllability_report, G)
    assert rep.rank_EB == want["rank_EB"]
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues / a, want["unc"], "modes")
    # poles scale with the time unit
    poles = _quietly(ds.structure, G).finite_eigenvalues
    assert_scaled_values(poles, _quietly(ds.structure, G0).finite_eigenvalues, a, "poles")


@FEW
@given(structures(), st.sampled_from(TIME_UNITS), st.integers(-9, 9), st.integers(-9, 9))
def test_observability_does_not_depend_on_units(spec, a, kb, kc):
    G0, c = _build(spec, dual=True)
    if G0 is None:
        return
    want = _exact(c)
    G = _scaled(G0, a, 10.0**kb, 10.0**kc)
    got = _quietly(
        lambda: (
            ds.is_r_observable(G),
            ds.is_impulse_observable(G),
            ds.is_c_observable(G),
            ds.is_detectable(G),
        )
    )
    assert got == (want["r"], want["impulse"], want["c"], want["stab"])
    rep = _quietly(ds.observability_report, G)
    assert rep.rank_EC == want["rank_EB"]
    assert_same_eigenvalues(rep.unobservable_eigenvalues / a, want["unc"], "modes")


@FEW
@given(structures(), st.sampled_from(TIME_UNITS), st.integers(-6, 6), st.integers(-6, 6))
def test_zeros_scale_with_the_time_unit(spec, a, kb, kc):
    """``(a A, a b B, c C, b c D, E)`` is the system in the time unit ``s' = a s``
    (``G'(s') = b c G(s' / a)``): its zeros are ``a`` times those of the unscaled system;
    the input-decoupling zeros are the hidden uncontrollable modes (exact)."""
    G0, c = _build(spec)
    if G0 is None:
        return
    z0 = _quietly(ds.system_zeros, G0)
    z = _quietly(ds.system_zeros, _scaled(G0, a, a * 10.0**kb, 10.0**kc, 10.0 ** (kb + kc)))
    assert_same_eigenvalues(z.input_decoupling_zeros / a, _exact(c)["unc"], "decoupling zeros")
    assert z.infinite_zero_orders == z0.infinite_zero_orders
    assert z.normal_rank == z0.normal_rank
    assert (z.right_indices, z.left_indices) == (z0.right_indices, z0.left_indices)
    assert_scaled_values(z.invariant_zeros, z0.invariant_zeros, a, "invariant zeros")


@FEW
@given(structures(), st.sampled_from(TIME_UNITS))
def test_split_and_weierstrass_do_not_depend_on_the_time_unit(spec, a):
    """The default split and Weierstrass form of ``(a A, E)``: the same structure, the
    blocks of ``A`` in the user's units (the power of two undone exactly), the finite
    eigenvalues ``a`` times the hidden ones."""
    G0, c = _build(spec)
    if G0 is None:
        return
    A, E = a * G0.A, G0.E
    sp = _quietly(ds.finite_infinite_split, A, E)
    assert sp.infinite_divisors == tuple(sorted(c["inf_sizes"]))
    scale = np.linalg.norm(A, 1)
    assert np.linalg.norm(sp.Q.T @ A @ sp.Z - sp.A, 1) <= 1e-12 * scale
    assert sp.time_scale == time_normalization(A, E)
    W = _quietly(ds.weierstrass, A, E)
    assert W.n_finite == sp.n_finite == G0.nstates - sum(c["inf_sizes"])
    assert_scaled_values(
        np.linalg.eigvals(W.J), _quietly(ds.structure, G0).finite_eigenvalues, a, "J"
    )


@pytest.mark.parametrize("a", TIME_UNITS)
def test_a_tiny_e_next_to_a_is_judged_against_its_own_norm(a):
    """``E = diag(1, 1e-6, 0)``, ``A = I``, times ``a`` in time: index 1, two finite
    eigenvalues ``a`` and ``1e6 a`` (constructed pencil) in every unit, no warning."""
    E = np.diag([1.0, 1e-6, 0.0])
    A = a * np.eye(3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        G = ds.dss(A, [[1.0], [1.0], [1.0]], [[1.0, 1.0, 1.0]], 0, E)
        assert ds.index(G) == 1 and ds.is_impulse_free(G) and ds.is_proper(G)
        sp = ds.finite_infinite_split(A, E)
        assert sp.n_finite == 2
        assert ds.to_ss(G).nstates == 2
        assert ds.is_r_controllable(G) and ds.is_r_observable(G)
    # the Sylvester decoupling of weierstrass (LAPACK tgsyl) runs in the user's units and
    # may warn for the far-apart eigenvalues a and 1e6 a; its structure and J are right
    w = np.sort(np.abs(_quietly(ds.weierstrass, A, E).J.diagonal()))
    assert np.allclose(w, [a, 1e6 * a], rtol=1e-9)


def test_the_rule_is_one():
    """Default tolerance: normalized; an explicit atol or rtol: used as given; the factor
    of the pencil layer and of the structure are the same power of two."""
    rng = np.random.default_rng(0)
    assert normalizes_time(None, None)
    assert not normalizes_time(1e-9, None) and not normalizes_time(None, 1e-9)
    for _ in range(20):
        A = rng.standard_normal((4, 4)) * 10.0 ** rng.uniform(-12, 12)
        E = rng.standard_normal((4, 4)) * 10.0 ** rng.uniform(-12, 12)
        c = time_normalization(A, E)
        assert np.log2(c) == round(np.log2(c))
        assert 0.5 <= np.linalg.norm(c * A, 1) / np.linalg.norm(E, 1) <= 2.0
        assert time_scale(A, E, atol=1e-3) == time_scale(A, E, rtol=1e-3) == 1.0
    assert time_normalization(np.zeros((2, 2)), np.eye(2)) == 1.0


# --------------------------------------------------------------- the series RLC in SI units
# L i' = u - R i - v_C (x1 = i, L = 1e-9 H), C v_C' = i (x2 = v_C, C = 1e-12 F),
# 0 = u - R i - v_C - x3 (x3 = L i', R = 50 ohm); output v_C: G = 1 / (LC s^2 + RC s + 1).
RLC_L, RLC_C, RLC_R = 1e-9, 1e-12, 50.0
RLC_UNITS = (1e-9, 1e-6, 1.0, 1e6, 1e9)


def _rlc_si(a=1.0):
    """The RLC in the time unit ``t = a t'``: ``E dx/dt' = a A x + a B u`` (A and B times
    ``a``, E unchanged), so that ``G'(s') = G(s' / a)`` and the poles are ``a`` times."""
    E = np.diag([RLC_L, RLC_C, 0.0])
    A = np.array([[0.0, 0, 1], [1, 0, 0], [-RLC_R, -1, -1]])
    return ds.dss(a * A, a * np.array([[0.0], [0], [1]]), [[0.0, 1, 0]], 0, E)


def _rlc_state_space():
    """The eliminated state-space model (by hand: x3 = u - R i - v_C), states (i, v_C)."""
    M = np.array([[-RLC_R / RLC_L, -1 / RLC_L], [1 / RLC_C, 0.0]])
    return M, np.array([[1 / RLC_L], [0.0]]), np.array([[0.0, 1.0]])


def _rlc_poles():
    """The exact poles: roots of L C s^2 + R C s + 1 (quadratic formula, complex pair)."""
    a2, a1 = RLC_L * RLC_C, RLC_R * RLC_C
    disc = np.sqrt(complex(a1**2 - 4 * a2))
    return (-a1 + disc) / (2 * a2), (-a1 - disc) / (2 * a2)


def _rlc_step(t):
    """Exact step response of G: the partial fractions of G(s) / s at the exact poles,
    ``y = 1 + sum_k e^{p_k t} / (L C p_k (p_k - p_j))``."""
    p1, p2 = _rlc_poles()
    lc = RLC_L * RLC_C
    y = 1 + np.exp(p1 * t) / (lc * p1 * (p1 - p2)) + np.exp(p2 * t) / (lc * p2 * (p2 - p1))
    return y.real


def _strict(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        return fn(*args, **kwargs)


def test_rlc_hankel_reference():
    """The reference values: control.hsvd of the hand-eliminated state-space model."""
    import control as ct

    hsv = np.asarray(ct.hsvd(ct.ss(*_rlc_state_space(), 0)))
    assert np.allclose(hsv, [0.653, 0.153], atol=1e-3)
    assert np.allclose(_rlc_step(np.array([0.0])), 0.0, atol=1e-12)


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_hsvd_and_gram_in_every_time_unit(a):
    """Hankel singular values are invariant under the unit of time (a unitary change of
    the time axis of the Hankel operator); with ``t = a t'`` the proper Gramians are
    ``a Gpc`` and ``Gpo / a`` (see :func:`descriptor.gram`).  Reference: control.hsvd and
    control.gram of the hand-eliminated model, lifted by ``x3 = -R i - v_C``."""
    import control as ct

    M, b, c = _rlc_state_space()
    ref = np.asarray(ct.hsvd(ct.ss(M, b, c, 0)))
    G = _rlc_si(a)
    hsv = _strict(ds.hsvd, G)
    assert hsv.shape == (2,)
    assert np.allclose(hsv, ref, rtol=1e-8, atol=0)
    lift = np.array([[1.0, 0], [0, 1], [-RLC_R, -1]])
    Pc = lift @ np.asarray(ct.gram(ct.ss(M, b, c, 0), "c")) @ lift.T
    Gpc = _strict(ds.gram, G, "c")
    assert np.allclose(Gpc, a * Pc, rtol=1e-8, atol=1e-8 * a * np.abs(Pc).max())
    Gpo = _strict(ds.gram, G, "o")
    Gpo_1 = _strict(ds.gram, _rlc_si(1.0), "o")
    assert np.abs(Gpo).max() > 0
    assert np.allclose(Gpo, Gpo_1 / a, rtol=1e-8, atol=1e-8 * np.abs(Gpo_1).max() / a)
    E = G.E
    assert np.allclose(np.sort(np.sqrt(np.linalg.eigvals(Gpc @ E.T @ Gpo @ E).real.clip(0)))[
        ::-1][:2], ref, rtol=1e-6)  # fmt: skip


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_balanced_reduction_in_every_time_unit(a):
    """Order 1 of the two-state RLC: the error bound of balanced truncation,
    ``sigma_2 <= ||G - G_r||_inf <= 2 sigma_2`` (sigma from control.hsvd of the
    hand-eliminated model), in every unit of time; the reduced pole is ``a`` times the
    one of the unit 1."""
    import control as ct

    sig = np.asarray(ct.hsvd(ct.ss(*_rlc_state_space(), 0)))
    G = _rlc_si(a)
    Gr = _strict(ds.balanced_reduction, G, 1)
    assert Gr.nstates == 1
    err = ds.linfnorm(G - Gr)[0]
    assert sig[1] * (1 - 1e-6) <= err <= 2 * sig[1] * (1 + 1e-6)
    p1 = _strict(ds.balanced_reduction, _rlc_si(1.0), 1).poles()
    assert np.allclose(Gr.poles(), a * p1, rtol=1e-8)


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_sampling_in_every_time_unit(a):
    """``sample_system(G', Ts / a)``: poles ``exp(p Ts)`` of the exact poles ``p``, in every
    unit of time; the RLC is impulse-free, so zoh works."""
    Ts = 1e-11
    G = _rlc_si(a)
    assert ds.is_impulse_free(G)
    Gd = _strict(ds.sample_system, G, Ts / a)
    want = np.sort_complex(np.exp(np.array(_rlc_poles()) * Ts))
    got = np.sort_complex(Gd.poles())
    assert got.shape == (2,)
    assert np.allclose(got, want, rtol=1e-9)


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_step_and_initial_responses_in_every_time_unit(a):
    """Step response: the exact one (partial fractions of G(s)/s at the exact poles), at
    the times ``T / a`` of the unit ``t = a t'``; it rises from 0.  Initial response of a
    consistent state: expm of the hand-eliminated model (scipy)."""
    import scipy.linalg as sla

    T = np.linspace(0.0, 1e-9, 50)
    G = _rlc_si(a)
    r = ds.step_response(G, T / a)
    y = np.squeeze(r.outputs)
    assert abs(y[0]) <= 1e-9
    assert np.allclose(y, _rlc_step(T), atol=1e-7)
    info = ds.step_info(G, T / a)
    assert info["RiseTime"] > 0
    x0 = np.array([1e-3, 1.0, 0.0])
    x0[2] = -RLC_R * x0[0] - x0[1]  # consistent: the algebraic equation at u = 0
    M, _, _ = _rlc_state_space()
    ref = np.array([(sla.expm(M * t) @ x0[:2])[1] for t in T])
    yi = np.squeeze(ds.initial_response(G, T / a, x0).outputs)
    assert np.abs(yi).max() > 0.1
    assert np.allclose(yi, ref, atol=1e-7 * np.abs(ref).max())


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_norms_in_every_time_unit(a):
    """``||G'||_2 = sqrt(a) ||G||_2`` (``int |G(j w / a)|^2 dw = a int |G|^2``), reference
    ``sqrt(C P C^T)`` with the Gramian of control.gram of the hand-eliminated model; the
    L-infinity norm is invariant: 1 at w = 0 (damping ratio ``R/2 sqrt(C/L) > 1/sqrt(2)``:
    no resonance peak)."""
    import control as ct

    M, b, c = _rlc_state_space()
    h2 = np.sqrt((c @ np.asarray(ct.gram(ct.ss(M, b, c, 0), "c")) @ c.T)[0, 0])
    G = _rlc_si(a)
    assert np.isclose(_strict(ds.h2norm, G), np.sqrt(a) * h2, rtol=1e-10)
    g, w = _strict(ds.linfnorm, G)
    assert np.isclose(g, 1.0, rtol=1e-10) and w == 0.0


@pytest.mark.parametrize("a", RLC_UNITS)
def test_rlc_with_a_derivative_proper_hankel_values_in_every_time_unit(a):
    """The RLC next to an index-2 block ``1e-9 s`` (``E = 1e-9 N_2``, ``A = I``, the
    realization of ``G = s`` of :func:`descriptor.hsvd`): the proper part goes through the
    finite/infinite decoupling (decided and separated on the time-normalized pencil); its
    Hankel singular values are those of the RLC (control.hsvd) in every time unit."""
    import control as ct
    import scipy.linalg as sla

    ref = np.asarray(ct.hsvd(ct.ss(*_rlc_state_space(), 0)))
    G = _rlc_si(a)
    E = sla.block_diag(G.E, 1e-9 * np.array([[0.0, 1], [0, 0]]))
    A = sla.block_diag(G.A, a * np.eye(2))
    B = np.vstack([G.B, a * np.array([[0.0], [-1]])])
    C = np.hstack([G.C, [[1.0, 0]]])
    Gi = ds.dss(A, B, C, 0, E)
    assert _strict(ds.index, Gi) == 2
    assert np.allclose(_strict(ds.hsvd, Gi), ref, rtol=1e-9)
    P = _strict(ds.gram, G, "c")
    assert np.allclose(_strict(ds.gram, Gi, "c")[:3, :3], P, atol=1e-9 * np.abs(P).max())
