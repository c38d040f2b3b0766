"""The Spin Report's picture (matplotlib, no Blender): the four methods' relative energy and |L|
drift over time, and the polhode, the body angular velocity's path on the inertia (energy)
ellipsoid omega . J omega = 2 E. Imported on its own by scripts (demo, benchmark) and tests."""

import numpy as np

COLORS = {"euler": "#d62728", "rk4": "#1f77b4", "implicit": "#ff7f0e", "exact": "#2ca02c"}
LABELS = {"euler": "forward Euler", "rk4": "RK4", "implicit": "implicit (gyroscopic)", "exact": "exact"}
FLOOR = 1e-17  # drift at rounding level shown here (a log axis has no zero)


class PlotError(RuntimeError):
    """matplotlib is missing (the message says how to get it)."""


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotError("Spin Report draws with matplotlib, which this Python does not have: install it into "
                        "Blender's Python (python -m pip install matplotlib)") from None
    return plt


def write_png(drift, path, title: str = "", dpi: int = 110) -> str:
    """Draw a core.spin.Drift into a PNG at `path`; returns the path. Raises PlotError without matplotlib."""
    plt = _pyplot()
    fig = plt.figure(figsize=(13.0, 4.6), dpi=dpi)
    t = drift.times
    for i, (series, what) in enumerate(((drift.energy, "energy"), (drift.momentum, "|L|"))):
        ax = fig.add_subplot(1, 3, i + 1)
        for m, v in series.items():  # the label says where it ends up, with its sign (gained or lost)
            ax.semilogy(t, np.maximum(np.abs(v), FLOOR), color=COLORS.get(m), lw=1.2,
                        label=f"{LABELS.get(m, m)}: {v[-1]:+.1e} at the end")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"relative {what} drift |{what}(t) / {what}(0) - 1|")
        ax.set_ylim(FLOOR * 0.5, None)
        ax.grid(True, which="major", alpha=0.3)
        ax.set_title(f"{what} drift (dt = {t[1] - t[0]:.3g} s)" if len(t) > 1 else f"{what} drift")
        ax.legend(loc="lower right", fontsize=7, framealpha=0.9)
    ax = fig.add_subplot(1, 3, 3, projection="3d")
    j = drift.moments
    r = np.sqrt(2.0 * drift.energy0 / j)  # the ellipsoid's semi-axes
    u, w = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    ax.plot_wireframe(r[0] * np.cos(u) * np.sin(w), r[1] * np.sin(u) * np.sin(w), r[2] * np.cos(w),
                      color="0.82", lw=0.3)
    for wb in reference_polhodes(drift):
        ax.plot(wb[:, 0], wb[:, 1], wb[:, 2], color="0.55", lw=0.5)
    for m, wb in drift.body_omega.items():
        ax.plot(wb[:, 0], wb[:, 1], wb[:, 2], color=COLORS.get(m), lw=2.0 if m == "exact" else 0.8,
                label=LABELS.get(m, m))
    ax.set_xlabel("body x (rad/s)", fontsize=8)
    ax.set_ylabel("body y", fontsize=8)
    ax.set_zlabel("body z", fontsize=8)
    ax.tick_params(labelsize=6)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(plt.MaxNLocator(4))
    ax.set_box_aspect(tuple(r / r.max()))
    ax.set_title("polhode: body spin on the inertia ellipsoid\n(gray: other spins of the same energy)", fontsize=10)
    ax.legend(loc="upper left", fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return str(path)


def reference_polhodes(drift, count: int = 8, samples: int = 400):
    """Polhodes of other spins with the body's energy (gray context): from points on the ellipsoid's
    great circles through the major and minor axes, integrated exactly over one period or so."""
    import rotkit

    j = drift.moments
    r = np.sqrt(2.0 * drift.energy0 / j)
    lo, hi = int(np.argmin(j)), int(np.argmax(j))
    mid = 3 - lo - hi
    out = []
    span = drift.times[-1] if len(drift.times) > 1 else 1.0
    for a in np.linspace(0.15, np.pi / 2 - 0.15, count // 2):
        for primary, secondary in ((lo, mid), (hi, mid)):
            w = np.zeros(3)
            w[primary], w[secondary] = r[primary] * np.cos(a), r[secondary] * np.sin(a)
            for sign in (1.0, -1.0):
                w0 = w.copy()
                w0[primary] *= sign
                q, om = rotkit.spin_integrate(j, [1.0, 0.0, 0.0, 0.0], w0, span / samples, samples, "exact")
                out.append(rotkit.quat_rotate(rotkit.quat_conj(q), om))
    return out
