"""The report's figures: the graph with the certificate, and a replay's trajectories.

matplotlib is imported at the top of this module, and this module only where a
figure is drawn (inside the report's functions), so importing robustcheck (and
running the command line without ``--report``) never pays for it. Figures
are built on :class:`matplotlib.figure.Figure` directly, never through
``pyplot``, so no global backend or figure state is touched; the Agg canvas
renders PNG and the SVG canvas renders SVG.

Every figure renders to the same bytes each time: layouts use fixed seeds,
the SVG hash salt is fixed, and the date and software stamps are removed
from the file metadata.
"""

from __future__ import annotations

import io
import math
from collections.abc import Collection, Hashable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

import matplotlib
import networkx as nx
import numpy as np
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from ..graph import Digraph
from ..text import printable
from ..theorems import recognise_circulant

__all__ = ["ROLE_COLOURS", "MATRIX_THRESHOLD", "render", "graph_figure", "trajectory_figure", "node_order",
           "node_blocks"]

#: Fill colour of each certificate set (Okabe-Ito palette, readable for colour-blind readers).
ROLE_COLOURS = {
    "S1": "#0072B2",
    "S2": "#E69F00",
    "C": "#CC79A7",
    "S": "#009E73",
    "order": "#56B4E9",
    "leaders": "#F0E442",
    "adversaries": "#D55E00",
    "other": "#D9D9D9",
    # arcs added by a repair: the one colour of the palette no set uses, drawn thick
    "added": "#000000",
}

#: Above this many nodes a drawing is unreadable, so the adjacency matrix is shown instead.
MATRIX_THRESHOLD = 200

#: Above this many arcs arrowheads are dropped: thousands of patches are slow and illegible.
ARROW_LIMIT = 6000

_RC: dict[str, Any] = {
    "svg.hashsalt": "robustcheck-report",  # fixed ids, so two SVG renders are identical
    "svg.fonttype": "path",  # glyphs as paths: the SVG needs no font on the reader's machine
    "font.size": 10,
    "path.simplify": True,
}

SET_ORDER = ("S1", "S2", "C", "S")


#: The most characters of a node label drawn in a figure, and of a title; the report's tables hold the
#: full text. matplotlib lays out every glyph of a text, so a 1 MB label took minutes to draw.
LABEL_CHARS = 24
TITLE_CHARS = 160


def shorten(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters, the cut marked by a trailing ``…``."""
    return text if len(text) <= limit else text[:max(0, limit - 1)] + "…"


def _plain(text: Any, limit: int = TITLE_CHARS) -> str:
    """Text drawn as it is: hidden characters made visible, ``$`` never starting matplotlib's mathtext,
    and at most ``limit`` characters (:func:`shorten`), so no text from a file can stall the drawing."""
    raw = text if isinstance(text, str) else printable(text)
    return shorten(printable(shorten(raw, limit)), limit).replace("$", r"\$")


def render(figure: Any) -> dict[str, bytes]:
    """PNG and SVG bytes of ``figure``, without dates or software stamps."""
    out = {}
    with matplotlib.rc_context(_RC):  # type: ignore[arg-type]
        for fmt, metadata in (("png", {"Software": None}),
                              ("svg", {"Date": None, "Creator": None})):
            buffer = io.BytesIO()
            figure.savefig(buffer, format=fmt, metadata=metadata, dpi=100, bbox_inches=None)
            out[fmt] = buffer.getvalue()
    return out


def _new_figure(width: float, height: float) -> Any:
    with matplotlib.rc_context(_RC):  # type: ignore[arg-type]
        return Figure(figsize=(width, height), layout=None)


def node_blocks(D: Digraph, roles: Mapping[str, Sequence[Hashable]]) -> list[tuple[str, list[int]]]:
    """Node indices grouped as contiguous blocks: each certificate set, the leaders, then the others."""
    seen: set[int] = set()
    blocks: list[tuple[str, list[int]]] = []
    for key in (*SET_ORDER, "leaders"):
        block = [D.index[label] for label in roles.get(key, ()) if D.index[label] not in seen]
        seen.update(block)
        if block:
            blocks.append((key, block))
    rest = [i for i in range(D.n) if i not in seen]
    if rest:
        blocks.append(("others", rest))
    return blocks


def node_order(D: Digraph, roles: Mapping[str, Sequence[Hashable]]) -> list[int]:
    """Node indices with each certificate set, then the leaders, as a contiguous block."""
    return [i for _, block in node_blocks(D, roles) for i in block]


def _layout(D: Digraph) -> tuple[list[tuple[float, float]], str]:
    """Node positions and the name of the layout used."""
    n = D.n
    if n == 1:
        return [(0.0, 0.0)], "single node"
    circ = recognise_circulant(D)
    if circ is not None:
        # Node t of the file order at angle 90° - 360°·t/n: agent 1 on top, then clockwise,
        # so the consecutive windows of Theorems 3 and 4 are arcs of the circle.
        positions = [(math.cos(math.pi / 2 - 2 * math.pi * t / n), math.sin(math.pi / 2 - 2 * math.pi * t / n))
                     for t in range(n)]
        sign = "" if circ.kind == "directed" else "±"
        return positions, f"circular layout: the circulant C_{n}({sign}1..{sign}{circ.k}) in file order"
    G = nx.Graph()
    G.add_nodes_from(range(n))
    G.add_edges_from((j, i) for i in range(n) for j in D.in_neighbors[i])
    # A fixed seed makes the layout, and so the figure, the same on every run.
    layout = nx.spring_layout(G, seed=7, iterations=100)
    return [(float(layout[i][0]), float(layout[i][1])) for i in range(n)], "spring layout (seed 7)"


def _node_role(i: int, D: Digraph, roles: Mapping[str, Sequence[Hashable]]) -> str:
    label = D.labels[i]
    for key in (*SET_ORDER, "order"):
        if label in roles.get(key, ()):
            return key
    return "other"


def graph_figure(D: Digraph, roles: Mapping[str, Sequence[Hashable]], *, adversaries: Sequence[Hashable] = (),
                 title: str = "", added: Sequence[tuple[Hashable, Hashable]] = ()) -> tuple[Any, str]:
    """The figure of D with its certificate sets (or its adjacency matrix above :data:`MATRIX_THRESHOLD`).

    ``added`` lists arcs ``(u, v)`` of D (by label) that a repair added; they
    are drawn in their own colour (:data:`ROLE_COLOURS` ``added``). Returns
    the figure and a one-line caption that says how to read it.
    """
    new = {(D.index[u], D.index[v]) for u, v in added}
    if D.n > MATRIX_THRESHOLD:
        return _matrix_figure(D, roles, adversaries, title, new)
    return _drawing(D, roles, adversaries, title, new)


def _drawing(D: Digraph, roles: Mapping[str, Sequence[Hashable]], adversaries: Sequence[Hashable],
             title: str, new: Collection[tuple[int, int]] = ()) -> tuple[Any, str]:
    n = D.n
    positions, layout_name = _layout(D)
    figure = _new_figure(7.5, 7.0)
    ax = figure.add_axes((0.02, 0.08, 0.96, 0.86))
    ax.set_axis_off()
    ax.set_aspect("equal")
    if title:
        figure.suptitle(_plain(title), fontsize=12)
    node_role = [_node_role(i, D, roles) for i in range(n)]
    counted, ordinary, repaired = _arc_groups(D, roles, new)
    arrows = D.directed and D.arc_count <= ARROW_LIMIT
    size = 260 if n <= 40 else (120 if n <= 100 else 50)
    scale = _Scale.of(positions, size)
    thin = 0.4 if D.arc_count > 800 else 0.8
    for arcs, colour_of, width, alpha, z in ((ordinary, lambda k: "#9A9A9A", thin, 0.45, 1),
                                            (counted, lambda k: ROLE_COLOURS[k], 1.6, 0.95, 2),
                                            (repaired, lambda k: ROLE_COLOURS["added"], 2.4, 1.0, 2.5)):
        if arcs:
            colours = [colour_of(key) for *_, key in arcs]
            _draw_arcs(ax, positions, arcs, colours, arrows, scale, width=width, alpha=alpha, zorder=z)
    leaders = set(roles.get("leaders", ()))
    bad = set(adversaries)
    _draw_nodes(ax, D, positions, node_role, leaders, bad, size)
    if n <= 100:
        font = 9 if n <= 40 else 6
        for i in range(n):
            ax.text(positions[i][0], positions[i][1], _plain(D.labels[i], LABEL_CHARS), ha="center", va="center",
                    fontsize=font, zorder=4)
    ax.set_xlim(*scale.xlim)
    ax.set_ylim(*scale.ylim)
    handles = _drawing_legend(roles, leaders, bad, counted, repaired)
    if handles:
        figure.legend(handles=handles, loc="lower center", ncol=min(len(handles), 3), frameon=False, fontsize=9)
    caption = (f"{layout_name}; " + ("arrows point from sender to receiver; " if arrows else "")
               + "coloured arcs enter a certificate set from outside it (the in-neighbours counted in the tables)"
               + ("; thick black arcs are the arcs the repair added" if repaired else "")
               + ("; leaders are squares" if leaders else "")
               + ("; red rings mark the agents that misbehaved in the replay" if bad else "") + ".")
    return figure, caption


_Arc = tuple[int, int, "str | None"]


def _arc_groups(D: Digraph, roles: Mapping[str, Sequence[Hashable]], new: Collection[tuple[int, int]]
                ) -> tuple[list[_Arc], list[_Arc], list[_Arc]]:
    """The arcs that count for a certificate (with the set's key), the ordinary ones, and those a repair added.

    An arc j -> i counts for a certificate when i is in a set and j is outside it:
    those are exactly the "in-neighbours outside the set" of the tables.
    """
    sets = {key: D.indices(roles[key]) for key in SET_ORDER if key in roles}
    counted: list[_Arc] = []
    ordinary: list[_Arc] = []
    repaired: list[_Arc] = []
    for j, i in D.arcs():
        if (j, i) in new:
            repaired.append((j, i, "added"))
            continue
        key = next((k for k, members in sets.items() if i in members and j not in members), None)
        (counted if key else ordinary).append((j, i, key))
    if not D.directed:
        # draw each undirected pair once, coloured if either direction counts
        seen: dict[tuple[int, int], _Arc] = {}
        for j, i, key in counted + ordinary:
            pair = (min(i, j), max(i, j))
            if pair not in seen or (seen[pair][2] is None and key):
                seen[pair] = (j, i, key)
        counted = [arc for arc in seen.values() if arc[2]]
        ordinary = [arc for arc in seen.values() if not arc[2]]
    return counted, ordinary, repaired


@dataclass(frozen=True)
class _Scale:
    """The drawing's limits, and the node radius and arrowhead size in data units."""

    xlim: tuple[float, float]
    ylim: tuple[float, float]
    radius: float
    head_length: float
    head_width: float

    @staticmethod
    def of(positions: Sequence[tuple[float, float]], size: float) -> _Scale:
        xs, ys = [p[0] for p in positions], [p[1] for p in positions]
        pad = 0.12 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
        xlim, ylim = (min(xs) - pad, max(xs) + pad), (min(ys) - pad, max(ys) + pad)
        # With an equal aspect the tighter of the two axes sets the scale; the axes are
        # 0.96 x 0.86 of a 7.5 x 7.0 inch figure, and a point is 1/72 inch.
        per_point = max((xlim[1] - xlim[0]) / (0.96 * 7.5), (ylim[1] - ylim[0]) / (0.86 * 7.0)) / 72
        radius = (math.sqrt(size) / 2 + 1.5) * per_point
        return _Scale(xlim, ylim, radius, 7 * per_point, 2.6 * per_point)


def _draw_arcs(ax: Any, positions: Sequence[tuple[float, float]], arcs: list[_Arc], colours: list[str], arrows: bool,
               scale: _Scale, *, width: float, alpha: float, zorder: float) -> None:
    """One group of arcs: plain segments, or (``arrows``) segments ending at the node's rim with a head."""
    if not arrows:
        ax.add_collection(LineCollection([(positions[j], positions[i]) for j, i, _ in arcs], colors=colours,
                                         linewidths=width, alpha=alpha, zorder=zorder))
        return
    # Arrows as one line collection and one polygon collection: thousands of
    # separate arrow patches would take seconds to render.
    radius, head_length, head_width = scale.radius, scale.head_length, scale.head_width
    segments, heads = [], []
    for j, i, _ in arcs:
        (x0, y0), (x1, y1) = positions[j], positions[i]
        length = math.hypot(x1 - x0, y1 - y0) or 1.0
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        tip = (x1 - ux * radius, y1 - uy * radius)
        base = (tip[0] - ux * head_length, tip[1] - uy * head_length)
        segments.append(((x0 + ux * radius, y0 + uy * radius), base))
        heads.append((tip, (base[0] - uy * head_width, base[1] + ux * head_width),
                      (base[0] + uy * head_width, base[1] - ux * head_width)))
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=width, alpha=alpha, zorder=zorder))
    ax.add_collection(PolyCollection(heads, facecolors=colours, edgecolors="none", alpha=alpha, zorder=zorder))


def _draw_nodes(ax: Any, D: Digraph, positions: Sequence[tuple[float, float]], node_role: list[str],
                leaders: set[Hashable], bad: set[Hashable], size: float) -> None:
    """Followers as circles, leaders as squares, filled by role; misbehaving agents ringed."""
    n = D.n
    for marker, chosen in (("o", [i for i in range(n) if D.labels[i] not in leaders]),
                           ("s", [i for i in range(n) if D.labels[i] in leaders])):
        if not chosen:
            continue
        fill = [ROLE_COLOURS["leaders"] if (D.labels[i] in leaders and node_role[i] == "other")
                else ROLE_COLOURS[node_role[i]] for i in chosen]
        edge = [ROLE_COLOURS["adversaries"] if D.labels[i] in bad else "#222222" for i in chosen]
        widths = [3.0 if D.labels[i] in bad else 0.8 for i in chosen]
        ax.scatter([positions[i][0] for i in chosen], [positions[i][1] for i in chosen], s=size, c=fill,
                   marker=marker, edgecolors=edge, linewidths=widths, zorder=3)


def _drawing_legend(roles: Mapping[str, Sequence[Hashable]], leaders: set[Hashable], bad: set[Hashable],
                    counted: list[_Arc], repaired: list[_Arc]) -> list[Any]:
    """The legend entries of a drawing: its sets, leaders, misbehaving agents and the kinds of arc drawn."""
    handles = []
    for key in (*SET_ORDER, "order"):
        if key in roles:
            name = "ordered non-leaders" if key == "order" else key
            handles.append(Line2D([], [], marker="o", linestyle="", markersize=10, markerfacecolor=ROLE_COLOURS[key],
                                  markeredgecolor="#222222", label=name))
    if leaders:
        handles.append(Line2D([], [], marker="s", linestyle="", markersize=10, markerfacecolor=ROLE_COLOURS["leaders"],
                              markeredgecolor="#222222", label="leader (square)"))
    if bad:
        handles.append(Line2D([], [], marker="o", linestyle="", markersize=10, markerfacecolor="white",
                              markeredgecolor=ROLE_COLOURS["adversaries"], markeredgewidth=3,
                              label="misbehaving in the replay (red ring)"))
    for key in SET_ORDER:
        if any(arc_key == key for *_, arc_key in counted):
            handles.append(Line2D([], [], color=ROLE_COLOURS[key], linewidth=1.6, label=f"arc into {key} from outside"))
    if repaired:
        handles.append(Line2D([], [], color=ROLE_COLOURS["added"], linewidth=2.4, label="arc added by the repair"))
    return handles


def _matrix_figure(D: Digraph, roles: Mapping[str, Sequence[Hashable]], adversaries: Sequence[Hashable],
                   title: str, new: Collection[tuple[int, int]] = ()) -> tuple[Any, str]:
    n = D.n
    order = node_order(D, roles)
    position = {node: p for p, node in enumerate(order)}
    sets = {key: D.indices(roles[key]) for key in (*SET_ORDER, "leaders") if key in roles}
    image = np.ones((n, n, 3))
    # With added arcs (black) the ordinary ones are lighter, so the new ones stand out.
    ordinary = to_rgb("#9A9A9A" if new else "#555555")
    # Tint the region "row in the set, column outside it": the arcs that a set's
    # outside in-neighbour counts are made of, so the reader sees where to look.
    for key, members in sets.items():
        if key == "leaders":
            continue
        pale = 1 - 0.18 * (1 - np.array(to_rgb(ROLE_COLOURS[key])))
        rows = [position[i] for i in members]
        columns = [position[j] for j in range(n) if j not in members]
        image[np.ix_(rows, columns)] = pale
    for j, i in D.arcs():
        found = next((k for k, members in sets.items() if k != "leaders" and i in members and j not in members), None)
        if (j, i) in new:
            found = "added"
        image[position[i], position[j]] = to_rgb(ROLE_COLOURS[found]) if found else ordinary
    figure = _new_figure(8.0, 8.0)
    ax = figure.add_axes((0.12, 0.10, 0.84, 0.82))
    if title:
        figure.suptitle(_plain(title), fontsize=12)
    ax.imshow(image, interpolation="nearest", aspect="equal")
    ax.set_xlim(-0.5 - 1.05 * 0.025 * n, n - 0.5)
    ax.set_ylim(n - 0.5, -0.5 - 1.05 * 0.025 * n)
    ticks, names, start = [], [], 0
    strip = 0.025 * n
    for key, block in node_blocks(D, roles):
        size = len(block)
        colour = ROLE_COLOURS.get(key, "#FFFFFF")
        # coloured strips beside the axes mark each block, however thin it is
        for corner, width, height in (((-0.5 - strip, start - 0.5), strip, size),
                                      ((start - 0.5, -0.5 - strip), size, strip)):
            ax.add_patch(Rectangle(corner, width, height, facecolor=colour, edgecolor="#222222", linewidth=0.4,
                                   clip_on=False))
        ticks.append(start + size / 2 - 0.5)
        names.append(f"{key} ({size})")
        if start:
            ax.axhline(start - 0.5, color="#000000", linewidth=0.6)
            ax.axvline(start - 0.5, color="#000000", linewidth=0.6)
        start += size
    ax.set_xticks(ticks, names, fontsize=8, rotation=30)
    ax.set_yticks(ticks, names, fontsize=8)
    ax.set_xlabel("sender j (column)")
    ax.set_ylabel("receiver i (row)")
    bad = [position[D.index[a]] for a in adversaries if a in D.index]
    if bad:
        # above the top strip, outside the axes, pointing down at the agent's column
        ax.scatter(bad, [-0.5 - 1.9 * strip] * len(bad), marker="v", color=ROLE_COLOURS["adversaries"], s=22,
                   clip_on=False)
    caption = (f"adjacency matrix ({n} nodes is too many to draw): a mark at row i, column j is the arc j -> i; "
               "nodes are reordered so that each set is a contiguous block, and coloured marks are in-neighbours "
               "outside the row's set" + ("; black marks are the arcs the repair added" if new else "")
               + ("; red triangles mark misbehaving agents of the replay" if bad else "") + ".")
    return figure, caption


@dataclass(frozen=True)
class LineStyle:
    """How one kind of agent's trajectory is drawn (a typed record, so matplotlib's typed
    keyword arguments are checked one by one instead of through a ``**dict``)."""

    color: str
    linestyle: Literal["-", "--", ":"]
    linewidth: float
    alpha: float
    zorder: float

    def recoloured(self, color: str) -> LineStyle:
        return replace(self, color=color)

    def handle(self, label: str) -> Any:
        """A legend entry drawn in this style."""
        return Line2D([], [], color=self.color, linestyle=self.linestyle, linewidth=self.linewidth,
                      alpha=self.alpha, zorder=self.zorder, label=label)


def trajectory_figure(replay: Mapping[str, Any], sets: Mapping[str, Sequence[Hashable]] | None = None
                      ) -> tuple[Any, str]:
    """Each agent's value over time from a replay's trajectory, with the reference x_r.

    Normal agents are thin solid lines (in their certificate set's colour
    when ``sets`` names one: S1, S2 or C), leaders dashed green, misbehaving
    agents dotted red, and x_r solid black (a step function).
    """
    trajectory = replay["trajectory"]
    steps = list(trajectory["steps"])
    agents = list(trajectory["agents"])
    values = trajectory["values"]
    roles = {str(k): v for k, v in (trajectory.get("roles") or {}).items()}
    in_set = {str(label): key for key in SET_ORDER for label in (sets or {}).get(key, ())}
    figure = _new_figure(8.0, 4.5)
    ax = figure.add_axes((0.09, 0.12, 0.88, 0.78))
    normal = LineStyle("#5A7FA8", "-", 0.9, 0.7, 2)
    styles = {"normal": normal,
              "leader": LineStyle("#009E73", "--", 1.2, 0.9, 3),
              "adversary": LineStyle("#D62728", ":", 1.6, 0.95, 4)}
    used_sets = []
    for column, agent in enumerate(agents):
        role = roles.get(str(agent), "normal")
        style = styles.get(role, normal)
        if role == "normal" and str(agent) in in_set:
            style = style.recoloured(ROLE_COLOURS[in_set[str(agent)]])
            if in_set[str(agent)] not in used_sets:
                used_sets.append(in_set[str(agent)])
        ax.plot(steps, [row[column] for row in values], color=style.color, linestyle=style.linestyle,
                linewidth=style.linewidth, alpha=style.alpha, zorder=style.zorder)
    reference = sorted((int(step), float(value)) for step, value in replay.get("reference") or [])
    if reference:
        last = max(steps[-1] if steps else 0, int(replay.get("steps") or 0))
        xs, ys = [], []
        for index, (step, value) in enumerate(reference):
            end = reference[index + 1][0] if index + 1 < len(reference) else last
            xs += [step, end]
            ys += [value, value]
        ax.plot(xs, ys, color="#000000", linewidth=2.0, zorder=5)
    ax.set_xlabel("step t")
    ax.set_ylabel("value x_i[t]")
    ax.grid(True, color="#E5E5E5", linewidth=0.6)
    handles = [normal.recoloured(ROLE_COLOURS[key]).handle(f"normal agent in {key}")
               for key in sorted(used_sets, key=SET_ORDER.index)]
    if any(role == "normal" and str(agent) not in in_set for agent, role in
           ((agent, roles.get(str(agent), "normal")) for agent in agents)):
        handles.append(normal.handle("normal agent"))
    if "leader" in roles.values():
        handles.append(styles["leader"].handle("leader"))
    if "adversary" in roles.values():
        handles.append(styles["adversary"].handle("misbehaving agent"))
    if reference:
        handles.append(Line2D([], [], color="#000000", linewidth=2.0, label="reference x_r"))
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    # The attack's description can be long; the report's table holds it in full.
    figure.suptitle(_plain(f"W-MSR replay with F = {replay.get('F', '?')}: every agent's value over time"),
                    fontsize=11)
    caption = ("values of every agent at each recorded step: normal agents solid (coloured by their certificate "
               "set), leaders dashed green, misbehaving agents dotted red, the reference x_r solid black.")
    return figure, caption
