"""The closed-loop Jacobian of the sliding-mode law (not public): the symbolic pieces of
:func:`sliding.paper.closed_loop_jacobian`, compiled once per model, partition, reading of
(16) and law (:func:`jacobian_kernels`), and the reference path that substitutes the
numbers and lets sympy evaluate (:func:`sympy_jacobian`)."""

from dataclasses import dataclass

import numpy as np

from .exceptions import ArgumentError

__all__ = []


@dataclass(frozen=True)
class JacobianKernels:
    """The compiled pieces of :func:`sliding.paper.closed_loop_jacobian` (one law)."""

    model: object  # the symbolic model the kernels belong to (keeps the cache key alive)
    R: object
    Rw: object
    rest: object


#: Compiled closed-loop Jacobians, keyed by (model, partition, reading, force loop, nz).
_JACOBIAN_CACHE = {}


def jacobian_kernels(rb, force_error, force_loop, nz_smc):
    """The residual ``R(y, w)``, ``R_w`` and ``(R_w, R_y, sigma, dz/dy, dz/dw)`` of the
    closed loop as functions of ``(y, w, p)`` with every number in ``p``, lambdified once
    (the order of ``p`` is that of :func:`sliding.paper.closed_loop_jacobian`)."""
    import sympy as sp

    sym, red = rb.symbolic, rb.reduced_symbolic
    i1 = tuple(rb.independent)
    key = (id(sym), i1, force_error, bool(force_loop), int(nz_smc))
    found = _JACOBIAN_CACHE.get(key)
    if found is not None and found.model is sym:
        return found
    n, m, r = rb.n, rb.m, rb.r
    k = len(i1)

    def vec(name, size):
        return sp.Matrix(sp.symbols(f"{name}0:{size}")) if size else sp.zeros(0, 1)

    q, dq = sp.Matrix(sym.q), sp.Matrix(sym.dq)
    nz = nz_smc + (m if force_loop else 0)
    z_all = vec("zeta", nz)
    z = z_all[:nz_smc, :]
    ddq, lam = vec("qddot", n), vec("lambda", m)
    q1d, dq1d, ddq1d = vec("q1d", k), vec("dq1d", k), vec("ddq1d", k)
    lam_d, f_d = vec("lamd", m), vec("fd", n)
    L1 = sp.Matrix(k, k, sp.symbols(f"Lambda1_0:{k * k}"))
    L2 = sp.Matrix(k, nz_smc, sp.symbols(f"Lambda2_0:{k * nz_smc}"))
    bar, inv_eps, a_hat = vec("abar", r), vec("inveps", r), vec("ahat", r)
    kf, w_ = vec("kf", m), sp.Symbol("baumgarte")
    J = sym.J
    e_m = sp.Matrix([q[i] - q1d[j] for j, i in enumerate(i1)])
    de_m = sp.Matrix([dq[i] - dq1d[j] for j, i in enumerate(i1)])
    de_f = J.T * lam - f_d if force_error == "joint" else lam - lam_d
    dqr = dq1d - L1 * e_m - L2 * z
    ddqr = ddq1d - L1 * de_m - L2 * de_f
    s1 = sp.Matrix([dq[i] for i in i1]) - dqr
    sub_r = dict(zip(red.dqr, dqr, strict=True))
    sub_r.update(zip(red.ddqr, ddqr, strict=True))
    Y1 = red.Y1.xreplace(sub_r)
    Ls = red.L * s1
    sigma = Y1.T * Ls
    phi = sp.Matrix([-bar[i] * inv_eps[i] * sigma[i] for i in range(r)])
    u = Y1 * (a_hat + phi) - Ls - J.T * lam_d
    dz_all = de_f
    if force_loop:
        xi = z_all[nz_smc:, :]
        u = u + J.T * sp.Matrix([kf[i] * xi[i] for i in range(m)])
        dz_all = sp.Matrix.vstack(de_f, lam - lam_d)
    R1 = sym.D * ddq + sym.h - u - J.T * lam
    R2 = J * ddq + sym.Jdot * dq + 2 * w_ * J * dq + w_**2 * sym.psi
    R = sp.Matrix.vstack(R1, R2)
    ys = list(q) + list(dq) + list(z_all)
    ws = list(ddq) + list(lam)
    ps = [*q1d, *dq1d, *ddq1d, *lam_d, *f_d, *L1, *L2, *bar, *inv_eps, *a_hat, *kf, w_,
          *sym.parameters, *sym.constants]  # fmt: skip
    Rw = R.jacobian(ws)
    args = [ys, ws, ps]
    found = JacobianKernels(
        model=sym,
        R=sp.lambdify(args, R, "numpy", cse=True),
        Rw=sp.lambdify(args, Rw, "numpy", cse=True),
        rest=sp.lambdify(
            args, [Rw, R.jacobian(ys), sigma, dz_all.jacobian(ys), dz_all.jacobian(ws)],
            "numpy", cse=True,
        ),
    )  # fmt: skip
    _JACOBIAN_CACHE[key] = found
    return found


def sympy_jacobian(rb, controller_, k_f, t, y, a_true, baumgarte):
    """:func:`sliding.paper.closed_loop_jacobian` with the numbers substituted and sympy evaluating
    (``evaluation="symbolic"``)."""
    import sympy as sp

    n, m, r = rb.n, rb.m, rb.r
    nz_smc = controller_.n_states
    nz = nz_smc + (m if k_f is not None else 0)
    sym, red = rb.symbolic, rb.reduced_symbolic
    q, dq = sp.Matrix(sym.q), sp.Matrix(sym.dq)
    z_all = sp.Matrix(sp.symbols(f"zeta0:{nz}"))
    z = z_all[:nz_smc, :]
    ddq = sp.Matrix(sp.symbols(f"qddot0:{n}"))
    lam = sp.Matrix(sp.symbols(f"lambda0:{m}"))
    consts = {s_: float(v) for s_, v in rb.constants.items()}
    plant_subs = dict(consts)
    plant_subs.update(zip(sym.parameters, map(float, a_true), strict=True))
    ref = controller_.reference(float(t))
    i1 = list(rb.independent)
    L1 = sp.Matrix(controller_.Lambda1)
    L2 = sp.Matrix(controller_.Lambda2)
    J = sym.J
    e_m = sp.Matrix([q[i] - float(ref.q1[k]) for k, i in enumerate(i1)])
    de_m = sp.Matrix([dq[i] - float(ref.dq1[k]) for k, i in enumerate(i1)])
    lam_d = sp.Matrix(np.asarray(ref.lam, dtype=float).tolist())
    if controller_.force_error == "joint":
        de_f = J.T * lam - sp.Matrix(np.asarray(ref.f, dtype=float).tolist())
    else:
        de_f = lam - lam_d
    dqr = sp.Matrix(np.asarray(ref.dq1, dtype=float).tolist()) - L1 * e_m - L2 * z
    ddqr = sp.Matrix(np.asarray(ref.ddq1, dtype=float).tolist()) - L1 * de_m - L2 * de_f
    s1 = sp.Matrix([dq[i] for i in i1]) - dqr
    sub_r = dict(zip(red.dqr, dqr, strict=True))
    sub_r.update(zip(red.ddqr, ddqr, strict=True))
    Y1 = red.Y1.subs(sub_r)
    Ls = red.L * s1
    sigma = Y1.T * Ls
    bar = controller_.alpha_bound
    inv_eps = 1.0 / controller_.epsilon
    phi = sp.Matrix([-float(bar[i]) * float(inv_eps[i]) * sigma[i] for i in range(r)])
    u = Y1 * (sp.Matrix(controller_.alpha_nominal.tolist()) + phi) - Ls - J.T * lam_d
    dz_all = de_f
    if k_f is not None:  # the J^T force loop: u += J^T k_f xi, xi' = lambda - lambda_d
        xi = z_all[nz_smc:, :]
        u = u + J.T * sp.Matrix([float(k_f[i]) * xi[i] for i in range(m)])
        dz_all = sp.Matrix.vstack(de_f, lam - lam_d)
    w_ = float(baumgarte)
    R1 = sym.D * ddq + sym.h - u - J.T * lam
    R2 = J * ddq + sym.Jdot * dq + 2 * w_ * J * dq + w_**2 * sym.psi
    R = sp.Matrix.vstack(R1, R2).subs(plant_subs)
    ys = list(q) + list(dq) + list(z_all)
    ws = list(ddq) + list(lam)
    point = dict(zip(ys, y.tolist(), strict=True))
    # w = (q'', lambda) at the point: Newton on R(y, w) = 0 (u is not affine in lambda:
    # Y1 depends on qr1'' and so does sigma)
    Rp = R.subs(point)
    Rw_p = Rp.jacobian(ws)
    f_R = sp.lambdify(ws, Rp, "numpy")
    f_Rw = sp.lambdify(ws, Rw_p, "numpy")
    w_val = np.zeros(n + m)
    for _ in range(50):
        res = np.asarray(f_R(*w_val), dtype=float).ravel()
        step = np.linalg.solve(np.asarray(f_Rw(*w_val), dtype=float), -res)
        w_val = w_val + step
        if np.max(np.abs(step)) <= 1e-15 * max(1.0, float(np.max(np.abs(w_val)))):
            break
    Rw_v = np.asarray(f_Rw(*w_val), dtype=float)
    full = dict(point)
    full.update(zip(ws, w_val.tolist(), strict=True))
    sig_val = np.array(sigma.subs(consts).subs(full), dtype=float).ravel()
    if np.any(np.abs(sig_val) >= controller_.epsilon):
        raise ArgumentError(
            f"the state is outside the boundary layer (sigma = {sig_val.tolist()}): the law "
            "is not differentiable there"
        )
    Ry_v = np.array(R.jacobian(ys).subs(full), dtype=float)
    dw = -np.linalg.solve(Rw_v, Ry_v)
    dz_expr = dz_all.subs(consts)
    dz_y = np.array(dz_expr.jacobian(ys).subs(full), dtype=float).reshape(nz, -1)
    dz_w = np.array(dz_expr.jacobian(ws).subs(full), dtype=float).reshape(nz, -1)
    dim = 2 * n + nz
    A = np.zeros((dim, dim))
    A[:n, n : 2 * n] = np.eye(n)
    A[n : 2 * n] = dw[:n]
    A[2 * n :] = dz_y + dz_w @ dw
    return A
