"""The PyBullet world: ground from a terrain, the robot, contact settings.

Settings for clean wheel contact, and why:

- The wheel's collision shape is a sphere of the wheel's radius by default
  (``wheel_shape``): on a terrain that does not vary across y it touches
  where the cylinder would (the lowest point of the same circle), steps
  2-4x faster and gives far less force noise on heightfields. The cylinder
  of the URDF is one parameter away.
- Soft, tyre-like contact on the wheels (``tyre_stiffness``,
  ``tyre_damping``): PyBullet's default rigid contact makes the normal force
  jump between zero and hundreds of newtons from step to step.
- Rolling and spinning friction zero: a rolling wheel loses nothing.
- Heightfields with ``GEOM_CONCAVE_INTERNAL_EDGE``, so the wheel does not
  bump on the seams between triangles. PyBullet centres a heightfield on the
  midpoint of its lowest and highest point; the body is shifted back.
- Only the wheels collide with the ground. The body's and legs' boxes near a
  heightfield overlap hundreds of its triangles, which triples the cost of a
  step; they touch the ground only in a fall, which the runner detects from
  the body box's corners against the terrain's height function instead.
"""

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.terrain import FlatTerrain, Terrain

from .pybullet_robot import PyBulletRobot, load_pybullet_robot
from .world_parameters import WorldParameters


@dataclass(frozen=True)
class World:
    """A connected PyBullet client with its ground and robot."""

    client: int
    ground_id: int
    robot: PyBulletRobot
    terrain: Terrain
    parameters: WorldParameters

    def body_corners(self) -> np.ndarray:
        """The 8 corners [m] of the body's collision box in the body link frame."""
        shape = p.getCollisionShapeData(self.robot.body_id, -1, physicsClientId=self.client)[0]
        # PyBullet gives the base's shapes in its inertial frame.
        position, orientation = p.multiplyTransforms(
            *self.robot.base_inertial_offset, shape[5], shape[6]
        )
        rotation = np.array(p.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        half = np.asarray(shape[3]) / 2.0
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return np.asarray(position) + (signs * half) @ rotation.T

    def close(self) -> None:
        """Disconnect the client."""
        if p.isConnected(self.client):
            p.disconnect(self.client)


def _simulation_urdf(urdf_path: Path, shape: str, folder: Path) -> Path:
    """The URDF with the wheel collision swapped to a sphere, or as it is."""
    if shape == "cylinder":
        return urdf_path
    text = urdf_path.read_text(encoding="utf-8")
    start = 0
    replaced = 0
    while (start := text.find("<collision>", start)) != -1:
        end = text.index("</collision>", start)
        block = text[start:end]
        if "<cylinder" in block:
            radius = block.split('radius="')[1].split('"')[0]
            new_block = (
                block[: block.index("<geometry>")]
                + f'<geometry><sphere radius="{radius}"/></geometry>\n    '
            )
            text = text[:start] + new_block + text[end:]
            replaced += 1
        start += 1
    if replaced != 2:
        raise ParameterError(f"expected two wheel cylinders in {urdf_path}, found {replaced}")
    path = folder / urdf_path.name
    path.write_text(text, encoding="utf-8")
    return path


def _ground(client: int, terrain: Terrain, params: WorldParameters) -> int:
    if isinstance(terrain, FlatTerrain):
        shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
        return p.createMultiBody(0, shape, physicsClientId=client)
    dx = params.heightfield_spacing
    x = np.arange(-1.0, terrain.length + 3.0 + dx, dx)
    # A profile is exact with three rows across y (and 35% cheaper to collide
    # with than a fine grid); a height grid gets 5 cm rows.
    dy = 0.05 if terrain.varies_across_y else params.heightfield_width / 2
    y = np.arange(-params.heightfield_width / 2, params.heightfield_width / 2 + dy / 2, dy)
    grid_x, grid_y = np.meshgrid(x, y)  # rows along y, columns along x
    heights = terrain.height(grid_x, grid_y)
    offset = 0.5 * (heights.max() + heights.min())
    shape = p.createCollisionShape(
        p.GEOM_HEIGHTFIELD,
        meshScale=[dx, dy, 1.0],
        heightfieldData=heights.ravel().tolist(),
        numHeightfieldRows=len(x),
        numHeightfieldColumns=len(y),
        flags=p.GEOM_CONCAVE_INTERNAL_EDGE,
        physicsClientId=client,
    )
    centre = (0.5 * (x[0] + x[-1]), 0.5 * (y[0] + y[-1]), offset)
    return p.createMultiBody(0, shape, basePosition=centre, physicsClientId=client)


def create_world(
    urdf_path: Path,
    terrain: Terrain,
    params: WorldParameters | None = None,
    gui: bool = False,
) -> World:
    """Connect PyBullet, build the ground from ``terrain`` and load the robot."""
    params = params or WorldParameters()
    client = p.connect(p.GUI if gui else p.DIRECT)
    if client < 0:
        raise ParameterError("PyBullet could not open a GUI window here; run without --gui")
    p.setTimeStep(params.time_step, physicsClientId=client)
    p.setGravity(0.0, 0.0, -params.gravity, physicsClientId=client)
    p.setPhysicsEngineParameter(
        numSolverIterations=params.solver_iterations, physicsClientId=client
    )
    ground = _ground(client, terrain, params)
    p.changeDynamics(
        ground,
        -1,
        lateralFriction=params.friction,
        rollingFriction=0.0,
        spinningFriction=0.0,
        physicsClientId=client,
    )
    with tempfile.TemporaryDirectory() as folder:
        robot = load_pybullet_robot(
            client, _simulation_urdf(Path(urdf_path), params.wheel_shape, Path(folder))
        )
    wheels = {robot.link_index["left_wheel"], robot.link_index["right_wheel"]}
    for link in set(robot.link_index.values()) - wheels:
        p.setCollisionFilterPair(robot.body_id, ground, link, -1, 0, physicsClientId=client)
    for name in ("left_wheel", "right_wheel"):
        p.changeDynamics(
            robot.body_id,
            robot.link_index[name],
            lateralFriction=params.friction,
            rollingFriction=0.0,
            spinningFriction=0.0,
            contactStiffness=params.tyre_stiffness,
            contactDamping=params.tyre_damping,
            physicsClientId=client,
        )
    return World(client, ground, robot, terrain, params)


def heightfield_error(world: World, samples: int = 200) -> float:
    """Largest |ray-cast ground height - terrain height| [m] along the path."""
    length = world.terrain.length + 1.0
    xs = np.linspace(0.0, length, samples)
    starts = [(x, 0.0, 1.0) for x in xs]
    ends = [(x, 0.0, -1.0) for x in xs]
    hits = p.rayTestBatch(starts, ends, physicsClientId=world.client)
    measured = np.array([hit[3][2] if hit[0] == world.ground_id else math.nan for hit in hits])
    return float(np.nanmax(np.abs(measured - world.terrain.height(xs))))
