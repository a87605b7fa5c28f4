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
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import IllConditionedWarning
from descriptor.pencil._scaling import normalizes_time, time_normalization, time_scale
from descriptor.pencil.decisions import DROP_MARGIN

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_analysis import _build, assert_same_eigenvalues, exact_control_verdicts  # noqa: E402
from test_analysis import structures as _structures  # noqa: E402

TIME_UNITS = (1e-9, 1e-6, 1e-3, 1e3, 1e6, 1e9)

#: ``seed, nc, m, a`` of the design tests: a case of ``test_design_cases.make_case`` (seed,
#: controllable order, inputs) and the time unit.
DESIGN_CASE = (
    st.integers(0, 10_000),
    st.integers(2, 4),
    st.integers(1, 2),
    st.sampled_from(TIME_UNITS),
)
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


def assert_control_verdicts(G, want, a, dual=False):
    """The four controllability verdicts, ``rank [E, B]`` and the uncontrollable modes
    (divided by the time unit ``a``) of ``G`` are the exact ones ``want``; with ``dual``,
    the observability verdicts, ``rank [E; C]`` and the unobservable modes."""
    if dual:
        fns = (ds.is_r_observable, ds.is_impulse_observable, ds.is_c_observable)
        fns += (ds.is_detectable,)
    else:
        fns = (ds.is_r_controllable, ds.is_impulse_controllable, ds.is_c_controllable)
        fns += (ds.is_stabilizable,)
    got = _quietly(lambda: tuple(f(G) for f in fns))
    assert got == (want["r"], want["impulse"], want["c"], want["stab"])
    rep = _quietly(ds.observability_report if dual else ds.controllability_report, G)
    assert (rep.rank_EC if dual else rep.rank_EB) == want["rank_EB"]
    modes = rep.unobservable_eigenvalues if dual else rep.uncontrollable_eigenvalues
    assert_same_eigenvalues(modes / a, want["unc"], "modes")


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
    assert_control_verdicts(G, want, a)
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
    assert_control_verdicts(G, want, a, dual=True)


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
    G = _scaled(G0, a, a * 10.0**kb, 10.0**kc, 10.0 ** (kb + kc))
    z = _quietly(ds.system_zeros, G)
    # DescriptorStateSpace.zeros (AG08BD) decides on the same data (one computation)
    assert_scaled_values(_quietly(G.zeros), z0.invariant_zeros, a, "G.zeros()")
    assert_scaled_values(_quietly(G0.zeros), z0.invariant_zeros, 1.0, "G0.zeros()")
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


# ------------------------------------------- the layers above the pencil (issue 17, part 2)
# Kronecker-like form, additive decompositions, realizations, the design layer and the
# improper Hankel singular values: the same verdicts in every unit of time, of the inputs
# and of the outputs.  References as above (hidden known structure, exact by construction)
# and the constructed systems of ``test_realization.padded_system`` (known minimal order).

from test_design_cases import make_case as make_design_case  # noqa: E402
from test_design_cases import random_poles  # noqa: E402
from test_realization import padded_system  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "pencil"))
from _pencil_cases import match_eigenvalues  # noqa: E402
from strategies import pencil_cases  # noqa: E402

WIDE_UNITS = (1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9)


def _klf_shape(klf):
    return (klf.rows, klf.cols, klf.right_staircase, klf.left_staircase)


@settings(
    max_examples=settings.default.max_examples if HEAVY else 25,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(pencil_cases(max_size=16), st.sampled_from(TIME_UNITS))
def test_kronecker_like_form_does_not_depend_on_the_time_unit(case, a):
    """``kronecker_like_form(a A, E)``: the block sizes and staircase dimensions of
    ``(A, E)``; the transformed ``A`` in the user's units (``Q^T (a A) Z``)."""
    from descriptor.pencil import kronecker_like_form

    A, E = case.A, case.E
    k0 = _quietly(kronecker_like_form, A, E)
    k1 = _quietly(kronecker_like_form, a * A, E)
    assert _klf_shape(k1) == _klf_shape(k0)
    scale = max(np.linalg.norm(a * A, 1), 1e-300)
    assert np.linalg.norm(k1.Q.T @ (a * A) @ k1.Z - k1.A, 1) <= 1e-10 * scale


def _with_fast_state(A, E, B, C, seed):
    """``(A, E, B, C)`` with one more state ``1e-6 x' = -x + b u`` (a finite pole ``-1e6``,
    stable, coupled to the others, seen by every output), hidden again by random orthogonal
    transformations: one more finite pole, the same infinite structure and the same
    controllability verdicts; at ``a = 1e9`` the singular value ``1e-6`` of ``E`` lies
    below a threshold relative to ``a ||A||`` (constructed)."""
    rng = np.random.default_rng(seed + 1)
    A, E, B, C = (np.asarray(M, dtype=float) for M in (A, E, B, C))
    n, m = B.shape
    A1 = np.zeros((n + 1, n + 1))
    E1 = np.zeros((n + 1, n + 1))
    A1[:n, :n], E1[:n, :n] = A, E
    A1[n, n], E1[n, n] = -1.0, 1e-6
    A1[:n, n] = rng.standard_normal(n)  # the fast state drives the others
    B1 = np.vstack([B, rng.standard_normal((1, m))])
    C1 = np.hstack([C, rng.standard_normal((C.shape[0], 1))])
    P = np.linalg.qr(rng.standard_normal((n + 1, n + 1)))[0]
    Q = np.linalg.qr(rng.standard_normal((n + 1, n + 1)))[0]
    return P @ A1 @ Q, P @ E1 @ Q, P @ B1, C1 @ Q


def _fast(G, seed):
    A, E, B, C = _with_fast_state(G.A, G.E, G.B, G.C, seed)
    return ds.dss(A, B, C, G.D, E, dt=G.dt)


@FEW
@given(
    structures(),
    st.sampled_from(TIME_UNITS),
    st.integers(-9, 9),
    st.integers(-9, 9),
    st.booleans(),
)
def test_additive_decomposition_does_not_depend_on_units(spec, a, kb, kc, fast):
    """``G1 + G2``: the orders of the finite-infinite decomposition are the number of
    finite eigenvalues and of infinite ones of the construction in every unit (with
    ``fast``, one more finite pole ``-1e6``, :func:`_with_fast_state`); the poles of ``G1``
    are ``a`` times those of the unit 1; the stable-unstable orders are the same as at the
    unit 1."""
    G0, c = _build(spec)
    if G0 is None:
        return
    if fast and max(c["inf_sizes"], default=0) <= 2:
        # (next to a chain at infinity of order k >= 3 the two parts are separated by
        # Dif ~ (1e-6)^k only, below the threshold: additive_decomposition refuses with
        # IllPosedError; chains of order 2: test_a_fast_mode_next_to_an_index_two_chain)
        G0 = _fast(G0, spec["seed"])
    n = G0.nstates
    ni = sum(c["inf_sizes"])
    G = _scaled(G0, a, 10.0**kb, 10.0**kc)
    G1, G2, rep = _quietly(ds.additive_decomposition, G, report=True)
    assert rep.orders == (n - ni, ni)
    G1_0 = _quietly(ds.additive_decomposition, G0)[0]
    assert_scaled_values(G1.poles(), G1_0.poles(), a, "poles of G1")
    if n - ni and not np.any(np.abs(_quietly(ds.structure, G0).finite_eigenvalues.real) < 1e-6):
        rep0 = _quietly(ds.additive_decomposition, G0, "stable-unstable", report=True)[2]
        rep1 = _quietly(ds.additive_decomposition, G, "stable-unstable", report=True)[2]
        assert rep1.orders == rep0.orders


@settings(max_examples=settings.default.max_examples if HEAVY else 10, deadline=None)
@given(
    st.integers(0, 2**16),
    st.sampled_from(WIDE_UNITS),
    st.integers(-9, 9),
    st.integers(-9, 9),
    st.booleans(),
)
def test_minimal_and_irreducible_orders_do_not_depend_on_units(seed, a, kb, kc, minimal):
    """The constructed systems of known minimal order (``padded_system``: a minimal part
    with finite modes and chains at infinity, uncontrollable, unobservable and
    non-dynamic padding, hidden), with the time scaled by ``a`` in ``1e-9..1e9`` and the
    inputs and outputs by ``1e-9..1e9``: the same order (the known one for the minimal
    realization) and the same kinds of removed modes."""
    rng = np.random.default_rng(seed)
    G0, nmin = padded_system(rng, 3, [2], 2, 2, 1, 2, 2)
    G = _scaled(G0, a, 10.0**kb, 10.0**kc)
    fn = ds.minimal_realization if minimal else ds.irreducible_realization
    G0m, r0 = _quietly(fn, G0, report=True)
    Gm, r1 = _quietly(fn, G, report=True)
    if minimal:
        assert G0m.nstates == nmin
    assert Gm.nstates == G0m.nstates
    assert r1.modes == r0.modes
    # the stage that removes a mode may change with a decision at the rounding level
    # (a fragile one, reported and warned about): the kinds of the modes do not
    if not (r0.fragile or r1.fragile):
        assert r1.removed == r0.removed


@FEW
@given(*DESIGN_CASE, st.integers(-9, 9), st.booleans())
def test_stabilizing_place_does_not_depend_on_units(seed, nc, m, a, kb, fast):
    """``place(sys, sdeg=a s)`` in the time unit ``a`` and the input unit ``b``
    (hidden-structure systems of ``test_design_cases``, with ``fast`` one more stable
    finite pole ``-1e6``): the closed loop has the same number of finite poles, all with
    real part below ``a s`` (the stability degree is a rate)."""
    case = make_design_case(seed, nc, m, nc, min(m, nc))
    A, E, B = case.A, case.E, case.B
    C = np.ones((1, A.shape[0]))
    if fast:
        A, E, B, C = _with_fast_state(A, E, B, C, seed)
    sdeg = -0.5
    out = []
    for t, b in ((1.0, 1.0), (a, 10.0**kb)):
        G = ds.dss(t * A, b * B, C, 0, E)
        d = _quietly(ds.place, G, sdeg=t * sdeg)
        w = sla_eigvals(t * A - b * B @ d.K, E)
        w = w[np.isfinite(w)]
        assert np.all(w.real < t * sdeg * (1 - 1e-6)), (t, w)
        out.append((d.n_finite, d.index, w.size))
    assert out[0] == out[1]


@FEW
@given(*DESIGN_CASE, st.integers(-9, 9))
def test_given_pd_gains_are_judged_the_same_in_every_unit(seed, nc, m, a, kb):
    """``pd_design_from_gains`` of the gains of ``place_pd`` mapped to the units
    ``(a A, b B)`` (``Kp -> a Kp / b``, ``Kd -> Kd / b``, an identical closed loop in the
    new units): the same number of finite poles, index and modes; the poles ``a`` times."""
    case = make_design_case(seed, nc, m, nc - 1, min(m, nc))
    poles = random_poles(seed, case.rank_EB)
    C = np.ones((1, case.A.shape[0]))
    G0 = ds.dss(case.A, case.B, C, 0, case.E)
    d0 = _quietly(ds.place_pd, G0, poles)
    b = 10.0**kb
    G = ds.dss(a * case.A, b * case.B, C, 0, case.E)
    d = _quietly(ds.pd_design_from_gains, G, a * d0.Kp / b, d0.Kd / b, a * poles)
    assert (d.n_finite, d.index, d.modes) == (d0.n_finite, d0.index, d0.modes)
    assert_scaled_values(d.poles, d0.poles, a, "closed-loop poles")


def sla_eigvals(A, E):
    import scipy.linalg as sla

    return sla.eigvals(A, E)


def _with_polynomial_part(G, a, degree):
    """``G`` (proper, from ``_rlc_si(a)``) plus the polynomial ``tau s + (tau s)^2 ...`` of
    ``degree`` realized by one nilpotent chain (``E = tau N``, ``A = a I``), in the time
    unit ``a`` (the chain's ``A`` and ``B`` times ``a`` as the RLC's): a system of index
    ``degree + 1`` whose polynomial part is ``sum_{k=1..degree} (tau s / a)^k``."""
    import scipy.linalg as sla

    k = degree + 1
    tau = 1e-9
    E = sla.block_diag(G.E, tau * np.eye(k, k=1))
    A = sla.block_diag(G.A, a * np.eye(k))
    Bi = np.zeros((k, 1))
    Bi[-1, 0] = -a
    Ci = np.zeros((1, k))
    Ci[0, : k - 1] = 1.0
    return ds.dss(A, np.vstack([G.B, Bi]), np.hstack([G.C, Ci]), 0, E)


@pytest.mark.parametrize("degree", [1, 2])
@pytest.mark.parametrize("a", RLC_UNITS)
def test_improper_hankel_values_do_not_depend_on_the_time_unit(a, degree):
    """The RLC plus ``sum_k (tau s)^k`` (``tau = 1e-9 s``, a chain of ``degree + 1`` at
    infinity): the improper Hankel singular values are those of the block Hankel matrix
    of the Markov parameters at infinity in the time unit of the time-normalized pencil,
    so they are the same in every time unit (up to rounding); their number of nonzero
    values is the order ``degree + 1`` of a minimal realization of the polynomial part
    (the chain is minimal by construction: driven at its last state, seen at the
    others), and the reduction and the minimal realization keep it in every unit."""
    G = _with_polynomial_part(_rlc_si(a), a, degree)
    G1 = _with_polynomial_part(_rlc_si(1.0), 1.0, degree)
    h = _quietly(ds.hsvd, G, part="improper")
    h1 = _quietly(ds.hsvd, G1, part="improper")
    # n2 = degree + 2 infinite eigenvalues: the chain and the RLC's algebraic state x3
    assert h.shape == h1.shape == (degree + 2,)
    assert np.allclose(h, h1, rtol=1e-8, atol=1e-8 * h1[0])
    assert np.count_nonzero(h > 1e-8 * h[0]) == degree + 1
    Gr = _quietly(ds.balanced_reduction, G, 2)
    assert Gr.nstates == 2 + degree + 1
    assert _quietly(ds.minimal_realization, G).nstates == 2 + degree + 1


def _fast_mode_system(a, seed=1):
    """``E = diag(1, 1e-6, 0)``, ``A = a diag(-1, -2, 1)``, hidden by random orthogonal
    transformations (constructed): two finite poles ``-a`` and ``-2e6 a``, one non-dynamic
    mode (index 1); one input and one output reaching every state."""
    rng = np.random.default_rng(seed)
    P = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    Q = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    E = P @ np.diag([1.0, 1e-6, 0.0]) @ Q
    A = P @ np.diag([-1.0, -2.0, 1.0]) @ Q
    return ds.dss(a * A, P @ np.ones((3, 1)), np.ones((1, 3)) @ Q, 0, E)


@pytest.mark.parametrize("a", TIME_UNITS)
def test_a_fast_mode_next_to_a_slow_one_in_every_time_unit(a):
    """The fast pole ``-2e6 a`` is a finite pole in every time unit (before: at ``a = 1e9``
    the threshold of ``(a A, E)`` exceeded the singular value 1e-6 of ``E``, so that
    ``additive_decomposition`` found one finite pole instead of two and
    ``place(sdeg=...)`` raised InfeasiblePlacementError)."""
    G = _fast_mode_system(a)
    A, E, B = np.asarray(G.A), np.asarray(G.E), np.asarray(G.B)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        G1, G2, rep = ds.additive_decomposition(G, report=True)
        assert rep.orders == (2, 1)
        assert_scaled_values(G1.poles(), [-1.0, -2e6], a, "poles of G1")
        assert ds.additive_decomposition(G, "stable-unstable", report=True)[2].orders == (2, 1)
        d = ds.place(G, sdeg=-3.0 * a)
    w = sla_eigvals(A - B @ d.K, E)
    w = w[np.isfinite(w)]
    assert w.size == 2 and np.all(w.real < -3.0 * a)


@pytest.mark.parametrize("a", TIME_UNITS)
def test_kronecker_like_form_of_a_fast_mode_in_every_time_unit(a):
    """``kronecker_like_form`` of the pencil above: one infinite eigenvalue (``rows[0]`` =
    ``cols[0]`` = 1: the block of the infinite structure) and two finite ones in every
    time unit."""
    from descriptor.pencil import kronecker_like_form

    G = _fast_mode_system(a)
    klf = kronecker_like_form(np.asarray(G.A), np.asarray(G.E))
    assert (klf.rows, klf.cols) == ((1, 2, 0), (1, 2, 0))


def _lqr_in_units(A, E, B, a, b):
    """``lqr`` of ``(a A, E, a b B)`` with the weights ``(a Q, a b^2 R)``, ``Q = I``,
    ``R = I``: the problem in the time unit ``a`` and the input unit ``b`` (the cost
    ``int x'Qx + u'Ru dt`` with ``dt = a dt'`` and ``u = b u'``): the same Riccati
    solution, the gain ``K / b`` and the poles ``a`` times those of the unit 1."""
    n, m = B.shape
    return ds.lqr(a * A, a * b * B, a * np.eye(n), a * b * b * np.eye(m), E=E)


@pytest.mark.parametrize("a", TIME_UNITS)
@pytest.mark.parametrize("b", [1e-6, 1.0, 1e6])
def test_lqr_of_a_fast_mode_in_every_unit(a, b):
    """The system above: two finite closed-loop poles in every unit (before: one at
    ``a = 1e9``, the fast pole lost in the rank of ``E``; a RiccatiError at ``1e-9``)."""
    G = _fast_mode_system(1.0)
    A, E, B = np.asarray(G.A), np.asarray(G.E), np.asarray(G.B)
    K0, X0, w0 = _quietly(_lqr_in_units, A, E, B, 1.0, 1.0)
    K, X, w = _quietly(_lqr_in_units, A, E, B, a, b)
    assert w0.size == w.size == 2
    assert_scaled_values(w, w0, a, "closed-loop poles")
    assert np.allclose(K * b, K0, rtol=1e-6, atol=1e-6 * np.abs(K0).max())


@FEW
@given(*DESIGN_CASE, st.integers(-6, 6), st.booleans())
def test_lqr_does_not_depend_on_units(seed, nc, m, a, kb, fast):
    """Hidden-structure systems of ``test_design_cases`` (controllable, impulse
    controllable, ``rank E < n``; with ``fast`` one more stable finite pole ``-1e6``): the
    lqr problem in the time unit ``a`` and the input unit ``b`` has the gain ``K / b`` and
    the closed-loop poles ``a`` times those of the unit 1 (the same number: ``rank E``)."""
    case = make_design_case(seed, nc, m, nc - 1, min(m, nc))
    A, E, B = case.A, case.E, case.B
    if fast:
        A, E, B, _ = _with_fast_state(A, E, B, np.ones((1, A.shape[0])), seed)
    b = 10.0**kb
    K0, _, w0 = _quietly(_lqr_in_units, A, E, B, 1.0, 1.0)
    K, _, w = _quietly(_lqr_in_units, A, E, B, a, b)
    assert w.size == w0.size == case.rank_E + fast
    assert_scaled_values(w, w0, a, "closed-loop poles")
    assert np.allclose(K * b, K0, rtol=1e-5, atol=1e-5 * np.abs(K0).max())


@settings(
    max_examples=settings.default.max_examples if HEAVY else 25,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(
    pencil_cases(max_size=14),
    st.sampled_from(WIDE_UNITS),
    st.lists(st.floats(-4.0, 4.0), min_size=28, max_size=28),
)
def test_balanced_structure_does_not_depend_on_the_units_of_the_states(case, a, exps):
    """``pencil_structure(Dl (a A) Dr, Dl E Dr, balance=True)`` (and ``weierstrass`` of a
    regular one) with diagonal ``Dl``, ``Dr``
    of entries ``10^-4..10^4`` (the units of the equations and of the states) and the time
    unit ``a``: the constructed structure (``_pencil_cases``: blocks hidden by a random
    equivalence) and the finite eigenvalues ``a`` times those of ``(A, E)``."""
    A, E = case.A, case.E
    m, n = A.shape
    dl = 10.0 ** np.asarray(exps[:m])
    dr = 10.0 ** np.asarray(exps[14 : 14 + n])
    s0 = _quietly(ds.pencil_structure, A, E)
    s1 = _quietly(ds.pencil_structure, dl[:, None] * (a * A) * dr, dl[:, None] * E * dr,
                  balance=True)  # fmt: skip
    assert (s1.right_indices, s1.left_indices) == (s0.right_indices, s0.left_indices)
    assert s1.infinite_divisors == s0.infinite_divisors == case.infinite
    assert s1.n_finite == s0.n_finite == case.eigenvalues.size
    # the eigenvalues of the construction, within the allowance of their Jordan blocks
    # (``match_eigenvalues``: ``(1e3 n eps ||(A, E)||)^(1/k)``, on the unscaled data)
    assert match_eigenvalues(s1.finite_eigenvalues / a, case, factor=1e5) <= 1.0
    if s1.regular:
        W = _quietly(ds.weierstrass, dl[:, None] * (a * A) * dr, dl[:, None] * E * dr,
                     balance=True)  # fmt: skip
        assert W.n_finite == case.eigenvalues.size
        assert tuple(sorted(W.infinite_blocks)) == case.infinite


def test_a_fast_mode_next_to_an_index_two_chain():
    """``N_2 (+) (-1, 1e-6)`` hidden by random orthogonal transformations (constructed: one
    finite eigenvalue ``-1e6``, one Jordan chain of size 2 at infinity), at the unit of
    time 1: the constructed structure at the default threshold and at ``rtol = 1e-10``.
    Before: the null spaces of ``E``, moved by the rounding ``eps / 1e-6`` through the small
    singular value of ``E``, made the first staircase block ``D`` (zero in the exact
    pencil) ``2e-11``, above the default threshold ``8e-14``: index 1 and a spurious finite
    eigenvalue near ``-2.5e10`` (SLICOT AG08BD gives the same); now a tilt of these null
    spaces by a perturbation of ``E`` of norm ``5e-17`` (``descriptor/pencil/_tilt.py``)
    removes that noise, and the tilt is one of the recorded decisions."""
    spec = {"nc": 0, "unc": [], "inf_sizes": [2], "m": 1, "p": 1, "mix": "orthogonal",
            "seed": 0}  # fmt: skip
    G = _fast(_build(spec)[0], 0)
    A, E = np.asarray(G.A), np.asarray(G.E)
    assert _quietly(ds.pencil_structure, A, E, rtol=1e-10).infinite_divisors == (2,)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        st_ = ds.pencil_structure(A, E)
    assert st_.infinite_divisors == (2,) and st_.n_finite == 1
    assert_scaled_values(st_.finite_eigenvalues, [-1e6], 1.0, "the fast eigenvalue")
    tilt = [d for d in st_.decisions if d.stage == "tilt of the null spaces of E"]
    assert len(tilt) == 1 and tilt[0].largest_dropped <= st_.tol / DROP_MARGIN


@pytest.mark.parametrize("inf", [[3], [1, 3], [2, 3], [2, 2]])
@pytest.mark.parametrize("seed", [0, 1])
def test_a_fast_mode_next_to_longer_chains(inf, seed):
    """The constructed systems of ``_build`` (one finite mode, the chains at infinity
    ``inf``, hidden by orthogonal transformations) with the fast state of
    :func:`_with_fast_state`: ``pencil_structure`` and both orders of
    ``finite_infinite_split`` give the constructed infinite structure, the finite
    eigenvalues are those of the construction and ``-1e6``, without a fragile decision, and
    the split is an orthogonal equivalence to rounding (``Q' A Z = A_split``).  Before: the
    noise of the null spaces of ``E`` (``eps / 1e-6``) cut every chain of order >= 2 in the
    first step or, for order 3, in the second step (the tilt at every staircase step,
    ``descriptor/pencil/_tilt.py``)."""
    from descriptor.pencil import finite_infinite_split

    spec = {"nc": 1, "unc": [], "inf_sizes": inf, "m": 1, "p": 1, "mix": "orthogonal",
            "seed": seed}  # fmt: skip
    G0, c = _build(spec)
    G = _fast(G0, seed)
    A, E = np.asarray(G.A), np.asarray(G.E)
    want = tuple(sorted(inf))
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        st_ = ds.pencil_structure(A, E)
        splits = [finite_infinite_split(A, E, order=o) for o in ("infinite_first", "finite_first")]
    assert st_.infinite_divisors == want and st_.n_finite == 2
    assert_scaled_values(st_.finite_eigenvalues, [*np.linalg.eigvals(c["J"]), -1e6], 1.0,
                         "finite eigenvalues")  # fmt: skip
    scale = max(np.linalg.norm(A, 2), np.linalg.norm(E, 2))
    for sp in splits:
        assert sp.infinite_divisors == want and sp.n_finite == 2
        assert np.linalg.norm(sp.Q.T @ A @ sp.Z - sp.A, 2) <= 1e3 * np.finfo(float).eps * scale
        assert np.linalg.norm(sp.Q.T @ E @ sp.Z - sp.E, 2) <= 1e3 * np.finfo(float).eps * scale


@pytest.mark.parametrize("fn", ["place", "place_pd"])
def test_discrete_stability_degree_is_honoured_whatever_the_scale_of_a(fn):
    """Discrete time, ``E = diag(1, 1, 0)``, ``A`` upper triangular with the eigenvalues
    0.5 and 2 (constructed; the mode 2 is reached by the input) and ``||A||_1 = 3.5``
    ``||E||_1``: every closed-loop pole inside the radius ``sdeg = 0.9`` (before:
    ``place_pd`` compared the scaled eigenvalues ``c lambda`` of the design's units,
    ``c = 1/4``, with the unscaled radius and kept the pole 2)."""
    E = np.diag([1.0, 1.0, 0.0])
    A = np.array([[0.5, 1.0, 0.0], [0.0, 2.0, 1.0], [0.0, 0.0, 1.0]])
    B = np.array([[0.0], [1.0], [0.0]])
    G = ds.dss(A, B, np.ones((1, 3)), 0, E, dt=1)
    d = _quietly(getattr(ds, fn), G, sdeg=0.9)
    Kp = d.K if fn == "place" else d.Kp
    Kd = np.zeros_like(Kp) if fn == "place" else d.Kd
    w = sla_eigvals(A - B @ Kp, E + B @ Kd)
    w = w[np.isfinite(w)]
    assert w.size == 2 and np.all(np.abs(w) <= 0.9 * (1 + 1e-9))
    # the kept pole 0.5 and the reflection 0.81 / 2 of the moved one
    assert_scaled_values(w, [0.5, 0.405], 1.0, "closed-loop poles")


@FEW
@given(structures(), st.integers(0, 2**31 - 1), st.floats(0.0, 6.0))
def test_verdicts_do_not_depend_on_the_units_of_the_states_after_balancing(spec, seed, decades):
    """State and equation units: ``(D1 E D2, D1 A D2, D1 B, C D2)`` with diagonal
    ``D1``, ``D2`` of entries ``10^u``, ``u`` uniform in ``[-decades, decades]`` (up to
    1e+-6), balanced by :func:`descriptor.balance_pencil` (SLICOT TG01AD, checked): every
    structure and
    controllability verdict is the exact one of the construction, and the poles and
    uncontrollable modes are those of the unscaled system (the scaling is an exact
    equivalence)."""
    G0, c = _build(spec)
    if G0 is None:
        return
    want = _exact(c)
    rng = np.random.default_rng(seed)
    n = G0.nstates
    d1, d2 = 10.0 ** rng.uniform(-decades, decades, (2, n))
    (A, E, B, C), _, _ = ds.balance_pencil(
        d1[:, None] * G0.A * d2, d1[:, None] * G0.E * d2, d1[:, None] * G0.B, G0.C * d2
    )
    Gb = _quietly(ds.dss, A, B, C, G0.D, E)
    v = _quietly(_structure_verdicts, Gb)
    assert v["regular"] and v["index"] == want["index"]
    assert v["divisors"] == tuple(sorted(h for h in c["inf_sizes"]))
    assert_control_verdicts(Gb, want, 1.0)
    # poles: those of the unscaled system, to the accuracy of their largest cluster (a
    # multiple uncontrollable mode equal to a pole makes a defective eigenvalue of order k,
    # accurate to about eps^(1/k))
    poles = _quietly(ds.structure, Gb).finite_eigenvalues
    ref = _quietly(ds.structure, G0).finite_eigenvalues
    k = max((int(np.sum(np.abs(ref - z) <= 1e-2 * (1 + abs(z)))) for z in ref), default=1)
    rel = max(1e-4, 10 * 1e-15 ** (1.0 / k))
    from scipy.optimize import linear_sum_assignment

    assert poles.shape == ref.shape
    if ref.size:
        cost = np.abs(poles[:, None] - ref[None, :])
        r, j = linear_sum_assignment(cost)
        assert np.all(cost[r, j] <= rel * np.maximum(1.0, np.abs(ref[j]))), (poles, ref)


def test_dss_names_the_balancing_for_a_pencil_singular_only_in_bad_units():
    """The first case the state-scaling property test found (``_build`` of two Jordan
    blocks at infinity of orders 2 and 1, one input and output, hidden orthogonally;
    rows and columns scaled by ``10^u``, ``u`` uniform in ``[-5, 5]``): singular at the
    default threshold on the data as given, regular once balanced.  dss does not balance
    behind the user's back (a small entry may be rounding noise) but its error says so; the
    system built from the balanced matrices has the constructed structure, and with an
    explicit tolerance the error has no such hint."""
    spec = {"nc": 0, "unc": [], "inf_sizes": [2, 1], "m": 1, "p": 1}
    G0, c = _build({**spec, "mix": "orthogonal", "seed": 0})
    rng = np.random.default_rng(0)
    d1, d2 = 10.0 ** rng.uniform(-5.0, 5.0, (2, G0.nstates))
    A, E = d1[:, None] * G0.A * d2, d1[:, None] * G0.E * d2
    B, C = d1[:, None] * G0.B, G0.C * d2
    with pytest.raises(ds.SingularPencilError, match="regular once its rows and columns"):
        _quietly(ds.dss, A, B, C, G0.D, E)
    (Ab, Eb, Bb, Cb), _, _ = ds.balance_pencil(A, E, B, C)
    Gb = _quietly(ds.dss, Ab, Bb, Cb, G0.D, Eb)
    assert _quietly(ds.structure, Gb).infinite_divisors == (1, 2)
    with pytest.raises(ds.SingularPencilError) as err:
        _quietly(ds.dss, A, B, C, G0.D, E, rtol=1e-12)
    assert "balanced" not in str(err.value)


# ------------------------------------------------ zeros: time unit and realization scaling


def _both_zeros(G):
    """``G.zeros()`` (AG08BD, what ``control.zeros`` calls) and the invariant zeros of
    :func:`descriptor.system_zeros` (staircase), sorted."""
    import control as ct

    z1, z2 = G.zeros(), ds.system_zeros(G).invariant_zeros
    np.testing.assert_allclose(np.sort_complex(ct.zeros(G)), np.sort_complex(z1))
    return np.sort_complex(z1), np.sort_complex(z2)


@pytest.mark.parametrize("a", [1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9])
def test_zeros_of_a_polynomial_system_in_every_time_unit(a):
    """``G(s) = s^2 + 1`` (closed form: zeros +-j) realized by ``dss`` in the time unit
    ``a`` (``(a A, a B, C, D, E)`` is ``G(s / a)``, zeros ``+-a j``), and the same transfer
    function ``(s / a)^2 + 1`` realized directly by ``dss`` (its internal scaling: ``C`` of
    size ``1 / a^2``).  The new-user reproducer (``a = 1e-9``): ``G.zeros()`` gave
    ``+-1.9e-27`` (real) for the first, ``system_zeros`` gave ``[0, 0]`` for the second."""
    import control as ct

    s = ct.tf("s")
    G = ds.dss(s**2 + 1)
    exact = np.array([-1j * a, 1j * a])
    for H in (_scaled(G, a, a, 1.0, 1.0), ds.dss((1 / a**2) * s**2 + 1)):
        for z in _both_zeros(H):
            np.testing.assert_allclose(z, exact, rtol=1e-9, atol=1e-9 * a)


@pytest.mark.parametrize("a", [1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9])
def test_zeros_of_a_biproper_system_in_every_time_unit(a):
    """``H(s) = (s^2 + 3 s + 1) / (s + 2)`` (closed form: zeros ``(-3 +- sqrt 5) / 2``) in
    the time unit ``a``: zeros ``a (-3 +- sqrt 5) / 2``; before, ``G.zeros()`` gave
    ``[-1e-9, ~0]`` at ``a = 1e-9``."""
    import control as ct

    s = ct.tf("s")
    H = ds.dss((s**2 + 3 * s + 1) / (s + 2))
    exact = np.sort_complex(a * np.array([(-3 - np.sqrt(5)) / 2, (-3 + np.sqrt(5)) / 2]))
    for z in _both_zeros(_scaled(H, a, a, 1.0, 1.0)):
        np.testing.assert_allclose(z, exact, rtol=1e-9)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("a", TIME_UNITS)
def test_zeros_do_not_depend_on_the_time_unit_nor_on_a_diagonal_scaling(seed, a):
    """A constructed 2 x 2 system with zeros placed exactly: ``E = I``, ``C = I``,
    ``D = I`` gives ``G(s) = I + (sI - A)^{-1} B`` whose zeros are the eigenvalues of
    ``A - B`` (``det G = det(sI - A + B) / det(sI - A)``); here ``A - B`` is
    ``T diag(z) T^{-1}``.  Rescaled to the time unit ``a`` and by a diagonal equivalence over
    1e+-3 (states, equations), plus an algebraic state carrying ``D``."""
    rng = np.random.default_rng(seed)
    z = np.array([-1.0, -0.25, 2.0])
    T = rng.standard_normal((3, 3)) + 3 * np.eye(3)
    A = rng.standard_normal((3, 3))
    B = A - T @ np.diag(z) @ np.linalg.inv(T)
    # the feedthrough I through an algebraic block: x4 = -u, y = C x - x4 ... written as
    # E = diag(I, 0), A = diag(A, -I), B = [B; I], C = [I, I], D = 0
    E = np.diag([1.0, 1, 1, 0, 0, 0])
    Af = np.block([[A, np.zeros((3, 3))], [np.zeros((3, 3)), -np.eye(3)]])
    Bf = np.vstack([B, np.eye(3)])
    Cf = np.hstack([np.eye(3), np.eye(3)])
    dl = 10.0 ** rng.uniform(-3, 3, 6)
    dr = 10.0 ** rng.uniform(-3, 3, 6)
    G = ds.dss(a * dl[:, None] * Af * dr, a * dl[:, None] * Bf, Cf * dr, np.zeros((3, 3)),
               dl[:, None] * E * dr)  # fmt: skip
    for zz in _quietly(_both_zeros, G):
        np.testing.assert_allclose(np.sort_complex(zz / a), np.sort_complex(z), rtol=1e-8)
