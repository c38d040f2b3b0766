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
        for m, v in series.items():
            ax.semilogy(t, np.maximum(np.abs(v), FLOOR), color=COLORS.get(m), lw=1.2, label=LABELS.get(m, m))
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"relative {what} drift |{what}(t) / {what}(0) - 1|")
        ax.set_ylim(FLOOR * 0.5, None)
        ax.grid(True, which="major", alpha=0.3)
        ax.set_title(f"{what} drift (dt = {t[1] - t[0]:.3g} s)" if len(t) > 1 else f"{what} drift")
        if i == 0:
            ax.legend(loc="lower right", fontsize=8)
    ax = fig.add_subplot(1, 3, 3, projection="3d")
    j = drift.moments
    r = np.sqrt(2.0 * drift.energy0 / j)  # the ellipsoid's semi-axes
    u, w = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    ax.plot_wireframe(r[0] * np.cos(u) * np.sin(w), r[1] * np.sin(u) * np.sin(w), r[2] * np.cos(w),
                      color="0.75", lw=0.4)
    for m, wb in drift.body_omega.items():
        ax.plot(wb[:, 0], wb[:, 1], wb[:, 2], color=COLORS.get(m), lw=2.0 if m == "exact" else 0.8,
                label=LABELS.get(m, m))
    ax.set_xlabel("body x")
    ax.set_ylabel("body y")
    ax.set_zlabel("body z")
    ax.set_box_aspect(tuple(r / r.max()))
    ax.set_title("polhode: body spin on the inertia ellipsoid")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return str(path)
