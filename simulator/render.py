"""Pictures of a flight: --render PNG, --animate GIF, --gui (and --trace's records).

Matplotlib draws with y up as in the simulator (its vertical axis shows the simulator's y),
on equally scaled axes (a sphere looks round). Pictures show trial 0 of the call, titled
with the controller, the map, the trial's seed and its fitness, with a legend; the GIF is
840 px wide, its clock in time units. Every file is made in memory and written atomically
by the caller.
"""

from __future__ import annotations

import io
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.inputs import State
from simulator.maps import WorldMap
from simulator.output import trace_bytes

MAX_FRAMES = 60
GIF_SIZE = (8.4, 7.2)  # inches at 100 dpi: 840 × 720 pixels
FRAME_MS = 100
GUI_STRIDE = 4  # the GUI shows every 4th step, at real time
PNG_METADATA = {"Software": None}


class Trace:
    """Watches a flight (``run_trials(..., watcher=trace)``): a copy of the state after every
    step (memory: steps × K × n × 8 numbers)."""

    def __init__(self) -> None:
        self.steps: list[int] = []
        self.pos: list[np.ndarray] = []
        self.vel: list[np.ndarray] = []
        self.alive: list[np.ndarray] = []
        self.reached: list[np.ndarray] = []

    def __call__(self, step: int, state: State) -> None:
        self.steps.append(step)
        self.pos.append(state.pos.copy())
        self.vel.append(state.vel.copy())
        self.alive.append(state.alive.copy())
        self.reached.append(state.reached.copy())

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "step": np.array(self.steps),
            "position": np.array(self.pos),  # (steps + 1, K, n, 3)
            "velocity": np.array(self.vel),
            "alive": np.array(self.alive),  # (steps + 1, K, n)
            "reached": np.array(self.reached),  # targets reached so far
        }


def pictures(
    trace: dict, world: WorldMap, config: SimConfig, obj: dict, options: dict
) -> list[tuple[str, bytes]]:
    """The files asked for (--trace, --render, --animate) as (path, contents), in order."""
    title = _title(obj)
    files = []
    if options.get("trace"):
        files.append((options["trace"], trace_bytes(options["trace"], trace, config)))
    if options.get("png"):
        files.append((options["png"], render_png(trace, world, title)))
    if options.get("gif"):
        files.append((options["gif"], animate_gif(trace, world, config, title)))
    return files


def _title(obj: dict) -> str:
    """``controller on map: trial seed S, fitness F`` (a path shown by its last part)."""
    trial, name = obj["trials"][0], Path(obj["controller"]).name or obj["controller"]
    where = f"{name} on {obj['map']['name']}"
    return f"{where}: trial seed {trial['seed']}, fitness {trial['fitness']:,.1f}"


def _axes(
    world: WorldMap, pos: np.ndarray, size: tuple[float, float] = (8, 7.2)
) -> tuple[Figure, Any]:
    fig = Figure(figsize=size, dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    points = np.vstack([pos.reshape(-1, 3), world.targets, world.start])
    lo, hi = points.min(axis=0) - 3, points.max(axis=0) + 3
    ground_top = world.box_max[0, 1]
    lo[1] = min(lo[1], ground_top)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2  # a cube: every axis the same scale
    lo, hi = centre - half, centre + half
    gx, gz = np.meshgrid([lo[0], hi[0]], [lo[2], hi[2]])
    if lo[1] <= ground_top:
        ax.plot_surface(gx, gz, np.full_like(gx, ground_top), color="olivedrab", alpha=0.3)
    _obstacles(ax, world)
    for number, t in enumerate(world.targets, start=1):
        ax.scatter(t[0], t[2], t[1], s=300, color="orange", alpha=0.5)
        ax.text(t[0], t[2], t[1] + 1.5, str(number), color="darkorange", fontsize=12)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[2], hi[2]), zlim=(lo[1], hi[1]))
    ax.set_box_aspect((1, 1, 1))
    ax.set(xlabel="x", ylabel="z", zlabel="y (up)")
    return fig, ax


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


def _legend(ax: Any, crashed: int, flying: int, flying_marker: str) -> None:
    handles = [
        Line2D(
            [], [], color="navy", marker=flying_marker, linestyle="", label=f"flying ({flying})"
        ),
        Line2D([], [], color="red", marker="x", linestyle="", label=f"crashed ({crashed})"),
        Line2D([], [], color="orange", marker="o", alpha=0.5, linestyle="", label="target"),
    ]
    ax.legend(handles=handles, loc="upper left", fontsize="small")


def render_png(trace: dict, world: WorldMap, title: str) -> bytes:
    """Every vehicle's trail, crash points as red ×, survivors as arrows along their heading."""
    pos, alive, vel = trace["position"][:, 0], trace["alive"][:, 0], trace["velocity"][-1, 0]
    fig, ax = _axes(world, pos)
    for v in range(pos.shape[1]):
        last = int(alive[:, v].sum())  # alive until this record, then frozen
        ax.plot(pos[: last + 1, v, 0], pos[: last + 1, v, 2], pos[: last + 1, v, 1], lw=0.7)
    dead = ~alive[-1]
    end = pos[-1]
    ax.scatter(end[dead, 0], end[dead, 2], end[dead, 1], marker="x", color="red", s=40)
    live = ~dead
    head = vel[live] / np.linalg.norm(vel[live], axis=1, keepdims=True)
    ax.quiver(*end[live][:, [0, 2, 1]].T, *head[:, [0, 2, 1]].T, length=1.5, color="navy")
    _legend(ax, int(dead.sum()), int(live.sum()), ">")
    ax.set_title(title, fontsize="medium")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata=PNG_METADATA)  # whatever the name ends with
    return buffer.getvalue()


def animate_gif(trace: dict, world: WorldMap, config: SimConfig, title: str) -> bytes:
    """Up to MAX_FRAMES frames of the flight: flying vehicles as dots, crashes as red ×."""
    from PIL import Image  # matplotlib's own dependency

    pos, alive = trace["position"][:, 0], trace["alive"][:, 0]
    frames = np.unique(np.linspace(0, len(pos) - 1, MAX_FRAMES).astype(int))
    fig, ax = _axes(world, pos, GIF_SIZE)
    dots = ax.scatter([], [], [], s=12, color="navy")
    crosses = ax.scatter([], [], [], marker="x", s=40, color="red")
    images = []
    for frame in frames:
        here, gone = pos[frame][alive[frame]], pos[frame][~alive[frame]]
        dots._offsets3d = (here[:, 0], here[:, 2], here[:, 1])
        crosses._offsets3d = (gone[:, 0], gone[:, 2], gone[:, 1])
        ax.set_title(frame_title(title, int(trace["step"][frame]), config.dt), fontsize="medium")
        _legend(ax, len(gone), len(here), "o")
        fig.canvas.draw()
        rgba = fig.canvas.buffer_rgba()  # type: ignore[attr-defined]  # an Agg canvas
        images.append(Image.fromarray(np.asarray(rgba)[..., :3]))
    buffer = io.BytesIO()
    palette = Image.Palette.ADAPTIVE  # per frame, so the few red and navy pixels keep their hue
    first, *rest = [image.convert("P", palette=palette, colors=255) for image in images]
    first.save(buffer, format="GIF", save_all=True, append_images=rest, duration=FRAME_MS, loop=0)
    return buffer.getvalue()


def frame_title(title: str, step: int, dt: float) -> str:
    """A GIF frame's title: the picture's, and the clock in time units (not steps)."""
    return f"{title}\nt = {step * dt:.1f}"


def check_display() -> None:
    if not os.environ.get("DISPLAY"):
        raise SimulationError("--gui: expected a display (DISPLAY is not set); try --render")


def show_gui(trace: dict, world: WorldMap, config: SimConfig) -> None:
    check_display()
    from simulator.scene import PybulletScene

    scene = PybulletScene(world, config, gui=True, vehicles=trace["alive"].shape[2])
    try:
        for frame in range(0, len(trace["step"]), GUI_STRIDE):
            scene.place_cones(
                trace["position"][frame, 0], trace["velocity"][frame, 0], trace["alive"][frame, 0]
            )
            time.sleep(GUI_STRIDE * config.dt)
    finally:
        scene.close()
