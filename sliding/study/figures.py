"""The figures of the comparison study (matplotlib, written as PNG into the output folder)."""

import numpy as np

from .. import paper

__all__ = ["write_figures"]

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


def _save(fig, path, files):
    fig.savefig(path, dpi=110)
    files.append(path)


def write_figures(
    out, *, labels, results, dist_runs, scan_runs, sweep, grid, mre, t_step, bl_gains=None
):
    """Write every figure of the study into ``out``; return their paths."""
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
    ax.set_ylabel("lambda")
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
    axes[0].set_ylabel("lambda - lambda_d")
    axes[1].set_ylabel("q1 - q1_d (rad)")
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
    ax.set_ylabel("lambda - lambda_d")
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
            ("final_force_error", "robustness_force.png", "|lambda(T) - lambda_d|"),
        ):
            fig, (ax,) = _figure()
            for name in sweep.config.designs:
                y = tab[:, cols.index(f"{name}.{metric}")]
                ax.scatter(ratio, np.maximum(y, 1e-9), s=10, color=_COLORS[name],
                           label=labels[name], alpha=0.8)  # fmt: skip
                failed = tab[:, cols.index(f"{name}.failed")] == 1
                if np.any(failed):
                    ax.scatter(ratio[failed], np.full(failed.sum(), 1.0), marker="x",
                               color=_COLORS[name])  # fmt: skip
            ax.axvline(1.0, color="k", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_xlabel("bound ratio max_i alpha_i / bar alpha_i  (< 1: within the SMC bounds)")
            ax.set_ylabel(ylabel)
            ax.set_title(f"Monte Carlo sweep ({tab.shape[0]} plants): {metric}")
            ax.legend(fontsize=8)
            _save(fig, out / fname, files)
        if bl_gains is not None:
            fig, (ax,) = _figure()
            for name in sweep.config.designs:
                y = tab[:, cols.index(f"{name}.chattering")]
                ax.scatter(bl_gains, y, s=10, color=_COLORS[name], label=labels[name], alpha=0.8)
            ax.axvline(2.0, color="k", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_xlabel("sampled boundary-layer gain Ts S / A(alpha_true)  (> 2: unstable)")
            ax.set_ylabel("total variation of u (N m)")
            ax.set_title("Chattering against the 1 kHz boundary-layer gain")
            ax.legend(fontsize=8)
            _save(fig, out / "robustness_chattering.png", files)
    return files
