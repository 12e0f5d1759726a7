"""Pictures and records of a flight: --render PNG, --animate GIF, --trace file, --gui.

Matplotlib draws with y up as in the simulator (its vertical axis shows the simulator's y).
Pictures show trial 0 of the call; the trace holds every trial.
"""

from __future__ import annotations

import io
import os
import tempfile
import time

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.maps import WorldMap

MAX_FRAMES = 60
GUI_STRIDE = 4  # the GUI shows every 4th step, at real time


class Trace:
    """Watches a flight (``run_trials(..., watcher=trace)``): a copy of the state after every
    step (memory: steps × K × n × 8 numbers)."""

    def __init__(self) -> None:
        self.steps, self.pos, self.vel, self.alive, self.reached = [], [], [], [], []

    def __call__(self, step: int, state) -> None:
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
    """The files asked for (--trace, --render, --animate) as (path, contents), in order;
    the caller writes them atomically."""
    files = []
    if options.get("trace"):
        files.append((options["trace"], trace_bytes(options["trace"], trace, config)))
    if options.get("png"):
        files.append((options["png"], render_png(trace, world)))
    if options.get("gif"):
        files.append((options["gif"], animate_gif(trace, world)))
    return files


def trace_bytes(path: str, trace: dict, config: SimConfig) -> bytes:
    """``.csv``: one row per vehicle per step; anything else: numpy .npz arrays."""
    times = trace["step"] * config.dt
    if str(path).endswith(".csv"):
        return _csv(trace, times).encode()
    buffer = io.BytesIO()
    np.savez_compressed(buffer, time=times, **trace)
    return buffer.getvalue()


def _csv(trace: dict, times: np.ndarray) -> str:
    s, k, n = trace["alive"].shape
    grid = np.indices((s, k, n)).reshape(3, -1).T
    cols = [
        grid[:, 0],
        times[grid[:, 0]],
        grid[:, 1],
        grid[:, 2],
        *trace["position"].reshape(-1, 3).T,
        *trace["velocity"].reshape(-1, 3).T,
        trace["alive"].reshape(-1),
        trace["reached"].reshape(-1),
    ]
    header = "step,time,trial,vehicle,x,y,z,vx,vy,vz,alive,reached"
    text = io.StringIO()
    np.savetxt(text, np.column_stack(cols), delimiter=",", header=header, comments="", fmt="%.10g")
    return text.getvalue()


def _axes(world: WorldMap, pos: np.ndarray):
    fig = Figure(figsize=(7, 6), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    points = np.vstack([pos.reshape(-1, 3), world.targets, world.start])
    lo, hi = points.min(axis=0) - 3, points.max(axis=0) + 3
    ground_top = world.box_max[0, 1]
    lo[1] = min(lo[1], ground_top)
    gx, gz = np.meshgrid([lo[0], hi[0]], [lo[2], hi[2]])
    ax.plot_surface(gx, gz, np.full_like(gx, ground_top), color="olivedrab", alpha=0.35)
    _obstacles(ax, world)
    for number, t in enumerate(world.targets, start=1):
        ax.scatter(t[0], t[2], t[1], s=300, color="orange", alpha=0.5)
        ax.text(t[0], t[2], t[1] + 1.5, str(number), color="darkorange", fontsize=12)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[2], hi[2]), zlim=(lo[1], hi[1]))
    ax.set(xlabel="x", ylabel="z", zlabel="y (up)")
    return fig, ax


def _obstacles(ax, world: WorldMap) -> None:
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


def render_png(trace: dict, world: WorldMap) -> bytes:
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
    ax.set_title(f"trial 0: {int(dead.sum())} crashed (x), {int(live.sum())} flying (arrows)")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")  # whatever the name ends with
    return buffer.getvalue()


def animate_gif(trace: dict, world: WorldMap) -> bytes:
    from matplotlib.animation import FuncAnimation, PillowWriter

    pos, alive = trace["position"][:, 0], trace["alive"][:, 0]
    frames = np.unique(np.linspace(0, len(pos) - 1, MAX_FRAMES).astype(int))
    fig, ax = _axes(world, pos)
    dots = ax.scatter([], [], [], s=12, color="navy")

    def draw(frame: int):
        here = pos[frame][alive[frame]]
        dots._offsets3d = (here[:, 0], here[:, 2], here[:, 1])
        ax.set_title(f"t = {trace['step'][frame]} steps, {len(here)} flying")
        return (dots,)

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "flight.gif")
        FuncAnimation(fig, draw, frames=frames).save(path, writer=PillowWriter(fps=10), dpi=60)
        with open(path, "rb") as gif:
            return gif.read()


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
