"""Pictures of a flight: --render PNG, --animate GIF, --gui (and --trace's records).

Matplotlib draws with y up as in the simulator (its vertical axis shows the simulator's y),
on equally scaled axes (a sphere looks round). Pictures show trial 0 of the call, titled
with the controller, the map, the trial's seed and its fitness (on recon its coverage),
with a legend of what is drawn and nothing else; the GIF is 840 px wide, its clock in time
units. Every file is made in memory and written atomically
by the caller.
"""

from __future__ import annotations

import io
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from primitives.png import png_bytes
from simulator.colours import (
    LEFT_COLOURS,
    ROLE_FLYING,
    ROLE_TRAILS,
    role_colour,
    vehicle_colours,
)
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.inputs import State
from simulator.maps import WorldMap
from simulator.output import trace_bytes

MAX_FRAMES = 60
GIF_SIZE = (8.4, 7.2)  # inches at 100 dpi: 840 × 720 pixels
FRAME_MS = 100


class Trace:
    """Watches a flight (``run_trials(..., watcher=trace)``): a copy of the state after every
    step (memory: steps × K × n × 8 numbers)."""

    def __init__(self) -> None:
        self.steps: list[int] = []
        self.pos: list[np.ndarray] = []
        self.vel: list[np.ndarray] = []
        self.alive: list[np.ndarray] = []
        self.reached: list[np.ndarray] = []
        self.steering: list[dict] = []  # a steered flight's commands (simulator.steering)
        # recon: the step after which each trial saw each cell (-1: not yet), (K, cells);
        # a step's picture needs what was seen by then, not only at the end
        self.seen_step: np.ndarray | None = None

    def __call__(self, step: int, state: State) -> None:
        self.steps.append(step)
        self.pos.append(state.pos.copy())
        self.vel.append(state.vel.copy())
        self.alive.append(state.alive.copy())
        self.reached.append(state.reached.copy())
        if state.seen.shape[1]:
            if self.seen_step is None:
                self.seen_step = np.full(state.seen.shape, -1, np.int64)
            self.seen_step[state.seen & (self.seen_step < 0)] = step

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "step": np.array(self.steps),
            "position": np.array(self.pos),  # (steps + 1, K, n, 3)
            "velocity": np.array(self.vel),
            "alive": np.array(self.alive),  # (steps + 1, K, n)
            "reached": np.array(self.reached),  # targets reached so far
            **({"steering": _steering_rows(self.steering)} if self.steering else {}),
            **({"seen_step": self.seen_step} if self.seen_step is not None else {}),
        }


def _steering_rows(steers: list[dict]) -> np.ndarray:
    """(commands, 6): the step after which each took effect, 0 move or 1 append, the
    target, and its point."""
    actions = {"move": 0, "append": 1}
    return np.array(
        [[s["step"], actions[s["action"]], s["target"], *s["position"]] for s in steers], float
    )


def pictures(
    trace: dict, world: WorldMap, config: SimConfig, obj: dict, options: dict
) -> list[tuple[str, bytes]]:
    """The files asked for (--trace, --render, --animate) as (path, contents), in order."""
    title = _title(obj)
    files = []
    if options.get("trace"):
        files.append((options["trace"], trace_bytes(options["trace"], trace, config)))
    roles = config.vehicle_roles() if config.roles else None
    fates = obj["trials"][0].get("fates") if obj.get("trials") else None
    if options.get("png"):
        files.append((options["png"], render_png(trace, world, title, roles, fates)))
    if options.get("gif"):
        files.append((options["gif"], animate_gif(trace, world, config, title, roles, fates)))
    return files


def _title(obj: dict) -> str:
    """``controller on map: trial seed S, fitness F`` (a path shown by its last part), and
    on a recon mission ``, coverage C%``: what the mission is about."""
    trial, name = obj["trials"][0], Path(obj["controller"]).name or obj["controller"]
    where = f"{name} on {obj['map']['name']}"
    title = f"{where}: trial seed {trial['seed']}, fitness {trial['fitness']:,.1f}"
    if trial.get("coverage") is not None:
        title += f", coverage {100 * trial['coverage']:.1f}%"
    return title


# One colour per meaning, in every picture: trails never take the markers' colours. A
# vehicle's, by its role (a guard mission's team), is simulator.colours' rule, which the
# live window (simulator.scene) follows too.
TRAIL, FLYING = ROLE_TRAILS[0], ROLE_FLYING[0]  # a swarm of one program: role 0's
CRASHED, TARGET, OUTSIDE = "red", "orange", "purple"
REGION = "slateblue"  # the recon region's outline and its cells: filled once seen, else hollow
MARGIN = 0.25  # of the map's extent, on each side, around the map (at least MIN_MARGIN)
MIN_MARGIN = 5.0


def view_box(world: WorldMap, start_side: float = 6.0) -> tuple[np.ndarray, np.ndarray]:
    """The cube a picture shows: the map (start cube, targets, obstacles, the ground's top)
    with a margin; vehicles that fly out of it are drawn at its edge (``inside_view``), so
    one that flies off to 200 does not squeeze the map into a few pixels."""
    half_start = start_side / 2
    points = [world.start - half_start, world.start + half_start, *world.targets]
    points += [*world.box_min[1:], *world.box_max[1:], *_mission_points(world)]
    for centre, radius in zip(world.sphere_center, world.sphere_radius, strict=True):
        points += [centre - radius, centre + radius]
    cloud = np.array(points)
    lo, hi = cloud.min(axis=0), cloud.max(axis=0)
    lo[1] = min(lo[1], world.box_max[0, 1])  # the ground's top
    margin = max(MARGIN * float((hi - lo).max()), MIN_MARGIN)
    lo, hi = lo - margin, hi + margin
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2  # a cube: every axis the same scale
    return centre - half, centre + half


def target_paths(world: WorldMap, samples: int = 400) -> list[np.ndarray]:
    """Each moving target's positions over the map's time (samples, 3), by the kernel's rule."""
    from simulator.inputs import build_targets
    from simulator.kernels.mission import target_points

    if not world.mission.moving:
        return []
    targets = build_targets(world.mission, 1.0)
    times = np.linspace(0.0, world.time, samples)
    path = np.array([target_points(targets, float(t)) for t in times])  # (samples, G, 3)
    moving = [g for g, t in enumerate(world.mission.targets) if t.shape != "point"]
    return [path[:, g] for g in moving]


def _mission_points(world: WorldMap) -> list[np.ndarray]:
    """What of the mission a picture must show: the moving targets' paths, the recon region."""
    region = world.mission.region
    points = [p for path in target_paths(world) for p in (path.min(axis=0), path.max(axis=0))]
    if region is not None:
        points += [np.array(region.low), np.array(region.high)]
    return points


def _mission(ax: Any, world: WorldMap) -> None:
    """The moving targets' paths (dashed) and the recon region's outline at its cells'
    lowest height (the cells: :class:`_Cells`)."""
    for path in target_paths(world):
        ax.plot(path[:, 0], path[:, 2], path[:, 1], "--", color=TARGET, linewidth=1.5)
    region = world.mission.region
    if region is None:
        return
    (x0, _, z0), (x1, _, z1) = region.low, region.high
    y = float(region.centres()[:, 1].min())
    xs, zs = [x0, x1, x1, x0, x0], [z0, z0, z1, z1, z0]
    ax.plot(xs, zs, [y] * 5, color=REGION, linewidth=1.0)


class _Cells:
    """A recon region's cells at their centres: seen filled, unseen hollow (``show``)."""

    def __init__(self, ax: Any, world: WorldMap) -> None:
        region = world.mission.region
        self.centres = region.centres()[:, [0, 2, 1]] if region else np.zeros((0, 3))
        self.seen = ax.scatter([], [], [], s=6, color=REGION, alpha=0.6)
        self.unseen = ax.scatter([], [], [], s=6, facecolors="none", edgecolors=REGION)

    def show(self, seen: np.ndarray) -> tuple[int, int]:
        """Draw ``seen`` (cells,) bool; the numbers of cells seen and unseen."""
        self.seen._offsets3d = tuple(self.centres[seen].T)
        self.unseen._offsets3d = tuple(self.centres[~seen].T)
        return int(seen.sum()), int((~seen).sum())


def seen_by(trace: dict, record: int) -> np.ndarray:
    """Trial 0's cells seen by the trace's ``record``-th state (none without a region)."""
    if "seen_step" not in trace:
        return np.zeros(0, bool)
    return (trace["seen_step"][0] >= 0) & (trace["seen_step"][0] <= trace["step"][record])


def inside_view(pos: np.ndarray, box: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Positions clipped into the view: one outside it is shown at the edge it crossed."""
    return np.clip(pos, box[0], box[1])


def _axes(
    world: WorldMap, pos: np.ndarray, size: tuple[float, float] = (8, 7.2)
) -> tuple[Figure, Any]:
    fig = Figure(figsize=size, dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    ax.computed_zorder = False  # drawn in the order given: labels last, above the trails
    lo, hi = view_box(world)
    ground_top = world.box_max[0, 1]
    gx, gz = np.meshgrid([lo[0], hi[0]], [lo[2], hi[2]])
    if lo[1] <= ground_top:
        ax.plot_surface(gx, gz, np.full_like(gx, ground_top), color="olivedrab", alpha=0.3)
    _obstacles(ax, world)
    _mission(ax, world)
    for t in world.targets:
        ax.scatter(t[0], t[2], t[1], s=300, color=TARGET, alpha=0.5)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[2], hi[2]), zlim=(lo[1], hi[1]))
    ax.set_box_aspect((1, 1, 1))
    ax.set(xlabel="x", ylabel="z", zlabel="y (up)")
    return fig, ax


def _target_labels(ax: Any, world: WorldMap) -> None:
    """Each target's number, above what is drawn before it (call it last)."""
    for number, t in enumerate(world.targets, start=1):
        ax.text(
            t[0], t[2], t[1] + 1.5, str(number), color="darkorange", fontsize=12, zorder=20,
            bbox={"facecolor": "white", "alpha": 0.7, "edgecolor": "none", "pad": 1},
        )  # fmt: skip


def _obstacles(ax: Any, world: WorldMap) -> None:
    """The map's boxes and spheres (the ground aside), grey; axes are (x, z, y up)."""
    for lo, hi in zip(world.box_min[1:], world.box_max[1:], strict=True):
        size = hi - lo
        ax.bar3d(lo[0], lo[2], lo[1], size[0], size[2], size[1], color="grey", alpha=0.35)
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    for c, r in zip(world.sphere_center, world.sphere_radius, strict=True):
        x, z, y = (
            c[0] + r * np.cos(u) * np.sin(v),
            c[2] + r * np.sin(u) * np.sin(v),
            c[1] + r * np.cos(v),
        )
        ax.plot_surface(x, z, y, color="grey", alpha=0.35)


@dataclass(frozen=True)
class Counts:
    """What a picture's legend counts: ``flying`` the flying vehicles (of a swarm of roles,
    those of each role), the recon cells seen and unseen, a guard mission's strikes and
    interceptions."""

    crashed: int
    flying: int | list[int]
    outside: int = 0
    seen: int = 0
    unseen: int = 0
    struck: int = 0
    intercepted: int = 0


# a guard mission's raiders that left the world (simulator.fitness's fates): marker, colour
LEFT = {
    kind: (marker, LEFT_COLOURS[kind]) for kind, marker in (("struck", "*"), ("intercepted", "D"))
}
TEAM_NAMES = ("raiders", "guards")  # a guard mission's roles 0 and 1


@dataclass(frozen=True)
class Ends:
    """How each vehicle stands at a record: flying (a retired guard too: it flew to the
    trial's end), crashed, or gone by a strike or an interception."""

    flying: np.ndarray
    crashed: np.ndarray
    left: dict[str, np.ndarray]


def ends_of(alive: np.ndarray, fates: list[str] | None) -> Ends:
    """``alive`` (n,) at a record, read with the trial's ``fates`` (None: every vehicle not
    flying crashed)."""
    if fates is None:
        return Ends(alive, ~alive, {})
    fate = np.asarray(fates)
    gone = ~alive
    left = {kind: gone & (fate == kind) for kind in LEFT}
    return Ends(alive | (gone & (fate == "flying")), gone & (fate == "crashed"), left)


def _legend(ax: Any, world: WorldMap, counts: Counts, flying_marker: str) -> None:
    handles = legend_handles(world, counts, flying_marker)
    ax.legend(handles=handles, loc="upper left", fontsize="small")


def legend_handles(world: WorldMap, counts: Counts, flying_marker: str) -> list[Line2D]:
    """An entry for each thing the picture draws, and only for those: the vehicles, and
    what of the map is there (targets, their paths, a recon region and its cells)."""
    flying = counts.flying if isinstance(counts.flying, list) else [counts.flying]
    names = ["flying"] if len(flying) == 1 else [f"role {k}, flying" for k in range(len(flying))]
    if world.mission.kind == "guard":
        names = [f"{TEAM_NAMES[k]}, flying" for k in range(len(flying))]
    handles = [
        _entry(f"{name} ({count})", color=role_colour(ROLE_FLYING, k), marker=flying_marker)
        for k, (name, count) in enumerate(zip(names, flying, strict=True))
    ]
    handles.append(_entry(f"crashed ({counts.crashed})", color=CRASHED, marker="x"))
    for kind, count in (("struck", counts.struck), ("intercepted", counts.intercepted)):
        if count:
            marker, colour = LEFT[kind]
            handles.append(_entry(f"{kind} ({count})", color=colour, marker=marker))
    if len(world.targets):
        handles.append(_entry("target", color=TARGET, marker="o", alpha=0.5))
    if target_paths(world):
        handles.append(_entry("target's path", color=TARGET, linestyle="--"))
    if world.mission.region is not None:
        handles.append(_entry("recon region", color=REGION, linestyle="-"))
    if counts.seen:
        handles.append(_entry(f"cells seen ({counts.seen})", color=REGION, marker="o"))
    if counts.unseen:
        label = f"cells unseen ({counts.unseen})"
        handles.append(_entry(label, color=REGION, marker="o", markerfacecolor="none"))
    if counts.outside:
        label = f"outside the view, at its edge ({counts.outside})"
        handles.append(_entry(label, color=OUTSIDE, marker="s"))
    return handles


def _entry(label: str, **given: Any) -> Line2D:
    """A legend entry: a marker alone, unless ``given`` has a linestyle."""
    style: dict[str, Any] = {"linestyle": "", **given}
    return Line2D([], [], label=label, **style)


def _by_role(alive: np.ndarray, roles: np.ndarray | None) -> int | list[int]:
    """The flying vehicles, or of a swarm of roles the flying vehicles of each role."""
    if roles is None:
        return int(alive.sum())
    return [int(alive[roles == k].sum()) for k in range(int(roles.max()) + 1)]


def _outside(pos: np.ndarray, shown: np.ndarray) -> np.ndarray:
    return (pos != shown).any(axis=-1)


def render_png(
    trace: dict,
    world: WorldMap,
    title: str,
    roles: np.ndarray | None = None,
    fates: list[str] | None = None,
) -> bytes:
    """:func:`png_figure` as a PNG file's bytes."""
    return png_bytes(png_figure(trace, world, title, roles, fates))  # whatever the name ends with


def png_figure(
    trace: dict,
    world: WorldMap,
    title: str,
    roles: np.ndarray | None = None,
    fates: list[str] | None = None,
) -> Figure:
    """Every vehicle's trail, crash points as red ×, survivors as arrows along their heading;
    a vehicle outside the view is drawn at its edge and counted; a recon region's cells
    seen by the end filled. ``roles``: each vehicle's role, its trail and arrow coloured by
    it (None: one program, one colour); ``fates`` (a guard mission's): strikes and
    interceptions marked where they happened, retired guards as survivors."""
    pos, alive, vel = trace["position"][:, 0], trace["alive"][:, 0], trace["velocity"][-1, 0]
    fig, ax = _axes(world, pos)
    seen, unseen = _Cells(ax, world).show(seen_by(trace, -1))
    shown = inside_view(pos, view_box(world))
    role = np.zeros(pos.shape[1], int) if roles is None else roles
    for v in range(pos.shape[1]):
        last = int(alive[:, v].sum())  # alive until this record, then frozen
        path = shown[: last + 1, v]
        colour = role_colour(ROLE_TRAILS, int(role[v]))
        ax.plot(path[:, 0], path[:, 2], path[:, 1], lw=0.7, color=colour, alpha=0.6)
    ends, end, away = ends_of(alive[-1], fates), shown[-1], _outside(pos[-1], shown[-1])
    ax.scatter(*end[ends.crashed & ~away][:, [0, 2, 1]].T, marker="x", color=CRASHED, s=40)
    for kind, gone in ends.left.items():
        marker, colour = LEFT[kind]
        ax.scatter(*end[gone & ~away][:, [0, 2, 1]].T, marker=marker, color=colour, s=60)
    for k in np.unique(role):
        live = ends.flying & ~away & (role == k)
        length = np.linalg.norm(vel[live], axis=1, keepdims=True)
        head = vel[live] / np.where(length > 0, length, 1.0)  # a retired guard may stand
        colour = role_colour(ROLE_FLYING, int(k))
        ax.quiver(*end[live][:, [0, 2, 1]].T, *head[:, [0, 2, 1]].T, length=1.5, color=colour)
    ax.scatter(*end[away][:, [0, 2, 1]].T, marker="s", color=OUTSIDE, s=30)
    counts = Counts(int(ends.crashed.sum()), _by_role(ends.flying, roles), int(away.sum()),
                    seen, unseen, *_left_counts(ends))  # fmt: skip
    _legend(ax, world, counts, ">")
    _target_labels(ax, world)
    ax.set_title(title, fontsize="medium")
    return fig


def _left_counts(ends: Ends) -> tuple[int, int]:
    return tuple(int(ends.left[k].sum()) if k in ends.left else 0 for k in LEFT)  # type: ignore[return-value]


def animate_gif(
    trace: dict,
    world: WorldMap,
    config: SimConfig,
    title: str,
    roles: np.ndarray | None = None,
    fates: list[str] | None = None,
) -> bytes:
    """Up to MAX_FRAMES frames of the flight: flying vehicles as dots (coloured by their
    role, ``roles``), crashes as red ×, a guard mission's strikes and interceptions
    (``fates``) where they happened."""
    from PIL import Image  # matplotlib's own dependency

    pos, alive = trace["position"][:, 0], trace["alive"][:, 0]
    frames = np.unique(np.linspace(0, len(pos) - 1, MAX_FRAMES).astype(int))
    fig, ax = _axes(world, pos, GIF_SIZE)
    shown = inside_view(pos, view_box(world))
    cells = _Cells(ax, world)  # below the vehicles
    dots = ax.scatter([], [], [], s=12, color=FLYING)
    crosses = ax.scatter([], [], [], marker="x", s=40, color=CRASHED)
    edges = ax.scatter([], [], [], marker="s", s=20, color=OUTSIDE)
    left = {kind: ax.scatter([], [], [], marker=m, s=50, color=c) for kind, (m, c) in LEFT.items()}
    _target_labels(ax, world)
    images = []
    for frame in frames:
        away, ends = _outside(pos[frame], shown[frame]), ends_of(alive[frame], fates)
        here = shown[frame][ends.flying & ~away]
        gone = shown[frame][ends.crashed & ~away]
        out = shown[frame][away]
        dots._offsets3d = (here[:, 0], here[:, 2], here[:, 1])
        if roles is not None:
            flying_roles = roles[ends.flying & ~away]
            dots.set_color(vehicle_colours(flying_roles))
        crosses._offsets3d = (gone[:, 0], gone[:, 2], gone[:, 1])
        for kind, marks in left.items():
            there = shown[frame][ends.left.get(kind, np.zeros_like(away)) & ~away]
            marks._offsets3d = (there[:, 0], there[:, 2], there[:, 1])
        edges._offsets3d = (out[:, 0], out[:, 2], out[:, 1])
        ax.set_title(frame_title(title, int(trace["step"][frame]), config.dt), fontsize="medium")
        seen, unseen = cells.show(seen_by(trace, frame))
        counts = Counts(int(ends.crashed.sum()), _by_role(ends.flying, roles),
                        int(away.sum()), seen, unseen, *_left_counts(ends))  # fmt: skip
        _legend(ax, world, counts, "o")
        fig.canvas.draw()
        rgba = fig.canvas.buffer_rgba()  # type: ignore[attr-defined]  # an Agg canvas
        images.append(Image.fromarray(np.asarray(rgba)[..., :3]))
    buffer = io.BytesIO()
    extra: tuple[str, ...] = ROLE_FLYING[1:] if roles is not None else ()
    extra += tuple(colour for _, colour in LEFT.values()) if fates is not None else ()
    first, *rest = [_paletted(image, extra) for image in images]
    first.save(buffer, format="GIF", save_all=True, append_images=rest, duration=FRAME_MS, loop=0)
    return buffer.getvalue()


def _paletted(image: Any, extra: tuple[str, ...] = ()) -> Any:
    """A frame in 255 colours that keep the markers' own: the markers' colours (and
    ``extra``: the roles' others) first, then the frame's adaptive palette (which merged
    the few red pixels into the targets' orange)."""
    from PIL import Image, ImageColor

    named = ("red", FLYING, "orange", "purple", "white", "black", *extra)
    marks = [ImageColor.getrgb(c) for c in named]
    adaptive = image.convert("P", palette=Image.Palette.ADAPTIVE, colors=255 - len(marks))
    colours = [c for rgb in marks for c in rgb] + adaptive.getpalette()[: 3 * (255 - len(marks))]
    palette = Image.new("P", (1, 1))
    palette.putpalette(colours)
    return image.quantize(palette=palette, dither=Image.Dither.NONE)


def frame_title(title: str, step: int, dt: float) -> str:
    """A GIF frame's title: the picture's, and the clock in time units (not steps)."""
    return f"{title}\nt = {step * dt:.1f}"


# DISPLAY as Xlib reads it: [protocol/][host]:N[.S]
_DISPLAY = re.compile(r"(?P<host>.*):(?P<number>\d+)(?:\.\d+)?")


def check_display() -> None:
    """A SimulationError unless DISPLAY names an X server that answers: pybullet's window
    would otherwise end the process itself, with its banner and no message of ours."""
    display = os.environ.get("DISPLAY")
    if not display:
        raise SimulationError("--gui: expected a display (DISPLAY is not set); try --render")
    named = _DISPLAY.fullmatch(display)
    if named is None:
        raise SimulationError(
            f"--gui: cannot open the display {display!r}: expected DISPLAY as "
            "[host]:N[.S] (:0, localhost:10.0); try --render"
        )
    if not _x_server_answers(named["host"], int(named["number"])):
        raise SimulationError(
            f"--gui: cannot open the display {display!r}: expected an X server there, but "
            "none answers; try --render"
        )


def _x_server_answers(host: str, number: int) -> bool:
    """Whether the X server ``number`` of ``host`` (``unix``, ``tcp/name`` ...; empty for
    this machine's socket) takes a connection."""
    import socket

    if host.startswith("/"):
        return True  # a socket's path (XQuartz's launchd): let pybullet try it
    protocol, _, name = host.rpartition("/")
    try:
        if name in ("", "unix") or protocol == "unix":
            with socket.socket(socket.AF_UNIX) as sock:
                sock.settimeout(2)
                sock.connect(f"/tmp/.X11-unix/X{number}")
        else:
            socket.create_connection((name.strip("[]"), 6000 + number), timeout=2).close()
    except (OSError, OverflowError):  # OverflowError: a number beyond the TCP ports
        return False
    return True
