"""Figures of simulation runs, in the style the paper's Section 6 describes.

Misbehaving agents are dotted red lines, x_r is a solid black line, and the
normal agents are solid coloured lines (leaders that follow x_r lie under the
black line). matplotlib is imported lazily and used through its object API
(a ``Figure`` on an Agg canvas), never through pyplot, so drawing a figure
neither needs a display nor changes the caller's matplotlib backend. The PNG
carries no software stamp, so the same run gives the same bytes.
"""

from __future__ import annotations

import io
from typing import Any

from .wmsr import Simulation

__all__ = ["plot_simulation"]


def plot_simulation(sim: Simulation, title: str | None = None,
                    highlight: dict[str, Any] | None = None) -> bytes:
    """The PNG bytes of the trajectory of every agent of ``sim``.

    ``highlight`` maps a legend name to (node indices, colour) drawn thicker
    (the replay uses it to show the pinned sets). Write the bytes with
    :func:`robustcheck.files.write_file`.
    """
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    steps = range(sim.steps + 1)
    figure = Figure(figsize=(7.0, 4.2), dpi=110)
    FigureCanvasAgg(figure)
    axes = figure.subplots()
    highlighted = {}
    for name, (nodes, colour) in (highlight or {}).items():
        for i in nodes:
            highlighted[i] = (name, colour)
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    shown = set()
    for i in range(sim.D.n):
        role = sim.role_at(i)
        if role == "adversary":
            label = "misbehaving" if "misbehaving" not in shown else None
            axes.plot(steps, sim.values[:, i], linestyle=":", color="red", linewidth=1.6, label=label)
            shown.add("misbehaving")
        elif role == "leader":
            continue  # a following leader equals x_r, drawn below
        elif i in highlighted:
            name, colour = highlighted[i]
            axes.plot(steps, sim.values[:, i], color=colour, linewidth=2.0, label=None if name in shown else name)
            shown.add(name)
        else:
            axes.plot(steps, sim.values[:, i], color=cycle[i % len(cycle)], linewidth=0.9)
    if sim.reference is not None:
        axes.plot(steps, sim.reference, color="black", linewidth=2.0, label="x_r")
    axes.set_xlabel("step t")
    axes.set_ylabel("state x_i[t]")
    if title:
        axes.set_title(title, fontsize=10)
    normal = sim.values[:, sim.normal_indices]
    low, high = normal.min(), normal.max()
    if sim.reference is not None:
        low, high = min(low, sim.reference.min()), max(high, sim.reference.max())
    adversarial = sim.values[:, sorted(sim.adversary_indices)]
    if adversarial.size and adversarial.max() - adversarial.min() <= 4 * max(high - low, 1.0):
        low, high = min(low, adversarial.min()), max(high, adversarial.max())
    margin = 0.08 * max(high - low, 1.0)
    # Unbounded adversaries (ramps) are clipped: they would flatten everything else.
    axes.set_ylim(low - margin, high + margin)
    axes.set_xlim(0, max(sim.steps, 1))
    axes.grid(alpha=0.3)
    if shown or sim.reference is not None:
        axes.legend(loc="upper right", fontsize=8)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", metadata={"Software": None})
    return buffer.getvalue()
