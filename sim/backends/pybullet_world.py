"""The PyBullet world: the ground (``ground``), the robot, contact settings.

PyBullet's settings for clean wheel contact, and why:

- The wheel's collision shape is a sphere of the wheel's radius by default
  (``world.wheel_shape``): on a terrain that does not vary across y it
  touches where the cylinder would (the lowest point of the same circle),
  steps 2-4x faster and gives far less force noise on heightfields. The
  cylinder of the URDF is one parameter away.
- Soft, tyre-like contact on the wheels (``world.pybullet.tyre_stiffness``,
  ``tyre_damping``): PyBullet's default rigid contact makes the normal force
  jump between zero and hundreds of newtons from step to step.
- Rolling and spinning friction zero: a rolling wheel loses nothing.
- Boxes (``ground``): on a heightfield each wheel keeps a full four-point
  contact manifold (two of the points a few millimetres off the surface,
  still in the solver); on boxes a wheel mostly has one point, and the
  normal force is half as noisy (sine, standard deviation 10 against 20 N).
  Measured, full runs interleaved in one process: a physics step costs
  18-23 us against 55 on the slope and rugged ground; on the sine 29-32 us
  (138 pieces) against 39-40 at 50 um (234), about 62 at 0 (394) and 63 on
  the heightfield, with the head's z and v_z RMSE within 0.7% of the exact
  polyline's. PyBullet takes at most 16 shapes per compound, so the boxes
  go 16 to a fixed body (bodies, not links of one body: a multibody's links
  have their transforms updated every step: rugged 21 against 25 us).
- Heightfields with ``GEOM_CONCAVE_INTERNAL_EDGE``, so the wheel does not
  bump on the seams between triangles. PyBullet centres a heightfield on the
  midpoint of its lowest and highest point; the body is shifted back.
- Only the wheels collide with the ground (the other links' collision mask
  is empty). The body's and legs' boxes near a heightfield overlap hundreds
  of its triangles, which triples the cost of a step; they touch the ground
  only in a fall, which the runner detects from the body box's corners
  against the terrain's height function instead.
"""

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.terrain.kinds import Terrain

from ..world_parameters import WorldParameters
from .ground import Ground, build_ground
from .pybullet_robot import PyBulletRobot, load_pybullet_robot
from .simulation_urdf import simulation_urdf


@dataclass(frozen=True)
class World:
    """A connected PyBullet client with its ground and robot."""

    client: int
    ground_ids: tuple[int, ...]  # the bodies the ground is built of
    robot: PyBulletRobot
    terrain: Terrain
    parameters: WorldParameters
    wheel_links: dict[str, frozenset[int]]  # per side, the engine's links that turn with the wheel
    ground_shape: str = "plane"  # what the ground was built of: "plane", "boxes", "heightfield"

    @property
    def friction_sign(self) -> float:
        """+1 or -1: the sign that makes getContactPoints' friction forces act on the robot.

        PyBullet reports the friction of a contact with our box ground (bodies
        of compound box shapes) with the opposite sign to a plane's or a
        heightfield's, for either wheel shape, whichever body is asked first
        (we have not traced which part of Bullet does it). Measured by
        the robot's momentum balance over a drive on the slope (sum of
        contact forces = dp/dt + m g): as reported, boxes give a mean force
        of (-5.9, 0, 206.9) N against (1.4, 0, 208.8) N needed; with the sign
        flipped they match to 0.03 N, as the plane and heightfield do as
        reported (``tests/sim/test_closed_loop.py``).
        """
        return -1.0 if self.ground_shape == "boxes" else 1.0

    def close(self) -> None:
        """Disconnect the client."""
        if p.isConnected(self.client):
            p.disconnect(self.client)


_COMPOUND_LIMIT = 16  # PyBullet's most shapes in one compound


def _ground_bodies(client: int, ground: Ground) -> tuple[int, ...]:
    """PyBullet's fixed bodies for ``ground``."""
    if ground.kind == "plane":
        shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
        return (p.createMultiBody(0, shape, physicsClientId=client),)
    if ground.kind == "boxes":
        bodies = []
        for start in range(0, len(ground.boxes), _COMPOUND_LIMIT):
            chunk = ground.boxes[start : start + _COMPOUND_LIMIT]
            shape = p.createCollisionShapeArray(
                [p.GEOM_BOX] * len(chunk),
                halfExtents=[box.half_extents for box in chunk],
                collisionFramePositions=[box.centre for box in chunk],
                collisionFrameOrientations=[
                    p.getQuaternionFromEuler((0.0, box.pitch, 0.0)) for box in chunk
                ],
                physicsClientId=client,
            )
            bodies.append(p.createMultiBody(0, shape, physicsClientId=client))
        return tuple(bodies)
    field = ground.height_field()
    x, y, heights = field.x, field.y, field.heights
    offset = 0.5 * (heights.max() + heights.min())
    shape = p.createCollisionShape(
        p.GEOM_HEIGHTFIELD,
        meshScale=[x[1] - x[0], y[1] - y[0], 1.0],
        heightfieldData=heights.ravel().tolist(),
        numHeightfieldRows=len(x),
        numHeightfieldColumns=len(y),
        flags=p.GEOM_CONCAVE_INTERNAL_EDGE,
        physicsClientId=client,
    )
    centre = (0.5 * (x[0] + x[-1]), 0.5 * (y[0] + y[-1]), offset)
    return (p.createMultiBody(0, shape, basePosition=centre, physicsClientId=client),)


def create_world(
    robot: RobotModel,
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
        numSolverIterations=params.pybullet.solver_iterations, physicsClientId=client
    )
    ground = build_ground(terrain, params)
    grounds = _ground_bodies(client, ground)
    for body in grounds:
        p.changeDynamics(
            body,
            -1,
            lateralFriction=params.friction,
            rollingFriction=0.0,
            spinningFriction=0.0,
            physicsClientId=client,
        )
    with tempfile.TemporaryDirectory() as folder:
        path, turning = simulation_urdf(
            robot, params.wheel_shape, Path(folder), params.payload_share, visuals=gui
        )
        loaded = load_pybullet_robot(client, path)
    wheel_links = {
        side: frozenset(loaded.link_index[name] for name in names)
        for side, names in turning.items()
    }
    wheels = set().union(*wheel_links.values())
    for link in set(loaded.link_index.values()) - wheels:
        p.setCollisionFilterGroupMask(loaded.body_id, link, 0, 0, physicsClientId=client)
    for link in wheels:
        p.changeDynamics(
            loaded.body_id,
            link,
            lateralFriction=params.friction,
            rollingFriction=0.0,
            spinningFriction=0.0,
            contactStiffness=params.pybullet.tyre_stiffness,
            contactDamping=params.pybullet.tyre_damping,
            physicsClientId=client,
        )
    return World(client, grounds, loaded, terrain, params, wheel_links, ground.kind)


def ground_error(world: World, samples: int = 200, probe_radius: float = 0.02) -> float:
    """Largest |z - h(x)| [m] over ground points PyBullet's collision finds along the path.

    A probe sphere above each sample: the point of the ground closest to it,
    from the same collision algorithms the wheels meet (ray casts against
    boxes are only as precise as the collision margin, about 1 mm), lies on
    the surface, so its height must be the terrain's at its own x.
    """
    client = world.client
    shape = p.createCollisionShape(p.GEOM_SPHERE, radius=probe_radius, physicsClientId=client)
    probe = p.createMultiBody(0, shape, physicsClientId=client)
    xs = np.linspace(0.0, world.terrain.length + 1.0, samples)
    errors = []
    try:
        for x in xs:
            centre = (float(x), 0.0, float(world.terrain.height(x)) + 2.0 * probe_radius)
            p.resetBasePositionAndOrientation(probe, centre, (0, 0, 0, 1), physicsClientId=client)
            points = [
                point
                for ground in world.ground_ids
                for point in p.getClosestPoints(
                    probe, ground, 4.0 * probe_radius, physicsClientId=client
                )
            ]
            if not points:
                return math.inf
            nearest = min(points, key=lambda point: point[8])
            on_ground = nearest[6]
            errors.append(abs(on_ground[2] - float(world.terrain.height(on_ground[0]))))
    finally:
        p.removeBody(probe, physicsClientId=client)
    return float(max(errors))
