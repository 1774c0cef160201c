"""Field space-time plots (like Erlhagen 2014 Fig 3, 5, 7, 8): u(x, t) of each field as an image,
time upward, populations marked along x, the threshold contour drawn (a 2-D field shows, for
each column, its strongest row)."""

from __future__ import annotations

import numpy as np

from dnf.config import ArchitectureConfig


def spacetime(history: dict[str, np.ndarray], cfg: ArchitectureConfig,
              fields: list[str] | None = None, title: str = "", dt_s: float | None = None,
              marks: list[tuple[float, str]] | None = None):
    """One panel per field. `dt_s`: seconds per Euler step (time axis in s instead of field
    time); `marks`: (time, label) lines across every panel, like the papers' T1, T2, ..."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fields = fields or list(history)
    fig, axes = plt.subplots(1, len(fields), figsize=(3.6 * len(fields), 4), squeeze=False)
    for ax, name in zip(axes[0], fields, strict=True):
        u = history[name]
        f = cfg.field(name)
        if f.shape:   # a 2-D field: the strongest activity of each column over time
            u = u.reshape(len(u), *f.shape).max(axis=1)
        T = len(u) * (dt_s if dt_s is not None else cfg.dt)
        lim = max(abs(u.min()), abs(u.max()), 1e-6)
        n = u.shape[1]
        im = ax.imshow(u, origin="lower", aspect="auto", cmap="RdBu_r", vmin=-lim, vmax=lim,
                       extent=(0, n, 0, T))
        ax.contour(np.linspace(0.5, n - 0.5, n), np.linspace(0, T, len(u)), u,
                   levels=[f.threshold], colors="k", linewidths=0.8)
        ax.set_xticks([f.centre(p) for p in f.populations])
        ax.set_xticklabels(f.populations, rotation=60, ha="right", fontsize=7)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("time (s)" if dt_s is not None else "time")
        for i, (tm, label) in enumerate(marks or []):
            ax.axhline(tm, color="0.3", lw=0.6, ls="--")
            if ax is axes[0][0]:
                ax.text(0.5, tm, label, fontsize=6, va="bottom", color="0.1",
                        clip_on=True, alpha=0.9, zorder=3 + i)
        fig.colorbar(im, ax=ax, shrink=0.8, label="u")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def example(out: str = "docs/img/dnf_spacetime.png") -> None:
    """The README picture: a self-stabilised decision field that switches when its evidence
    changes, and a limited-range memory field that keeps three items after their inputs end.

        python -m dnf.figures
    """
    from dnf.architecture import Architecture
    from dnf.config import FieldConfig
    from dnf.kernel import KernelConfig

    cfg = ArchitectureConfig(dt=0.5, fields=[
        FieldConfig(name="decision", size=120, tau=5, h=-8, beta=4, populations=["A", "B"],
                    kernel=KernelConfig(A=3.0, sigma=4.0, w_inhib=1.0)),
        FieldConfig(name="memory", size=160, tau=5, h=-3, beta=4,
                    populations=["p0", "p1", "p2", "p3"],
                    kernel=KernelConfig(A=3.0, sigma=3.0, w_inhib=0.8, cutoff=12.0))])
    a = Architecture(cfg)
    a.set_input("a", "decision.A", 10.0)
    a.set_input("b", "decision.B", 9.0)
    for p in ("p0", "p1", "p3"):
        a.set_input(p, f"memory.{p}", 5.0)
    first = a.run(200)
    for p in ("p0", "p1", "p3"):
        a.set_input(p, None)
    a.set_input("a", "decision.A", 0.0)
    a.set_input("b", "decision.B", 11.0)
    second = a.run(300)
    hist = {k: np.concatenate([first[k], second[k]]) for k in first}
    fig = spacetime(hist, cfg, title="decision switches when the evidence changes (t = 100); "
                    "memory holds 3 items after their inputs end")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    example()
