"""Tests of descriptor.analysis: controllability / observability notions, zeros, properness.

Reference values
----------------
* Constructed systems of known structure.  A system is assembled in Weierstrass form
  ``E0 = diag(I, N)``, ``A0 = diag(J, I)``, ``B0 = [B1; B2]``, ``C0 = [C1, C2]`` from
  integer blocks: a controllable part ``(Jc, B1c)`` (unreduced Hessenberg ``Jc`` with
  ``B1c = [beta e1, *]``, controllable in exact arithmetic), an uncontrollable finite part
  ``Ju`` with chosen eigenvalues, coupled to it, and nilpotent Jordan blocks ``N`` with a
  random sparse integer ``B2``.  It is hidden by random orthogonal or well-conditioned
  (cond 10) ``P, Q``: ``(P E0 Q, P A0 Q, P B0, C0 Q)`` (strict equivalence preserves every
  notion).  The expected verdicts are computed *from the definitions*, in exact rational
  arithmetic (sympy) on the canonical blocks:

  - R-controllable: the slow subsystem is controllable, ``rank [B1, J B1, ...] = n_f``
    (Yip and Sincovec 1981; Dai 1989);
  - impulse controllable: for every initial state some smooth input makes the response
    impulse-free.  With ``N x2' = x2 + B2 u`` the Laplace transform of the fast state is
    ``X2 = -sum_k s^k N^k (N x2(0-) + B2 U)``; its polynomial part vanishes for some input
    iff ``N x2(0-)`` lies in ``Im [N B2, N^2 B2, ...]``, i.e. ``Im N`` is contained in
    ``Im [N B2, N^2 B2, ...]`` (Cobb 1984; Dai 1989);
  - C-controllable: slow and fast subsystems controllable, ``rank [B2, N B2, ...] = n_inf``;
  - observability: the same on the transposed construction;
  - the uncontrollable finite modes are the chosen eigenvalues of ``Ju``;
  - properness and the poles at infinity of ``G``: from the exact Markov parameters at
    infinity ``M_k = C2 N^k B2`` (``G(s) = ... - sum_k s^k M_k``): proper iff all
    ``M_k = 0`` (``k >= 1``), the degree of the polynomial part is the largest ``k`` with
    ``M_k != 0``, and the McMillan degree at infinity (the sum of the pole orders) is the
    rank of the block Hankel matrix ``[M_{i+j+1}]``.

* Small integer systems not in canonical form: the rank tests in rational arithmetic
  (sympy) on the original data, the finite zeros of ``[sE - A, B]`` as the roots of the gcd
  of its maximal minors, ``det [[A - sE, B], [C, D]]`` for SISO invariant zeros, and the
  exact transfer function for properness.
* SLICOT AG08BD (through slycot) for the infinite zero structure and the normal rank.
* Hand-derived transfer functions (stated in each test).
"""

import json
import math
import warnings
from dataclasses import FrozenInstanceError

import control
import numpy as np
import pytest
import slycot
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import QQ
from sympy.polys.matrices import DomainMatrix

import descriptor as ds
from descriptor.exceptions import ArgumentError, SingularPencilError
from descriptor.pencil import pencil_structure
from descriptor.pencil.controllability import Decisions, controllable_part
from descriptor.pencil.infinity import polynomial_part
from descriptor.pencil.zeros import system_pencil

EPS = np.finfo(float).eps
S = sp.Symbol("s")

# --------------------------------------------------------------------------------------------
# exact helpers
# --------------------------------------------------------------------------------------------


def _sym(M):
    M = np.asarray(M, dtype=float)
    if M.size == 0:
        return sp.zeros(*M.shape)
    return sp.Matrix([[sp.nsimplify(float(x), rational=True) for x in row] for row in M])


def _rank(M):
    if isinstance(M, np.ndarray):
        if M.size == 0:
            return 0
        M = _sym(M)
    if M.rows == 0 or M.cols == 0:
        return 0
    return DomainMatrix.from_Matrix(M).convert_to(QQ).rank()


def _krylov(M, B, k):
    cols, X = [], B
    for _ in range(k):
        cols.append(X)
        X = M @ X
    return np.hstack(cols) if cols else np.zeros((M.shape[0], 0))


# --------------------------------------------------------------------------------------------
# constructed systems of known structure
# --------------------------------------------------------------------------------------------


def _nilpotent(sizes):
    n = sum(sizes)
    N = np.zeros((n, n))
    i = 0
    for h in sizes:
        for k in range(h - 1):
            N[i + k, i + k + 1] = 1.0
        i += h
    return N


def _real_block(eigs, rng, coupling):
    """Block upper triangular real matrix with the eigenvalues ``eigs`` (a complex value
    gives its conjugate pair as the block ``[[a, b], [-b, a]]``)."""
    blocks = []
    for lam in eigs:
        lam = complex(lam)
        if lam.imag == 0:
            blocks.append(np.array([[lam.real]]))
        else:
            a, b = lam.real, abs(lam.imag)
            blocks.append(np.array([[a, b], [-b, a]]))
    n = sum(b.shape[0] for b in blocks)
    T = np.zeros((n, n))
    owner = np.zeros(n, dtype=int)
    i = 0
    for k, blk in enumerate(blocks):
        d = blk.shape[0]
        T[i : i + d, i : i + d] = blk
        owner[i : i + d] = k
        i += d
    if coupling and n:
        U = np.triu(rng.integers(-2, 3, size=(n, n)).astype(float), 1)
        U[owner[:, None] == owner[None, :]] = 0.0
        T += U
    return T


def _expand(eigs):
    out = []
    for lam in eigs:
        lam = complex(lam)
        out.append(lam)
        if lam.imag != 0:
            out.append(lam.conjugate())
    return out


def _random_orthogonal(n, rng):
    if n == 0:
        return np.zeros((0, 0))
    Q, R = np.linalg.qr(rng.standard_normal((n, n)))
    return Q * np.sign(np.diag(R))


def _random_wellcond(n, rng, cond=10.0):
    if n == 0:
        return np.zeros((0, 0))
    s = np.logspace(-0.5 * np.log10(cond), 0.5 * np.log10(cond), n)
    return _random_orthogonal(n, rng) @ np.diag(s) @ _random_orthogonal(n, rng)


def _sparse_int(rng, shape, density=0.6):
    M = rng.integers(-2, 3, size=shape).astype(float)
    M[rng.random(shape) > density] = 0.0
    return M


def make_system(rng, *, nc, unc, inf_sizes, m, p, coupling=True):
    """Canonical (Weierstrass) blocks of a system with the chosen structure.

    Returns a dict with ``A0, E0, B0, C0`` and the blocks ``J, B1, N, B2, C2``.
    """
    Jc = np.triu(rng.integers(-3, 4, size=(nc, nc)).astype(float), -1)
    for i in range(nc - 1):
        Jc[i + 1, i] = rng.choice([-2.0, -1.0, 1.0, 2.0])
    B1c = rng.integers(-2, 3, size=(nc, m)).astype(float)
    if nc:
        B1c[:, 0] = 0.0
        B1c[0, 0] = rng.choice([-2.0, -1.0, 1.0, 2.0])
    Ju = _real_block(unc, rng, coupling)
    nu = Ju.shape[0]
    nf = nc + nu
    J = np.zeros((nf, nf))
    J[:nc, :nc] = Jc
    J[nc:, nc:] = Ju
    if coupling:
        J[:nc, nc:] = rng.integers(-2, 3, size=(nc, nu))
    B1 = np.zeros((nf, m))
    B1[:nc] = B1c
    N = _nilpotent(inf_sizes)
    ni = N.shape[0]
    B2 = _sparse_int(rng, (ni, m))
    C1 = rng.integers(-2, 3, size=(p, nf)).astype(float)
    C2 = _sparse_int(rng, (p, ni))
    n = nf + ni
    E0 = np.zeros((n, n))
    E0[:nf, :nf] = np.eye(nf)
    E0[nf:, nf:] = N
    A0 = np.zeros((n, n))
    A0[:nf, :nf] = J
    A0[nf:, nf:] = np.eye(ni)
    return {
        "A0": A0,
        "E0": E0,
        "B0": np.vstack([B1, B2]),
        "C0": np.hstack([C1, C2]),
        "D0": rng.integers(-1, 2, size=(p, m)).astype(float),
        "J": J,
        "B1": B1,
        "N": N,
        "B2": B2,
        "C2": C2,
        "unc": _expand(unc),
        "inf_sizes": tuple(sorted(inf_sizes)),
    }


def hide(rng, A0, E0, B0, C0, D0, mix, dt=0):
    n = A0.shape[0]
    if mix == "orthogonal":
        P, Q = _random_orthogonal(n, rng), _random_orthogonal(n, rng)
    else:
        P, Q = _random_wellcond(n, rng), _random_wellcond(n, rng)
    return ds.dss(P @ A0 @ Q, P @ B0, C0 @ Q, D0, P @ E0 @ Q, dt=dt)


def exact_control_verdicts(J, B1, N, B2):
    """The verdicts from the definitions (see the module docstring), exactly."""
    nf, ni = J.shape[0], N.shape[0]
    r = nf == 0 or _rank(_krylov(J, B1, nf)) == nf
    if ni:
        NK = _krylov(N, N @ B2, ni)
        impulse = _rank(np.hstack([NK, N])) == _rank(NK)
        fast = _rank(_krylov(N, B2, ni)) == ni
        rank_NB = _rank(np.hstack([N, B2]))
    else:
        impulse = fast = True
        rank_NB = 0
    return {"r": r, "impulse": impulse, "c": r and fast, "rank_EB": nf + rank_NB}


def assert_same_eigenvalues(computed, expected, what=""):
    """Multiset match with a tolerance for clusters: ``(1e3 n eps)^(1/k)`` for ``k``
    coinciding expected values (a Jordan block of size ``k`` moves like ``eps^(1/k)``)."""
    computed = list(np.asarray(computed, dtype=complex))
    expected = [complex(z) for z in expected]
    assert len(computed) == len(expected), f"{what}: {computed} vs {expected}"
    for lam in sorted(set(expected), key=lambda z: (z.real, z.imag)):
        k = sum(1 for z in expected if abs(z - lam) < 1e-12)
        tol = max(1e-9, (1e4 * EPS) ** (1.0 / k) * 10) * max(1.0, abs(lam))
        for _ in range(k):
            d = [abs(z - lam) for z in computed]
            j = int(np.argmin(d))
            assert d[j] <= tol, f"{what}: no computed value near {lam} ({computed})"
            computed.pop(j)


EIG_ANY = (-2.0, -1.0, -0.5, 0.0, 1.0, 2.0, complex(-1, 1), complex(0.5, 2))


@st.composite
def structures(draw, eigs=EIG_ANY, max_nc=5, max_unc=3, max_blocks=3, max_h=3):
    return {
        "nc": draw(st.integers(0, max_nc)),
        "unc": draw(st.lists(st.sampled_from(eigs), max_size=max_unc)),
        "inf_sizes": draw(st.lists(st.integers(1, max_h), max_size=max_blocks)),
        "m": draw(st.integers(1, 2)),
        "p": draw(st.integers(1, 2)),
        "mix": draw(st.sampled_from(["orthogonal", "general"])),
        "seed": draw(st.integers(0, 2**32 - 1)),
    }


def _build(spec, dual=False, dt=0):
    rng = np.random.default_rng(spec["seed"])
    c = make_system(
        rng,
        nc=spec["nc"],
        unc=spec["unc"],
        inf_sizes=spec["inf_sizes"],
        m=spec["m"],
        p=spec["p"],
    )
    A0, E0, B0, C0, D0 = c["A0"], c["E0"], c["B0"], c["C0"], c["D0"]
    if A0.shape[0] == 0:
        return None, c
    if dual:  # the dual construction: (A0', E0', C0', B0') has the observability structure
        A0, E0, B0, C0, D0 = A0.T, E0.T, C0.T, B0.T, D0.T
    return hide(rng, A0, E0, B0, C0, D0, spec["mix"], dt=dt), c


# --------------------------------------------------------------------------------------------
# controllability and observability against the definitions
# --------------------------------------------------------------------------------------------


def _check_controllability(sys, c):
    want = exact_control_verdicts(c["J"], c["B1"], c["N"], c["B2"])
    # the generator itself: its uncontrollable part is exactly Ju
    assert want["r"] == (len(c["unc"]) == 0)
    assert ds.is_r_controllable(sys) is want["r"]
    assert ds.is_impulse_controllable(sys) is want["impulse"]
    assert ds.is_c_controllable(sys) is want["c"]
    rep = ds.controllability_report(sys)
    assert (rep.r_controllable, rep.impulse_controllable, rep.c_controllable) == (
        want["r"],
        want["impulse"],
        want["c"],
    )
    assert rep.rank_EB == want["rank_EB"]
    assert rep.controllable_at_infinity is (want["rank_EB"] == sys.nstates)
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues, c["unc"], "uncontrollable modes")
    # an independent structural check: impulse controllable iff every Jordan block at
    # infinity of [sE - A, B] has order 1 (the 2-block Toeplitz rank of [E - mu A, -mu B])
    n, m = sys.B.shape
    pc = pencil_structure(np.hstack([sys.A, sys.B]), np.hstack([sys.E, np.zeros((n, m))]))
    assert (max(pc.infinite_divisors, default=1) <= 1) is want["impulse"]


@given(structures())
def test_controllability_matches_definitions(spec):
    sys, c = _build(spec)
    if sys is None:
        return
    _check_controllability(sys, c)


def _check_observability(sys, c):
    want = exact_control_verdicts(c["J"], c["B1"], c["N"], c["B2"])
    assert ds.is_r_observable(sys) is want["r"]
    assert ds.is_impulse_observable(sys) is want["impulse"]
    assert ds.is_c_observable(sys) is want["c"]
    rep = ds.observability_report(sys)
    assert (rep.r_observable, rep.impulse_observable, rep.c_observable) == (
        want["r"],
        want["impulse"],
        want["c"],
    )
    assert rep.rank_EC == want["rank_EB"]
    assert_same_eigenvalues(rep.unobservable_eigenvalues, c["unc"], "unobservable modes")


@given(structures())
def test_observability_matches_definitions(spec):
    sys, c = _build(spec, dual=True)
    if sys is None:
        return
    _check_observability(sys, c)


@pytest.mark.heavy
@settings(max_examples=400)
@given(structures(max_nc=5, max_unc=5, max_blocks=5, max_h=4))
def test_controllability_and_observability_large(spec):
    """More and larger blocks (n up to 35).  The controllable chain stays at most 5 long:
    staircase noise grows along the chain, and for chains of 6 to 10 single-input states
    with defective uncontrollable modes the default threshold misjudged 0.4 % to 2 % of
    random cases (a threshold 10x larger fixed all but a few; see is_r_controllable)."""
    sys, c = _build(spec)
    if sys is None:
        return
    _check_controllability(sys, c)
    _check_observability(_build(spec, dual=True)[0], c)


@given(structures())
def test_duality(spec):
    """Cobb (1984): (A, E, B, C) is R-/impulse/C-controllable iff (A', E', C', B') is
    R-/impulse/C-observable."""
    sys, _ = _build(spec)
    if sys is None:
        return
    dual = ds.dss(sys.A.T, sys.C.T, sys.B.T, sys.D.T, sys.E.T)
    for ctrb, obsv in (
        (ds.is_r_controllable, ds.is_r_observable),
        (ds.is_impulse_controllable, ds.is_impulse_observable),
        (ds.is_c_controllable, ds.is_c_observable),
        (ds.is_stabilizable, ds.is_detectable),
    ):
        assert ctrb(sys) is obsv(dual)


@given(structures(), st.floats(-8, 8))
def test_controllability_does_not_depend_on_C_or_D(spec, e):
    """The tolerance of a controllability decision comes from A, E, B only: scaling C and
    D by 10^e changes no verdict and no uncontrollable mode."""
    sys, _ = _build(spec)
    if sys is None:
        return
    k = 10.0**e
    other = ds.dss(sys.A, sys.B, k * sys.C, k * sys.D, sys.E)
    r1, r2 = ds.controllability_report(sys), ds.controllability_report(other)
    assert r1.to_dict() == r2.to_dict()


# --------------------------------------------------------------------------------------------
# stabilizability and detectability
# --------------------------------------------------------------------------------------------

#: Continuous time: stable, and unstable including the boundary (0, +-j) exactly.
CT_STABLE = (-2.0, -0.5, complex(-1, 2))
CT_UNSTABLE = (0.0, 1.0, complex(0, 1), complex(0.5, -2))
#: Discrete time: |z| < 1, and |z| >= 1 with the boundary (1, -1, 0.6 +- 0.8j) exactly.
DT_STABLE = (0.0, 0.5, -0.5, complex(0.3, 0.4))
DT_UNSTABLE = (1.0, -1.0, complex(0.6, 0.8), 2.0)


@pytest.mark.parametrize("discrete", [False, True])
@given(data=st.data())
def test_stabilizability_and_detectability(discrete, data):
    stable, unstable = (DT_STABLE, DT_UNSTABLE) if discrete else (CT_STABLE, CT_UNSTABLE)
    spec = data.draw(structures(eigs=stable + unstable))
    dt = 0.1 if discrete else 0
    sys, c = _build(spec, dt=dt)
    if sys is None:
        return
    want = exact_control_verdicts(c["J"], c["B1"], c["N"], c["B2"])

    def is_stable(z):
        return abs(z) < 1 if discrete else z.real < 0

    expected = want["impulse"] and all(is_stable(z) for z in c["unc"])
    assert ds.is_stabilizable(sys) is expected
    rep = ds.controllability_report(sys)
    assert rep.stabilizable is expected
    unstable = [z for z in c["unc"] if not is_stable(z)]
    boundary = [z for z in unstable if abs(abs(z) - 1 if discrete else z.real) < 1e-12]
    if len(set(boundary)) == len(boundary):
        assert_same_eigenvalues(
            rep.unstable_uncontrollable_eigenvalues, unstable, "unstable uncontrollable modes"
        )
    else:
        # a defective mode on the boundary moves like sqrt(eps) (beyond the offset): some
        # members of its cluster may be computed on the stable side, never all of them
        assert 0 < rep.unstable_uncontrollable_eigenvalues.size <= len(unstable)
    dual, _ = _build(spec, dual=True, dt=dt)
    assert ds.is_detectable(dual) is expected
    assert ds.observability_report(dual).detectable is expected


def test_stability_offset():
    """An uncontrollable mode at -1e-6 is stable with the default offset sqrt(eps) and
    unstable with offset 1e-5 (DescriptorSystems.jl's boundary convention)."""
    A = np.diag([1.0, -1e-6])
    B = np.array([[1.0], [0.0]])
    sys = ds.dss(A, B, np.ones((1, 2)), 0, np.eye(2))
    assert ds.is_stabilizable(sys)
    assert not ds.is_stabilizable(sys, offset=1e-5)
    with pytest.raises(ArgumentError, match="offset"):
        ds.is_stabilizable(sys, offset=-1.0)


# --------------------------------------------------------------------------------------------
# properness and the infinite poles of G
# --------------------------------------------------------------------------------------------


def _exact_infinity(N, B2, C2):
    """Markov parameters at infinity M_k = C2 N^k B2 (k >= 1) and what they determine.

    The polynomial part ``sum_k M_k s^k`` is ``W(mu) = sum_k M_k mu^{-k}`` in ``mu = 1/s``;
    for a minimal realization ``(F, G, H)`` of ``W``, ``M_k = H F^{k-1} G`` and the poles at
    infinity of ``G`` are the Jordan blocks of the nilpotent ``F``: ``rank F^k`` is the rank
    ``r_k`` of the block Hankel matrix of ``M_{k+1}, ..., M_d``, and ``r_{k-1} - r_k`` blocks
    have order ``>= k`` (Kalman's realization theory; Verghese, Van Dooren and Kailath 1979).
    """
    ni = N.shape[0]
    Ns, Bs, Cs = _sym(N), _sym(B2), _sym(C2)
    M = []
    X = Ns * Bs
    for _ in range(1, max(ni, 1)):
        M.append(Cs * X)
        X = Ns * X
    nonzero = [k + 1 for k, Mk in enumerate(M) if any(v != 0 for v in Mk)]
    degree = max(nonzero, default=0)
    d = degree
    if d == 0:
        return {"proper": True, "degree": 0, "mcmillan": 0, "orders": ()}
    p, m = C2.shape[0], B2.shape[1]

    def hankel_rank(k):  # rank of the block Hankel matrix of M_{k+1}, ..., M_d
        L = d - k
        if L <= 0:
            return 0
        H = sp.zeros(L * p, L * m)
        for i in range(L):
            for j in range(L - i):
                H[i * p : (i + 1) * p, j * m : (j + 1) * m] = M[k + i + j]
        return _rank(H)

    r = [hankel_rank(k) for k in range(d + 1)] + [0]
    at_least = [r[k - 1] - r[k] for k in range(1, d + 2)]  # orders >= 1, ..., >= d + 1
    orders = []
    for k in range(1, d + 1):
        orders += [k] * (at_least[k - 1] - at_least[k])
    return {"proper": False, "degree": degree, "mcmillan": r[0], "orders": tuple(orders)}


@given(structures(max_h=4))
def test_properness_and_poles_at_infinity(spec):
    sys, c = _build(spec)
    if sys is None:
        return
    want = _exact_infinity(c["N"], c["B2"], c["C2"])
    ips = ds.infinite_pole_structure(sys)
    assert ips.infinite_divisors == c["inf_sizes"]
    assert ips.pole_orders == tuple(h - 1 for h in c["inf_sizes"] if h >= 2)
    assert ds.is_proper(sys) is want["proper"] is ips.proper
    assert ips.polynomial_degree == want["degree"]
    assert sum(ips.transfer_pole_orders) == want["mcmillan"]
    assert ips.transfer_pole_orders == want["orders"]
    assert ds.is_impulse_free(sys) is (max(c["inf_sizes"], default=0) <= 1)
    assert ds.index(sys) == max(c["inf_sizes"], default=0)


def _G(A, E, B, C, s):
    return C @ np.linalg.solve(s * E - A, B)


@given(structures(max_h=4))
def test_reduction_at_infinity_keeps_G(spec):
    """The private reductions behind is_proper and the poles at infinity of G: on the
    decoupled infinite subsystem of the split, the controllability staircase and the same
    on the dual keep a part that is controllable and observable at infinity with the same
    transfer matrix (residual check), whose Markov parameters at infinity are those of G."""
    sys, _ = _build(spec)
    if sys is None:
        return
    A, B, C, D, E = (np.asarray(M) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))
    part = polynomial_part(A, B, C, E, atol=None, rtol=None, what="test")
    if part.inf is None:  # index <= 1: nothing at infinity to reduce
        assert ds.index(sys) <= 1
        return
    inf, tol = part.inf, part.tol
    Ei, Ai, Bi, Ci = inf.split.Ei, inf.split.Ai, inf.Bi, inf.Ci
    dec = Decisions(tol)
    Ec, Ac, Bc, Cc = controllable_part(Ei, Ai, Bi, Ci, dec)
    Eo, Ao, Co, Bo = controllable_part(Ec.T, Ac.T, Cc.T, Bc.T, dec, inf.c_tol)
    Er, Ar, Br, Cr = Eo.T, Ao.T, Bo.T, Co.T
    nr = Ar.shape[0]
    assert np.linalg.matrix_rank(np.hstack([Er, Br]), tol) == nr
    assert np.linalg.matrix_rank(np.vstack([Er, Cr]), inf.c_tol) == nr
    # Each rank decision sets to zero blocks of norm <= its threshold, so the kept part is an
    # exact reduction of data perturbed by at most n_i * thr (see _controllable_part); to
    # first order dG = dC M^-1 B + C M^-1 dB - C M^-1 dM M^-1 B with M = sEi - Ai.
    thr = Ai.shape[0] * max(tol, inf.c_tol)
    nb, nc = np.linalg.norm(Bi, 2), np.linalg.norm(Ci, 2)
    for s in (0.3 + 1.1j, -0.7 + 0.2j, 2.1j):
        g = _G(Ai, Ei, Bi, Ci, s)
        gr = _G(Ar, Er, Br, Cr, s) if nr else np.zeros_like(g)
        kappa = np.linalg.cond(s * Ei - Ai)
        minv = np.linalg.norm(np.linalg.inv(s * Ei - Ai), 2)
        decisions = thr * minv * (nb + nc + nc * nb * minv)
        rounding = 1e3 * EPS * kappa * max(1.0, np.abs(g).max())
        assert np.abs(g - gr).max() <= rounding + decisions


def test_proper_but_not_impulse_free():
    """E = N_2, A = I, B = e1, C = [1, 1]: x2 = 0, x1 = -u, so G(s) = -1 is proper though
    the system has an impulsive mode (index 2); it is neither impulse controllable."""
    sys = ds.dss(np.eye(2), [[1.0], [0.0]], [[1.0, 1.0]], 0, np.eye(2, k=1))
    assert not ds.is_impulse_free(sys)
    assert ds.is_proper(sys)
    assert not ds.is_impulse_controllable(sys)
    ips = ds.infinite_pole_structure(sys)
    assert ips.pole_orders == (1,) and ips.transfer_pole_orders == ()


def test_polynomial_degree_of_a_chain():
    """A chain of length 3 (E = N_3, A = I, B = e3, C = e1'): x3 = -u, x2 = x3' = -u',
    x1 = x2' = -u'', so G(s) = -s^2: one pole at infinity of order 2."""
    E = np.eye(3, k=1)
    sys = ds.dss(np.eye(3), [[0.0], [0.0], [1.0]], [[1.0, 0.0, 0.0]], 0, E)
    ips = ds.infinite_pole_structure(sys)
    assert ips.transfer_pole_orders == (2,) and ips.polynomial_degree == 2
    assert not ds.is_proper(sys)


@pytest.mark.parametrize("d", [0.0, 1e8, 1e16])
@pytest.mark.parametrize(("kb", "kc"), [(0, 0), (-12, 12), (9, -9)])
def test_properness_depends_neither_on_D_nor_on_units(d, kb, kc):
    """The chain G(s) = s (E = N_2, A = I, B = -e2, C = e1', exact), with B, C scaled by
    10^kb and 10^kc and a feedthrough d: G = 10^(kb+kc) s + d is improper whatever the
    scaling.  D does not enter the polynomial part and B, C are scaled by powers of two
    before any rank decision, so is_proper, infinite_pole_structure and to_ss agree
    (a threshold that grew with ||D|| judged G(s) = s + 1e16 proper)."""
    rng = np.random.default_rng(11)
    U, V = _random_orthogonal(2, rng), _random_orthogonal(2, rng)
    B, C = np.array([[0.0], [-(10.0**kb)]]), np.array([[10.0**kc, 0.0]])
    sys = ds.dss(U @ V, U @ B, C @ V, d, U @ np.eye(2, k=1) @ V)
    assert not ds.is_proper(sys)
    ips = ds.infinite_pole_structure(sys)
    assert ips.transfer_pole_orders == (1,) and not ips.proper
    with pytest.raises(ds.ImpulsiveSystemError, match="degree 1 "):
        sys.to_ss()


# --------------------------------------------------------------------------------------------
# small exact cases (rank tests in rational arithmetic on the original data)
# --------------------------------------------------------------------------------------------


def _random_integer_system(rng, n, m, p, rank_e):
    for _ in range(50):
        L = rng.integers(-2, 3, size=(n, rank_e))
        R = rng.integers(-2, 3, size=(rank_e, n))
        E = (L @ R).astype(float)
        A = rng.integers(-3, 4, size=(n, n)).astype(float)
        B = _sparse_int(rng, (n, m), 0.5)
        C = _sparse_int(rng, (p, n), 0.5)
        D = rng.integers(-1, 2, size=(p, m)).astype(float)
        det = (S * _sym(E) - _sym(A)).det()
        if sp.expand(det) != 0:
            return A, B, C, D, E
    raise RuntimeError("no regular pencil drawn")  # pragma: no cover


def _gcd_of_maximal_minors(P):
    """gcd of the maximal minors of a full-row-rank polynomial matrix (exact)."""
    from itertools import combinations

    n, k = P.shape
    g = sp.Integer(0)
    for cols in combinations(range(k), n):
        g = sp.gcd(g, sp.expand(P[:, list(cols)].det()))
    return sp.Poly(g, S)


def _exact_roots(poly):
    out = []
    for f, mult in poly.sqf_list()[1]:
        for r in f.nroots(n=30):
            out += [complex(r)] * mult
    return out


@pytest.mark.parametrize("seed", range(12))
def test_small_integer_systems_exact(seed):
    rng = np.random.default_rng(1000 + seed)
    n = int(rng.integers(2, 5))
    m = int(rng.integers(1, 3))
    p = int(rng.integers(1, 3))
    A, B, C, D, E = _random_integer_system(rng, n, m, p, int(rng.integers(0, n + 1)))
    sys = ds.dss(A, B, C, D, E)
    As, Es, Bs, Cs = _sym(A), _sym(E), _sym(B), _sym(C)
    rE = _rank(Es)
    # definition-level rank tests, exactly (Dai 1989; Ishihara and Terra 2001)
    big = sp.zeros(2 * n, 2 * n + m)
    big[:n, :n] = Es
    big[n:, :n] = As
    big[n:, n : 2 * n] = Es
    big[n:, 2 * n :] = Bs
    assert ds.is_impulse_controllable(sys) is (_rank(big) == n + rE)
    bigo = sp.zeros(2 * n + p, 2 * n)
    bigo[:n, :n] = Es
    bigo[:n, n:] = As
    bigo[n : 2 * n, n:] = Es
    bigo[2 * n :, n:] = Cs
    assert ds.is_impulse_observable(sys) is (_rank(bigo) == n + rE)
    # uncontrollable / unobservable modes: roots of the gcd of the maximal minors
    unc = _exact_roots(_gcd_of_maximal_minors((S * Es - As).row_join(Bs)))
    uno = _exact_roots(_gcd_of_maximal_minors((S * Es.T - As.T).row_join(Cs.T)))
    rep_c, rep_o = ds.controllability_report(sys), ds.observability_report(sys)
    assert_same_eigenvalues(rep_c.uncontrollable_eigenvalues, unc, f"seed {seed} ctrb")
    assert_same_eigenvalues(rep_o.unobservable_eigenvalues, uno, f"seed {seed} obsv")
    assert rep_c.rank_EB == _rank(Es.row_join(Bs))
    assert rep_o.rank_EC == _rank(Es.col_join(Cs))
    assert ds.is_c_controllable(sys) is (not unc and _rank(Es.row_join(Bs)) == n)
    # properness from the exact transfer matrix
    G = (Cs * (S * Es - As).inv() * Bs).applyfunc(sp.cancel)
    proper = all(sp.degree(sp.numer(g), S) <= sp.degree(sp.denom(g), S) for g in G if g != 0)
    assert ds.is_proper(sys) is proper


# --------------------------------------------------------------------------------------------
# zeros
# --------------------------------------------------------------------------------------------


def test_siso_zeros_exact():
    """G(s) = (s - 1)(s + 2) / (s + 3) = s - 2 + 4 / (s + 3), realized with a nilpotent
    chain for the polynomial part: invariant zeros 1 and -2 (exact), no decoupling zero,
    improper of degree 1, and no infinite zero (the relative degree is -1)."""
    # x1' = -3 x1 + u; chain x3' = x2 + u... : E = diag(1, N_2), A = I except -3
    E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    A = np.diag([-3.0, 1.0, 1.0])
    B = np.array([[1.0], [0.0], [-1.0]])
    C = np.array([[4.0, 1.0, 0.0]])
    D = np.array([[-2.0]])
    sys = ds.dss(A, B, C, D, E)
    # the exact transfer function of these data
    G = sp.cancel((_sym(C) * (S * _sym(E) - _sym(A)).inv() * _sym(B))[0] + D[0, 0])
    assert sp.simplify(G - (S - 1) * (S + 2) / (S + 3)) == 0
    z = ds.system_zeros(sys)
    assert_same_eigenvalues(z.invariant_zeros, [1.0, -2.0], "invariant zeros")
    assert z.input_decoupling_zeros.size == 0 and z.output_decoupling_zeros.size == 0
    assert z.infinite_zero_orders == ()
    assert z.normal_rank == 1
    assert_same_eigenvalues(sys.zeros(), [1.0, -2.0], "sys.zeros")
    assert not ds.is_proper(sys)
    assert ds.infinite_pole_structure(sys).polynomial_degree == 1


@pytest.mark.parametrize(
    ("num", "den", "orders"),
    [
        ([1.0], [1.0, 0.0, 0.0], (2,)),  # 1/s^2: relative degree 2
        ([1.0, 2.0], [1.0, 2.0, 1.0], (1,)),  # (s+2)/(s+1)^2: relative degree 1
        ([1.0, 0.0, 4.0], [1.0, 1.0, 3.0], ()),  # biproper
        ([1.0], [1.0, 3.0, 3.0, 1.0], (3,)),
    ],
)
def test_infinite_zeros_of_minimal_siso(num, den, orders):
    """For a minimal SISO state-space realization the infinite zero has the order of the
    relative degree (Kailath, *Linear Systems*, 1980, Sec. 6.5)."""
    sys = ds.dss(control.ss(control.tf(num, den)))
    assert ds.system_zeros(sys).infinite_zero_orders == orders


def test_non_square_system():
    """G(s) = [(s + 2) / ((s + 1)(s + 3)); (s + 2) / (s + 1)], realized (by hand, partial
    fractions) with A = diag(-1, -3), B = [1; 1], C = [[1/2, 1/2], [1, 0]], D = [0; 1].
    Both entries vanish at s = -2, so the invariant zero is -2; rank G = 1; the left null
    space is spanned by w(s) = [s + 3, -1] (w' G = 0, degree 1 and minimal), so the
    system pencil has the left Kronecker index 1 and no right index.  The transposed
    (wide) system has the dual structure."""
    A = np.diag([-1.0, -3.0])
    B = np.array([[1.0], [1.0]])
    C = np.array([[0.5, 0.5], [1.0, 0.0]])
    D = np.array([[0.0], [1.0]])
    tall = ds.dss(A, B, C, D, np.eye(2))
    z = ds.system_zeros(tall)
    assert_same_eigenvalues(z.invariant_zeros, [-2.0], "tall")
    assert (z.normal_rank, z.right_indices, z.left_indices) == (1, (), (1,))
    wide = ds.dss(A.T, C.T, B.T, D.T, np.eye(2))
    zw = ds.system_zeros(wide)
    assert_same_eigenvalues(zw.invariant_zeros, [-2.0], "wide")
    assert (zw.normal_rank, zw.right_indices, zw.left_indices) == (1, (1,), ())


def _ag08bd(sys):
    n, m, p = sys.nstates, sys.ninputs, sys.noutputs
    A, B, C, D, E = (
        np.array(M, dtype=float, order="F") for M in (sys.A, sys.B, sys.C, sys.D, sys.E)
    )
    Af, Ef, nrank, niz, infz, kronr, infe, kronl = slycot.ag08bd(
        n, n, m, p, A, E, B, C, D, equil="N", tol=0.0
    )
    return {
        "nrank": int(nrank),
        "niz": int(niz),
        "infz": [int(k) for k in infz],
        "kronr": sorted(int(k) for k in kronr),
        "kronl": sorted(int(k) for k in kronl),
        "infe": sorted(int(k) for k in infe),
    }


def _exact_system_pencil_structure(c):
    """Exact Kronecker structure (sympy, tests/verification/_exact.py) of the system pencil
    of the unhidden construction: the hiding is a strict equivalence of the system pencil,
    so it is the structure of the hidden system too."""
    import os
    import sys as _sys

    _sys.path.insert(
        0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "verification")
    )
    from _exact import exact_structure

    As, Es = system_pencil(c["A0"], c["B0"], c["C0"], c["D0"], c["E0"])
    return exact_structure(_sym(As), _sym(Es))


@given(structures(max_h=4))
def test_zeros_agree_with_slicot_ag08bd(spec):
    """Invariant zeros against sys.zeros() (AG08BD); the infinite zero orders against
    AG08BD's infz/niz (infz[i-1] infinite zeros of order i), the normal rank of G against
    AG08BD's nrank - n, and the Kronecker indices against kronr/kronl.

    Repeated uncontrollable eigenvalues are excluded: a defective cluster makes the rank
    decisions of both algorithms delicate, and AG08BD misjudges such a case (see
    test_defective_cluster_exact_structure, where the exact structure decides).  Where
    AG08BD and this package disagree on the structure, the exact structure of the
    construction decides (AG08BD misjudged a singular system pencil, normal rank 8 of 9 with
    a right and a left Kronecker block, as regular with an infinite zero of order 4:
    nc=2, unc=(-2, -1, -1+1j), inf_sizes=(1,), m=p=2, seed 177)."""
    if len(set(spec["unc"])) < len(spec["unc"]):
        return
    sys, c = _build(spec)
    if sys is None:
        return
    z = ds.system_zeros(sys)
    ref = _ag08bd(sys)
    counts = [0] * max(len(ref["infz"]), max(z.infinite_zero_orders, default=0))
    for k in z.infinite_zero_orders:
        counts[k - 1] += 1
    ours = {
        "infz": counts,
        "niz": z.n_infinite_zeros,
        "nrank": z.normal_rank + sys.nstates,
        "kronr": sorted(z.right_indices),
        "kronl": sorted(z.left_indices),
        "infe": sorted(z.system_pencil.infinite_divisors),
    }
    ref["infz"] = ref["infz"] + [0] * (len(counts) - len(ref["infz"]))
    if any(ours[k] != ref[k] for k in ours):
        ex = _exact_system_pencil_structure(c)
        assert ours["nrank"] == ex.normal_rank
        assert ours["kronr"] == sorted(ex.right_indices)
        assert ours["kronl"] == sorted(ex.left_indices)
        assert ours["infe"] == sorted(ex.infinite_divisors)
        assert z.invariant_zeros.size == ex.n_finite
        return
    zz = sys.zeros()
    assert zz.size == z.invariant_zeros.size
    if zz.size:
        # both are backward stable: compare by the residual smallest singular value of the
        # system pencil at our zeros, relative to its norm
        As, Es = system_pencil(sys.A, sys.B, sys.C, sys.D, sys.E)
        scale = np.linalg.norm(As, 2) + np.linalg.norm(Es, 2)
        for w in z.invariant_zeros:
            sv = np.linalg.svd(As - w * Es, compute_uv=False)
            assert sv[z.system_pencil.normal_rank - 1] <= 1e-6 * scale * max(1.0, abs(w))


def test_defective_cluster_exact_structure():
    """A tall system (m = 1, p = 2) with the triple defective uncontrollable mode -2.
    Exact structure of the system pencil (sympy, rational arithmetic: ranks of the
    Toeplitz matrices and the gcd of minors, tests/verification/_exact.py): normal rank 5,
    left Kronecker index 3, one Jordan block of order 1 at infinity and the single finite
    zero 4; the modes -2 are input-decoupling zeros but not invariant zeros (the extra
    output row restores the rank of the tall system matrix).  SLICOT AG08BD (tol = 0)
    reports a left index 4 and no finite zero for these data."""
    A = np.array([[0.0, -1, 2, -1], [0, -2, -2, -2], [0, 0, -2, -1], [0, 0, 0, -2]])
    B = np.array([[2.0], [0], [0], [0]])
    C = np.array([[0.0, 1, 0, -2], [-2, 2, 1, 2]])
    D = np.array([[0.0], [1.0]])
    rng = np.random.default_rng(11)
    sys = hide(rng, A, np.eye(4), B, C, D, "orthogonal")
    z = ds.system_zeros(sys)
    assert (z.normal_rank, z.left_indices, z.right_indices) == (1, (3,), ())
    assert z.system_pencil.infinite_divisors == (1,)
    assert_same_eigenvalues(z.invariant_zeros, [4.0], "invariant zeros")
    assert_same_eigenvalues(z.input_decoupling_zeros, [-2.0] * 3, "input decoupling")


def test_decoupling_zeros_equal_report_modes():
    rng = np.random.default_rng(7)
    c = make_system(rng, nc=3, unc=[-1.0, complex(0.5, 2)], inf_sizes=[2, 1], m=1, p=1)
    sys = hide(rng, c["A0"], c["E0"], c["B0"], c["C0"], c["D0"], "orthogonal")
    z = ds.system_zeros(sys)
    rep = ds.controllability_report(sys)
    assert np.array_equal(z.input_decoupling_zeros, rep.uncontrollable_eigenvalues)
    assert np.array_equal(
        z.output_decoupling_zeros, ds.observability_report(sys).unobservable_eigenvalues
    )
    assert_same_eigenvalues(z.input_decoupling_zeros, c["unc"], "input decoupling")


# --------------------------------------------------------------------------------------------
# published cases (tests/verification/data): properness, zeros, decoupling zeros
# --------------------------------------------------------------------------------------------


def _verification_systems():
    from fractions import Fraction
    from pathlib import Path

    data_dir = Path(__file__).resolve().parents[1] / "verification" / "data"

    def num(x):
        return float(Fraction(x)) if isinstance(x, str) else float(x)

    def mat(rows, shape=None):
        if rows is None or len(rows) == 0:
            return np.zeros(shape or (0, 0))
        return np.array([[num(x) for x in r] for r in rows], dtype=float).reshape(len(rows), -1)

    out = []
    for path in sorted(data_dir.glob("*.json")):
        doc = json.loads(path.read_text())
        models = doc["models"]
        for case in doc["cases"]:
            if case.get("kind") != "system" or case.get("model_file"):
                continue
            model = models.get(case["model"])
            if model is None or not all(k in model for k in "AE"):
                continue
            A, E = mat(model["A"]), mat(model["E"])
            n = A.shape[0]
            B = mat(model.get("B"), (n, 0))
            C = mat(model.get("C"), (0, n))
            D = mat(model.get("D"), (C.shape[0], B.shape[1]))
            expected = {**case.get("exact", {}), **case.get("documented", {})}
            if expected.get("regular") is False:
                continue
            out.append(pytest.param(A, B, C, D, E, expected, id=case["id"]))
    return out


@pytest.mark.parametrize(("A", "B", "C", "D", "E", "expected"), _verification_systems())
def test_published_cases(A, B, C, D, E, expected):
    """SLICOT, MatrixPencils.jl, DescriptorSystems.jl and textbook systems: properness,
    normal rank of G, numbers of invariant and decoupling zeros, verdicts."""
    sys = ds.dss(A, B, C, D, E)
    rep = ds.structure_report(sys)
    if "proper" in expected:
        assert rep.proper is expected["proper"]
        assert ds.is_proper(sys) is expected["proper"]
    if "tf_normal_rank" in expected:
        assert rep.zeros.normal_rank == expected["tf_normal_rank"]
    for key, got in (
        ("zeros", rep.zeros.invariant_zeros),
        ("input_decoupling_zeros", rep.zeros.input_decoupling_zeros),
        ("output_decoupling_zeros", rep.zeros.output_decoupling_zeros),
    ):
        if key in expected:
            want = [complex(*w) for w in expected[key]]
            assert got.size == len(want), key
    verdicts = expected.get("controllability", {})
    names = {
        "r_controllable": rep.controllability.r_controllable,
        "impulse_controllable": rep.controllability.impulse_controllable,
        "c_controllable": rep.controllability.c_controllable,
        "r_observable": rep.observability.r_observable,
        "impulse_observable": rep.observability.impulse_observable,
        "c_observable": rep.observability.c_observable,
    }
    for key, want in verdicts.items():
        assert names[key] is want, key


# --------------------------------------------------------------------------------------------
# one implementation for the analysis and the pole placement
# --------------------------------------------------------------------------------------------


def _design_cases():
    import os
    import sys as _sys

    _sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import test_design_cases

    return test_design_cases


# Two systems of tests/descriptor/test_design_cases.py (seed, nc, m, r, rho) drawn by the
# heavy profile of the placement tests: a genuine small singular value (~3e-5) early in the
# staircase of [sE - A, B] amplifies the rounding noise of the later steps above the default
# threshold, so the staircase alone misses the two uncontrollable modes -1.5 and -0.7 (at
# 10 and 100 times the default rtol it finds them); the direct rank test at the remaining
# eigenvalues finds them.  Reference: the construction (the modes are exactly -1.5, -0.7).
NOISY_STAIRCASE = [(4456, 41, 10, 10, 10), (1390, 29, 6, 24, 6)]


@pytest.mark.parametrize("args", NOISY_STAIRCASE)
def test_noisy_staircase_regression_systems(args):
    case = _design_cases().make_case(*args, uncontrollable=(-1.5, -0.7))
    sys = case.sys()
    rep = ds.controllability_report(sys)
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues, [-1.5, -0.7], "noisy staircase")
    assert not rep.r_controllable and not ds.is_r_controllable(sys)
    assert rep.impulse_controllable and rep.stabilizable and ds.is_stabilizable(sys)
    assert rep.rank_E == case.rank_E and rep.rank_EB == case.rank_EB
    # the placement reads the same modes: it refuses a request that omits them
    poles = -1.0 - np.arange(case.rank_E, dtype=float) / case.rank_E
    with pytest.raises(ds.InfeasiblePlacementError) as info:
        ds.place(sys, poles)
    assert info.value.reason == "not_r_controllable"
    assert_same_eigenvalues(info.value.uncontrollable, rep.uncontrollable_eigenvalues, "place")


@settings(max_examples=25, deadline=None)
@given(
    st.integers(1, 12),
    st.integers(0, 12),
    st.integers(1, 3),
    st.sampled_from(((), (-0.5,), (-1.5, -0.7), (-1 + 1j, -1 - 1j))),
    st.sampled_from((0, 0, 2)),
    st.integers(0, 2**31 - 1),
)
def test_report_and_placement_agree(nc, r, rho, unc, chain, seed):
    """The verdicts the placement acts on are the report's: the same uncontrollable modes
    (kept by every feedback), rank E, rank [E, B] and impulse controllability.  Reference:
    the hidden structure of test_design_cases.make_case."""
    cases = _design_cases()
    case = cases.make_case(seed, nc, rho + 1, min(r, nc), rho, chain=chain, uncontrollable=unc)
    sys = case.sys()
    rep = ds.controllability_report(sys)
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues, case.uncontrollable, "report")
    if not chain:  # with a chain, the couplings of the construction may add to rank E
        assert (rep.rank_E, rep.rank_EB) == (case.rank_E, case.rank_EB)
    assert rep.impulse_controllable is case.impulse_controllable
    nu = case.uncontrollable.size
    if not rep.impulse_controllable:
        with pytest.raises(ds.InfeasiblePlacementError) as info:
            ds.place(sys, cases.random_poles(seed, rep.rank_E - nu))
        assert info.value.reason == "not_impulse_controllable"
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ds.IllConditionedWarning)
        d = ds.place(sys, cases.random_poles(seed, rep.rank_E - nu))
    assert d.n_finite == rep.rank_E
    assert_same_eigenvalues(d.uncontrollable_poles, rep.uncontrollable_eigenvalues, "place")


# --------------------------------------------------------------------------------------------
# errors, inputs, results
# --------------------------------------------------------------------------------------------

PREDICATES = (
    ds.is_r_controllable,
    ds.is_impulse_controllable,
    ds.is_c_controllable,
    ds.is_stabilizable,
    ds.is_r_observable,
    ds.is_impulse_observable,
    ds.is_c_observable,
    ds.is_detectable,
    ds.controllability_report,
    ds.observability_report,
    ds.system_zeros,
    ds.is_proper,
    ds.is_impulse_free,
    ds.infinite_pole_structure,
    ds.index,
    ds.structure_report,
)


@pytest.mark.parametrize("func", PREDICATES, ids=lambda f: f.__name__)
def test_singular_pencil_error_names_the_normal_rank(func):
    """diag(s - 1, -1e-9) is regular at the default threshold and singular (normal rank 1)
    at atol = 1e-6."""
    A = np.diag([1.0, 1e-9])
    E = np.diag([1.0, 0.0])
    sys = ds.dss(A, np.ones((2, 1)), np.ones((1, 2)), 0, E)
    func(sys)  # regular at the default tolerance
    with pytest.raises(SingularPencilError, match="normal rank 1") as info:
        func(sys, atol=1e-6)
    assert info.value.normal_rank == 1 and info.value.size == 2


@pytest.mark.parametrize("func", PREDICATES, ids=lambda f: f.__name__)
def test_bad_arguments(func):
    with pytest.raises(ArgumentError, match="DescriptorStateSpace"):
        func(np.eye(2))
    sys = ds.dss([[-1.0]], [[1.0]], [[1.0]], 0, [[1.0]])
    with pytest.raises(ArgumentError, match="atol"):
        func(sys, atol=-1.0)


def test_statespace_and_transferfunction_inputs():
    ss = control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], 0)
    assert ds.is_r_controllable(ss) and ds.is_c_controllable(ss) and ds.is_proper(ss)
    tf = control.tf([1.0, 0.0, 1.0], [1.0])  # s^2 + 1: improper
    assert not ds.is_proper(tf)
    assert ds.infinite_pole_structure(tf).polynomial_degree == 2


def test_state_space_systems_are_impulse_free_and_proper():
    """E = I: every system is impulse controllable/observable, impulse-free and proper;
    C-controllability is Kalman controllability."""
    A = np.array([[0.0, 1.0], [-2.0, -3.0]])
    sys = ds.dss(A, [[0.0], [1.0]], [[1.0, 0.0]], 0, np.eye(2))
    assert ds.is_impulse_controllable(sys) and ds.is_impulse_observable(sys)
    assert ds.is_impulse_free(sys) and ds.is_proper(sys) and ds.index(sys) == 0
    assert ds.is_c_controllable(sys) and ds.is_c_observable(sys)


def test_no_inputs_no_outputs():
    """m = 0: every finite mode is uncontrollable; impulse controllable iff impulse-free."""
    E = np.diag([1.0, 1.0, 0.0])
    A = np.diag([-1.0, 2.0, 1.0])
    sys = ds.dss(A, np.zeros((3, 0)), np.zeros((0, 3)), np.zeros((0, 0)), E)
    rep = ds.controllability_report(sys)
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues, [-1.0, 2.0], "m = 0")
    assert rep.impulse_controllable and not rep.stabilizable and rep.rank_EB == 2
    assert ds.is_proper(sys)


def test_report_objects():
    rng = np.random.default_rng(3)
    c = make_system(rng, nc=2, unc=[-1.0], inf_sizes=[2], m=1, p=1)
    sys = hide(rng, c["A0"], c["E0"], c["B0"], c["C0"], c["D0"], "orthogonal")
    rep = ds.structure_report(sys)
    doc = rep.to_dict()
    text = json.dumps(doc)  # JSON-serializable
    assert json.loads(text)["controllability"]["r_controllable"] is False
    for obj in (rep, rep.controllability, rep.observability, rep.zeros, rep.infinite_poles):
        assert type(obj).__name__ in repr(obj)
        with pytest.raises(FrozenInstanceError):
            obj.extra = 1
    with pytest.raises(ValueError):
        rep.controllability.uncontrollable_eigenvalues[0] = 0.0  # read-only
    s = str(rep)
    for needle in ("Descriptor system", "index 2", "R-controllable: no", "Zeros"):
        assert needle in s
    # the parts are those of the single functions
    assert rep.controllability.to_dict() == ds.controllability_report(sys).to_dict()
    assert rep.zeros.to_dict() == ds.system_zeros(sys).to_dict()
    assert rep.infinite_poles.to_dict() == ds.infinite_pole_structure(sys).to_dict()
    assert rep.structure.same_structure(ds.structure(sys))


def test_empty_system():
    sys = ds.dss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[2.0]], np.zeros((0, 0)))
    assert ds.is_c_controllable(sys) and ds.is_c_observable(sys) and ds.is_proper(sys)
    rep = ds.structure_report(sys)
    assert rep.zeros.normal_rank == 1 and rep.index == 0


def test_tolerance_is_reported():
    sys = ds.dss(np.diag([-1.0, -2.0]), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.eye(2))
    assert ds.controllability_report(sys, atol=1e-3).tol == 1e-3
    # the default threshold is that of the time-normalized data: c A with
    # c = ||E||_1 / ||A||_1 = 1/2 (a power of two) and B brought to their scale, B / 2
    assert math.isclose(
        ds.controllability_report(sys).tol,
        ds.tolerance.rank_tolerance(0.5 * sys.A, sys.E, 0.5 * sys.B),
    )
    # an explicit rtol is the threshold of the data as given
    rtol = ds.tolerance.default_rtol(2)
    assert math.isclose(
        ds.controllability_report(sys, rtol=rtol).tol,
        ds.tolerance.rank_tolerance(sys.A, sys.E, sys.B, rtol=rtol),
    )
