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
- A terrain that varies only along x (every paper terrain) is built from
  boxes (``ground_shape = "boxes"``): its profile sampled every
  ``heightfield_spacing``, samples merged into straight pieces while none is
  more than ``box_tolerance`` off (collinear samples always merge), one box
  per piece with its top face on the piece. Their union is the polyline exactly (the end face
  of one box lies inside its neighbour at every kink, so no edge sticks
  out) and a sphere against a box is an analytic test. On a heightfield
  each wheel keeps a full four-point contact manifold (two of the points a
  few millimetres off the surface, still in the solver); on boxes a wheel
  mostly has one point, and the normal force is half as noisy (sine,
  standard deviation 10 against 20 N). The default tolerance, 0.1 mm, is
  the size of Bullet's own rounding of box corners by its collision margin
  (0.08-0.34 mm); it leaves the straight-piece terrains exact. Measured,
  full runs interleaved in one process: a physics step costs 18-23 us
  against 55 on the slope and rugged ground; on the sine 29-32 us (138
  pieces) against 39-40 at 50 um (234), about 62 at 0 (394) and 63 on the
  heightfield, with the head's z and v_z RMSE within 0.7% of the exact
  polyline's. PyBullet takes at most 16 shapes per compound, so the boxes
  go 16 to a fixed body (bodies, not links of one body: a multibody's
  links have their transforms updated every step: rugged 21 against 25 us);
  past ``max_boxes`` pieces the ground is a heightfield.
- Otherwise (a height grid, or ``ground_shape = "heightfield"``)
  heightfields with ``GEOM_CONCAVE_INTERNAL_EDGE``, so the wheel does not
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
from wbr_dyn.terrain.kinds import FlatTerrain, Terrain

from .pybullet_robot import PyBulletRobot, load_pybullet_robot
from .simulation_urdf import simulation_urdf
from .world_parameters import WorldParameters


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
        reported (``tests/test_closed_loop.py``).
        """
        return -1.0 if self.ground_shape == "boxes" else 1.0

    def close(self) -> None:
        """Disconnect the client."""
        if p.isConnected(self.client):
            p.disconnect(self.client)


_COMPOUND_LIMIT = 16  # PyBullet's most shapes in one compound
_BOX_THICKNESS = 0.1  # [m] below the surface


def _ground(client: int, terrain: Terrain, params: WorldParameters) -> tuple[tuple[int, ...], str]:
    """The ground's bodies and what they are built of."""
    if isinstance(terrain, FlatTerrain):
        shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
        return (p.createMultiBody(0, shape, physicsClientId=client),), "plane"
    dx = params.heightfield_spacing
    x = np.arange(-1.0, terrain.length + 3.0 + dx, dx)
    if params.ground_shape == "boxes" and not terrain.varies_across_y:
        heights = np.asarray(terrain.height(x, 0.0), dtype=float)
        pieces = profile_pieces(x, heights, params.box_tolerance)
        if len(pieces[0]) - 1 <= params.max_boxes:
            return _box_ground(client, *pieces, params), "boxes"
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
    body = p.createMultiBody(0, shape, basePosition=centre, physicsClientId=client)
    return (body,), "heightfield"


def profile_pieces(
    x: np.ndarray, z: np.ndarray, tolerance: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """The corners (x, z) of straight pieces through samples (x, z), none off by more than
    ``tolerance`` [m].

    Greedy: each piece runs from its first sample as far as every sample in
    between stays within ``tolerance`` of the chord (vertically), plus 1e-9 m
    of rounding. Every sample is within the tolerance of the pieces, and
    collinear samples always merge, so a polyline's own knots are kept
    exactly at zero tolerance.
    """
    limit = tolerance + 1e-9
    keep = [0]
    start, last = 0, len(x) - 1
    while start < last:
        end = start + 1
        while end < last:
            candidate = end + 1
            span = slice(start + 1, candidate)
            chord = z[start] + (z[candidate] - z[start]) * (x[span] - x[start]) / (
                x[candidate] - x[start]
            )
            if np.max(np.abs(z[span] - chord)) > limit:
                break
            end = candidate
        keep.append(end)
        start = end
    return x[keep], z[keep]


def _box_ground(
    client: int, xs: np.ndarray, zs: np.ndarray, params: WorldParameters
) -> tuple[int, ...]:
    """Fixed bodies of boxes whose top faces are the pieces between corners (xs, zs)."""
    half_width, half_thickness = 0.5 * params.heightfield_width, 0.5 * _BOX_THICKNESS
    boxes = []
    for x0, z0, x1, z1 in zip(xs[:-1], zs[:-1], xs[1:], zs[1:], strict=True):
        angle = math.atan2(z1 - z0, x1 - x0)
        centre = (
            0.5 * (x0 + x1) + math.sin(angle) * half_thickness,
            0.0,
            0.5 * (z0 + z1) - math.cos(angle) * half_thickness,
        )
        extents = (0.5 * math.hypot(x1 - x0, z1 - z0), half_width, half_thickness)
        boxes.append((extents, centre, p.getQuaternionFromEuler((0.0, -angle, 0.0))))
    bodies = []
    for start in range(0, len(boxes), _COMPOUND_LIMIT):
        chunk = boxes[start : start + _COMPOUND_LIMIT]
        shape = p.createCollisionShapeArray(
            [p.GEOM_BOX] * len(chunk),
            halfExtents=[box[0] for box in chunk],
            collisionFramePositions=[box[1] for box in chunk],
            collisionFrameOrientations=[box[2] for box in chunk],
            physicsClientId=client,
        )
        bodies.append(p.createMultiBody(0, shape, physicsClientId=client))
    return tuple(bodies)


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
        numSolverIterations=params.solver_iterations, physicsClientId=client
    )
    grounds, ground_shape = _ground(client, terrain, params)
    for ground in grounds:
        p.changeDynamics(
            ground,
            -1,
            lateralFriction=params.friction,
            rollingFriction=0.0,
            spinningFriction=0.0,
            physicsClientId=client,
        )
    with tempfile.TemporaryDirectory() as folder:
        path, turning = simulation_urdf(robot, params.wheel_shape, Path(folder))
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
            contactStiffness=params.tyre_stiffness,
            contactDamping=params.tyre_damping,
            physicsClientId=client,
        )
    return World(client, grounds, loaded, terrain, params, wheel_links, ground_shape)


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
