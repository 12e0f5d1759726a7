"""The world of docs/model.md §4 as a pybullet scene: ground box, obstacles, targets and cones.

pybullet builds the scene, answers closest-point and ray queries (the tests hold the
compiled geometry and contact of simulator.kernels to them, cones included) and shows the
GUI. The per-step hot path does not call it: one pybullet call per vehicle per step costs
more than the whole compiled step.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from simulator.colours import LEFT_COLOURS, rgba, vehicle_colours
from simulator.config import SimConfig
from simulator.errors import SimulationError
from simulator.maps import WorldMap

CONE_SIDES = 12
PROBE_RADIUS = 1e-3
GUI_CONE_SCALE = 4.0  # the visual cone only; the collision shape has the true size
MARK_RADIUS = 0.8  # where a raider left the window's world: seen among the scaled cones


def cone_vertices(config: SimConfig, sides: int = CONE_SIDES) -> np.ndarray:
    """A vehicle's cone about its position, tip along +x: the tip and a ring at the base."""
    tip, base = config.cone_offsets
    angles = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    ring = np.stack(
        [np.full(sides, -base), config.cone_radius * np.cos(angles)]
        + [config.cone_radius * np.sin(angles)],
        axis=1,
    )
    return np.vstack([[tip, 0.0, 0.0], ring])


def cone_triangles(sides: int = CONE_SIDES) -> list[int]:
    """Side triangles from the tip (vertex 0) and a fan over the base ring (1 … sides)."""
    out = []
    for k in range(sides):
        a, b = 1 + k, 1 + (k + 1) % sides
        out += [0, a, b]
        if 0 < k < sides - 1:
            out += [1, b, a]
    return out


def heading_quaternion(direction: np.ndarray) -> tuple[float, float, float, float]:
    """The rotation taking +x to ``direction`` (a non-zero 3-vector)."""
    unit = direction / np.linalg.norm(direction)
    axis = np.cross([1.0, 0.0, 0.0], unit)
    s = np.linalg.norm(axis)
    if s < 1e-12:
        return (0.0, 0.0, 0.0, 1.0) if unit[0] > 0 else (0.0, 0.0, 1.0, 0.0)
    angle = np.arctan2(s, unit[0])
    x, y, z = axis / s * np.sin(angle / 2)
    return (float(x), float(y), float(z), float(np.cos(angle / 2)))


class PybulletScene:
    """One pybullet client holding the map; ``vehicles`` cone bodies for pictures, each
    coloured as the PNG and the GIF colour it (simulator.colours: by its role, ``roles``,
    a guard mission's team; None, a swarm of one program)."""

    def __init__(
        self,
        world: WorldMap,
        config: SimConfig,
        gui: bool = False,
        vehicles: int = 0,
        roles: np.ndarray | None = None,
    ):
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        if self.client < 0:
            raise SimulationError("pybullet: could not open a client (GUI needs a display)")
        if gui:
            self._set_camera(world)
        self.solids = [
            self._box(lo, hi) for lo, hi in zip(world.box_min, world.box_max, strict=True)
        ]
        self.solids += [
            self._sphere(c, r)
            for c, r in zip(world.sphere_center, world.sphere_radius, strict=True)
        ]
        self.targets = [self._target(t, config.target_radius) for t in world.targets]
        self.cones = [self._cone(config, rgba(c)) for c in vehicle_colours(roles, vehicles)]
        self.marks: list[int] = []  # mark_left's spheres
        probe = p.createCollisionShape(
            p.GEOM_SPHERE, radius=PROBE_RADIUS, physicsClientId=self.client
        )
        self.probe = p.createMultiBody(0, probe, physicsClientId=self.client)

    def _set_camera(self, world: WorldMap) -> None:
        """y is up in this world, not pybullet's z; look at the targets from above."""
        p.configureDebugVisualizer(p.COV_ENABLE_Y_AXIS_UP, 1, physicsClientId=self.client)
        p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=self.client)
        centre = np.vstack([world.targets, world.start]).mean(axis=0).tolist()
        p.resetDebugVisualizerCamera(35, 30, -35, centre, physicsClientId=self.client)

    def _box(self, lo: np.ndarray, hi: np.ndarray) -> int:
        half = ((hi - lo) / 2).tolist()
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.client)
        look = p.createVisualShape(
            p.GEOM_BOX,
            halfExtents=half,
            rgbaColor=[0.45, 0.6, 0.35, 1],
            physicsClientId=self.client,
        )
        return p.createMultiBody(
            0, shape, look, ((hi + lo) / 2).tolist(), physicsClientId=self.client
        )

    def _sphere(self, centre: np.ndarray, radius: float) -> int:
        shape = p.createCollisionShape(
            p.GEOM_SPHERE, radius=float(radius), physicsClientId=self.client
        )
        return p.createMultiBody(0, shape, -1, centre.tolist(), physicsClientId=self.client)

    def _target(self, centre: np.ndarray, radius: float) -> int:
        look = p.createVisualShape(
            p.GEOM_SPHERE, radius=radius, rgbaColor=[1, 0.6, 0, 0.4], physicsClientId=self.client
        )
        return p.createMultiBody(0, -1, look, centre.tolist(), physicsClientId=self.client)

    def _cone(self, config: SimConfig, colour: tuple[float, float, float, float]) -> int:
        verts = cone_vertices(config).tolist()
        shape = p.createCollisionShape(p.GEOM_MESH, vertices=verts, physicsClientId=self.client)
        look = p.createVisualShape(
            p.GEOM_MESH,
            vertices=verts,
            indices=cone_triangles(),
            meshScale=[GUI_CONE_SCALE] * 3,  # drawn larger than life to be seen at all
            rgbaColor=list(colour),
            physicsClientId=self.client,
        )
        return p.createMultiBody(0, shape, look, [0, 0, 0], physicsClientId=self.client)

    def mark_left(self, where: np.ndarray, kind: str) -> None:
        """A sphere where a raider left the world, coloured by how (LEFT_COLOURS: a strike,
        an interception), kept to the end of the flight."""
        look = p.createVisualShape(p.GEOM_SPHERE, radius=MARK_RADIUS,
                                   rgbaColor=list(rgba(LEFT_COLOURS[kind])),
                                   physicsClientId=self.client)  # fmt: skip
        body = p.createMultiBody(0, -1, look, where.tolist(), physicsClientId=self.client)
        self.marks.append(body)

    def mark_colours(self) -> list[tuple[float, ...]]:
        """Each mark's colour as pybullet draws it (r, g, b, a), in the order made."""
        return [
            tuple(p.getVisualShapeData(body, physicsClientId=self.client)[0][7])
            for body in self.marks
        ]

    def cone_colours(self) -> list[tuple[float, ...]]:
        """Each vehicle cone's colour as pybullet draws it (r, g, b, a)."""
        return [
            tuple(p.getVisualShapeData(body, physicsClientId=self.client)[0][7])
            for body in self.cones
        ]

    def closest_points(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest point of any solid to each point, and the distance (one query per point)."""
        nearest, dist = np.zeros_like(points), np.full(len(points), np.inf)
        for row, point in enumerate(points):
            p.resetBasePositionAndOrientation(
                self.probe, point.tolist(), [0, 0, 0, 1], physicsClientId=self.client
            )
            for body in self.solids:
                for hit in p.getClosestPoints(self.probe, body, 1e9, physicsClientId=self.client):
                    if hit[8] + PROBE_RADIUS < dist[row]:
                        dist[row], nearest[row] = hit[8] + PROBE_RADIUS, hit[6]
        return nearest, np.maximum(dist, 0.0)

    def ray_hits(self, p0: np.ndarray, p1: np.ndarray) -> np.ndarray:
        """Whether each segment p0→p1 meets a solid (pybullet's rayTestBatch)."""
        hits = p.rayTestBatch(p0.tolist(), p1.tolist(), physicsClientId=self.client)
        return np.array([h[0] in self.solids for h in hits])

    def place_cones(self, pos: np.ndarray, vel: np.ndarray, alive: np.ndarray) -> None:
        for body, x, v, live in zip(self.cones, pos, vel, alive, strict=True):
            where = x.tolist() if live else [0.0, -1000.0, 0.0]
            p.resetBasePositionAndOrientation(
                body, where, heading_quaternion(v), physicsClientId=self.client
            )

    def place_targets(self, points: np.ndarray) -> None:
        """Every target where it is now (a target appended since: a new sphere)."""
        radius = p.getVisualShapeData(self.targets[0], physicsClientId=self.client)[0][3][0]
        while len(self.targets) < len(points):
            self.targets.append(self._target(points[len(self.targets)], radius))
        for body, where in zip(self.targets, points, strict=False):
            p.resetBasePositionAndOrientation(
                body, where.tolist(), [0, 0, 0, 1], physicsClientId=self.client
            )

    def close(self) -> None:
        p.disconnect(physicsClientId=self.client)
