"""The figures of the comparison study (matplotlib, written as PNG into the output folder)."""

import numpy as np

from .. import paper

#: The unit of the multiplier lambda (psi = x^2 + y^2 - r^2 is in m^2, J^T lambda in N m);
#: the normal contact force on the circle is 2 r lambda in N.
LAMBDA_UNIT = "N/m"
_ZERO_LABEL = "exactly 0 (drawn at the floor)"
_FAILED_LABEL = "diverged / failed (drawn at the top)"

__all__ = ["write_figures", "write_comparison_figures"]

_COLORS = {
    "smc": "tab:red",
    "smc_force_loop": "tab:orange",
    "pd": "tab:blue",
    "pd_exact": "tab:green",
    "pd_toolbox": "tab:purple",
    "pd_toolbox_exact": "tab:brown",
}
_NAMES = ("smc", "smc_force_loop", "pd", "pd_exact")
#: The designs of the comparison tables: the four of the headline and the toolbox-default PD.
_ALL = ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox", "pd_toolbox_exact")


def _figure(rows=1, height=3.2):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, height * rows), layout="constrained")
    axes = [fig.add_subplot(rows, 1, i + 1) for i in range(rows)]
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return fig, axes


_DPI = [110]


def _save(fig, path, files):
    fig.savefig(path, dpi=_DPI[0])
    files.append(path)


def write_figures(
    out, *, labels, results, dist_runs, scan_runs, sweep, grid, mre, t_step, bl_gains=None,
    comparison=None, dpi=110,
):  # fmt: skip
    """Write every figure of the study into ``out`` at ``dpi``; return their paths."""
    _DPI[0] = int(dpi)
    files = []
    for key, fig in paper.figures(results["smc"]).items():
        _save(fig, out / f"paper_{key}.png", files)

    fig, (ax,) = _figure()
    for name in _NAMES:
        r = results[name]
        e = np.abs(r.motion_error[:, 0])
        ax.semilogy(r.t, np.maximum(e, 1e-12), color=_COLORS[name], label=labels[name], lw=1)
    ax.set_title("Tracking error of joint 1 on the paper's trajectory")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|q1 - q1_d| (rad)")
    ax.set_ylim(1e-9, 1.0)
    ax.legend(fontsize=8)
    _save(fig, out / "compare_tracking.png", files)

    fig, (ax,) = _figure()
    for name in _NAMES:
        r = results[name]
        ax.plot(r.t, r.lam[:, 0], color=_COLORS[name], label=labels[name], lw=1)
    ax.axhline(paper.LAMBDA_D, color="k", ls="--", lw=0.8, label="lambda_d")
    ax.set_ylim(paper.LAMBDA_D - 2.5, paper.LAMBDA_D + 2.5)
    ax.set_title("Contact force (multiplier lambda) on the paper's trajectory")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"lambda ({LAMBDA_UNIT})")
    ax.legend(fontsize=8)
    _save(fig, out / "compare_force.png", files)

    fig, axes = _figure(2, 2.8)
    for k, ax in enumerate(axes):
        for name in _NAMES:
            r = results[name]
            ax.plot(r.t, r.u[:, k], color=_COLORS[name], label=labels[name], lw=0.8)
        ax.set_ylabel(f"u{k + 1} (N m)")
    axes[0].set_title("Joint torques on the paper's trajectory")
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=7)
    _save(fig, out / "compare_torques.png", files)

    fig, axes = _figure(2, 2.8)
    for name in (n for n in _ALL if n in dist_runs):
        r = dist_runs[name]
        axes[0].plot(r.t, r.force_error[:, 0], color=_COLORS[name], label=labels[name], lw=1)
        axes[1].plot(r.t, r.motion_error[:, 0], color=_COLORS[name], lw=1)
    for ax in axes:
        ax.axvline(t_step, color="k", lw=0.6, ls=":")
    axes[0].set_title("Step input disturbance (1, 1) N m at rest on the final set point")
    axes[0].set_ylabel(f"lambda - lambda_d ({LAMBDA_UNIT})")
    axes[1].set_ylabel("q1 - q1_d (rad)")
    long_runs = [n for n, r in dist_runs.items() if r.t[-1] > 2 * t_step + 1.0]
    if long_runs:
        for ax in axes:
            ax.set_xscale("symlog", linthresh=1.0)
        axes[1].set_xlabel("t (s; linear to 1 s, logarithmic after: the SMC runs 5 slow "
                           "time constants)")  # fmt: skip
    axes[1].set_xlabel("t (s)")
    axes[0].legend(fontsize=7)
    _save(fig, out / "disturbance.png", files)

    fig, (ax,) = _figure()
    r = dist_runs["pd_exact"]
    ax.plot(r.t, r.force_error[:, 0], color="k", lw=1.2, label="exact loop (ideal sensors)")
    for tau, res in sorted(scan_runs.items()):
        ax.plot(res.t, res.force_error[:, 0], lw=0.9, label=f"1 kHz, filter tau = {tau * 1e3:g} ms")
    ax.axvline(t_step, color="k", lw=0.6, ls=":")
    ax.set_title("PD force response: the cost of measuring lambda' (stable filters only)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"lambda - lambda_d ({LAMBDA_UNIT})")
    ax.legend(fontsize=7)
    _save(fig, out / "pd_filter_scan.png", files)

    fig, (ax,) = _figure()
    ax.plot(grid, mre["force_rate"], label="force-rate Kd (used)", color="tab:blue")
    ax.plot(grid, mre["toolbox"], "--", label="toolbox default Kd (kd='search')",
            color="tab:purple")  # fmt: skip
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(1.0, color="k", lw=0.6, ls=":")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.set_title("Linear closed loop with nominal gains, plant parameters s * alpha_nom")
    ax.set_xlabel("scale s of (alpha, beta, eta)")
    ax.set_ylabel("max Re(pole) (1/s)")
    ax.legend(fontsize=8)
    _save(fig, out / "pd_linear_robustness.png", files)

    cols = sweep.config.columns()
    tab = sweep.table
    if tab.shape[0]:
        ratio = tab[:, cols.index("bound_ratio")]
        for metric, fname, ylabel in (
            ("max_tracking_error_rad", "robustness_tracking.png", "max |q - q_d| (rad)"),
            ("final_force_error", "robustness_force.png",
             f"|lambda(T) - lambda_d| ({LAMBDA_UNIT})"),
        ):  # fmt: skip
            fig, (ax,) = _figure()
            ys = [tab[:, cols.index(f"{n}.{metric}")] for n in sweep.config.designs]
            pos = np.concatenate([y[np.isfinite(y) & (y > 0)] for y in ys] + [[1e-6]])
            floor, top = 0.3 * float(np.min(pos)), 3.0 * float(np.max(pos))
            marked = {"zero": False, "failed": False}
            for name, y in zip(sweep.config.designs, ys, strict=True):
                failed = tab[:, cols.index(f"{name}.failed")] == 1
                ok = np.isfinite(y) & (y > 0) & ~failed
                zero = np.isfinite(y) & (y == 0) & ~failed
                ax.scatter(ratio[ok], y[ok], s=10, color=_COLORS.get(name, "k"),
                           label=labels.get(name, name), alpha=0.8)  # fmt: skip
                if np.any(zero):
                    ax.scatter(ratio[zero], np.full(zero.sum(), floor), marker="v", s=14,
                               color=_COLORS.get(name, "k"), alpha=0.8,
                               label=None if marked["zero"] else _ZERO_LABEL)  # fmt: skip
                    marked["zero"] = True
                if np.any(failed):
                    ax.scatter(ratio[failed], np.full(failed.sum(), top), marker="x", s=24,
                               color=_COLORS.get(name, "k"),
                               label=None if marked["failed"] else _FAILED_LABEL)  # fmt: skip
                    marked["failed"] = True
            ax.axvline(1.0, color="k", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_ylim(floor / 1.5, top * 1.5)
            ax.set_xlabel("bound ratio max_i alpha_i / bar alpha_i  (< 1: within the SMC bounds)")
            ax.set_ylabel(ylabel)
            ax.set_title(f"Monte Carlo sweep ({tab.shape[0]} physical plants): {metric}")
            ax.legend(fontsize=7)
            _save(fig, out / fname, files)
        if bl_gains is not None:
            fig, (ax,) = _figure()
            for name in sweep.config.designs:
                y = tab[:, cols.index(f"{name}.chattering")]
                ax.scatter(bl_gains, y, s=10, color=_COLORS[name], label=labels[name], alpha=0.8)
            ax.axvline(2.0, color="k", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_xlabel("sampled boundary-layer gain Ts S / A(alpha_true)  (> 2: unstable)")
            ax.set_ylabel("total variation of u (N m; failed runs not drawn)")
            ax.set_title("Chattering against the 1 kHz boundary-layer gain")
            ax.legend(fontsize=8)
            _save(fig, out / "robustness_chattering.png", files)
    if comparison is not None:
        files += _comparison_figures(out, *comparison)
    return files


_MARKERS = {"smc": "o", "smc_force_loop": "s", "pd": "^", "pd_integral": "v", "lqr": "D",
            "lqg": "X", "computed_torque_force_pi": "P"}  # fmt: skip
_CMP_COLORS = {"pd_integral": "tab:cyan", "lqr": "tab:olive", "lqg": "tab:brown",
               "computed_torque_force_pi": "tab:gray"}  # fmt: skip


def write_comparison_figures(out, records, results, dpi=110):
    """Write the protocol comparison's figures (the time series of every tier, the Pareto
    view, the velocity-filter study) into ``out`` at ``dpi``; return their paths.  The
    figures that :func:`write_figures` writes with ``comparison=(records, results)``, as a
    task of its own (the study runs it in a worker process while this one writes the
    others)."""
    _DPI[0] = int(dpi)
    return _comparison_figures(out, records, results)


def _comparison_figures(out, records, results):
    """Time series of every design per tier, and the Pareto view."""
    from .comparison import record_of

    files = []
    for tier, runs in results.items():
        fig, axes = _figure(3, 2.6)
        for name, r in runs.items():
            c = _COLORS.get(name, _CMP_COLORS.get(name, "k"))
            lab = record_of(records, tier, name)["label"]
            axes[0].semilogy(r.t, np.maximum(np.max(np.abs(r.q - r.q_d), axis=1), 1e-12),
                             color=c, lw=0.9, label=lab)  # fmt: skip
            axes[1].plot(r.t, r.lam[:, 0], color=c, lw=0.9)
            axes[2].plot(r.t, r.u[:, 0], color=c, lw=0.8)
        axes[0].set_ylabel("max_i |q_i - q_d,i| (rad)")
        axes[0].set_ylim(1e-9, 1.0)
        axes[1].axhline(paper.LAMBDA_D, color="k", ls="--", lw=0.8)
        axes[1].set_ylabel(f"lambda ({LAMBDA_UNIT})")
        axes[1].set_ylim(paper.LAMBDA_D - 2.5, paper.LAMBDA_D + 2.5)
        axes[2].set_ylabel("u1 (N m)")
        axes[2].set_xlabel("t (s)")
        what = ("compliant contact, realistic hardware, nominal model" if tier == "compliant"
                else f"{tier} (realistic hardware)" if tier in records
                else tier.replace("_", " hardware, tier ", 1))  # fmt: skip
        axes[0].set_title(f"Protocol comparison, {what}: every design (1 kHz, same "
                          "sensors and first force reading)", fontsize=8)  # fmt: skip
        axes[0].legend(fontsize=6)
        _save(fig, out / f"comparison_{tier}.png", files)
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 3.4), layout="constrained")
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    for ax, key, xl in zip(axes, ("max_torque", "chattering", "peak_force"),
                           ("peak torque (N m)", "chattering TV(u)/T (N m/s)",
                            f"peak force lambda ({LAMBDA_UNIT})"), strict=True):  # fmt: skip
        for tier, fill in (("bounds_only", "none"), ("nominal_model", None)):
            for name, rec in records.get(tier, {}).items():
                if not rec.get("available") or rec.get("failed"):
                    continue
                c = _COLORS.get(name, _CMP_COLORS.get(name, "k"))
                ax.scatter(rec[key], max(rec["max_tracking_error_rad"], 1e-12),
                           marker=_MARKERS.get(name, "o"), s=40,
                           facecolors=fill if fill else c, edgecolors=c,
                           label=f"{name} ({tier})")  # fmt: skip
        ax.set_yscale("log")
        ax.set_xlabel(xl)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("max tracking error (rad)")
    axes[0].set_title("Pareto view (hollow: bounds only; filled: nominal model)", fontsize=8)
    axes[2].legend(fontsize=5)
    _save(fig, out / "comparison_pareto.png", files)
    study = records.get("velocity_filter_study")
    if study:
        _filter_study_figure(out, study, records, files)
    return files


def _filter_study_figure(out, study, records, files):
    """Tracking error against chattering along each design's velocity-filter axis (one
    panel per tier): a line per design through its grid, the rule's choice starred, the
    shared filter squared, the LQG (no velocity) as a cross."""
    from matplotlib.figure import Figure

    tiers = [t for t in ("bounds_only", "nominal_model") if t in study]
    fig = Figure(figsize=(5.0 * len(tiers), 3.6), layout="constrained")
    axes = [fig.add_subplot(1, len(tiers), i + 1) for i in range(len(tiers))]
    for ax, tier in zip(axes, tiers, strict=True):
        for name, pts in study[tier].items():
            ok = [p for p in pts if not p.get("failed")]
            if not ok:
                continue
            c = _COLORS.get(name, _CMP_COLORS.get(name, "k"))
            x = [p["chattering"] for p in ok]
            y = [max(p["max_tracking_error_rad"], 1e-12) for p in ok]
            ax.plot(x, y, "-", color=c, lw=0.9, marker=_MARKERS.get(name, "o"), ms=3,
                    label=name)  # fmt: skip
            for p, xi, yi in zip(ok, x, y, strict=True):
                if p.get("chosen_by_rule"):
                    ax.plot(xi, yi, "*", color=c, ms=12, mec="k", mew=0.5)
                elif p.get("shared"):
                    ax.plot(xi, yi, "s", mfc="none", mec=c, ms=8)
        lqg = records.get(tier, {}).get("lqg", {})
        if lqg.get("available") and not lqg.get("failed"):
            ax.plot(lqg["chattering"], lqg["max_tracking_error_rad"], "X",
                    color=_CMP_COLORS["lqg"], ms=9, label="lqg (no velocity)")  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("chattering TV(u)/T (N m/s)")
        ax.set_title(f"velocity filter study, {tier} (star: rule; square: shared)", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("max tracking error (rad)")
    axes[-1].legend(fontsize=6)
    _save(fig, out / "comparison_velocity_filter.png", files)
