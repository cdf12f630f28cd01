"""The MuJoCo model of a run: the robot's URDF through ``mjSpec``, the ground, motors.

From the URDF the PyBullet world loads (``simulation_urdf``: a sphere of the
wheel's radius as each wheel's only collision shape), with:

- a free joint at the base link, the robot's joints as the URDF has them
  (limits included), masses and inertias from its ``<inertial>`` tags, fixed
  links fused into their parents (MuJoCo's ``fusestatic``);
- one torque motor per joint, its range the URDF's ``effort`` limit;
- only the wheels colliding, and only with the ground: the other links'
  collision shapes are dropped (PyBullet keeps them with an empty collision
  mask; the runner detects a fall from the body box's corners), visuals too;
- the ground of ``ground``: a plane, boxes (the same boxes as PyBullet's) or
  a height field;
- a mocap body and an inactive weld: the hand that lifts the robot.

Contact settings (``world.mujoco.*``), and why:

- The tyre: MuJoCo's contacts are soft constraints whose reference
  spring-damper is given per unit of the contact's effective mass, by a time
  constant and a damping ratio (``solref``). PyBullet's tyre, 1e5 N/m and
  2e3 N s/m on a wheel's share of DIABLO's 21.3 kg, is a spring-damper of
  natural frequency sqrt(k/m) = 97 rad/s and damping ratio
  c / (2 sqrt(k m)) = 0.97: the defaults, 10 ms and 1.0, are that tyre.
- Impedance (``solimp``) MuJoCo's default (0.9, 0.95, 1 mm): the contact
  hardens over the first millimetre of penetration.
- ``condim`` 3: a normal force and sliding friction of ``world.friction``; no
  torsional or rolling friction (a rolling wheel loses nothing, as in
  PyBullet, whose rolling and spinning friction are zero).
- The elliptic friction cone (the exact Coulomb cone, MuJoCo's
  recommendation with its Newton solver); PyBullet's is pyramidal-like.
- The ``implicitfast`` integrator (MuJoCo's recommendation; it also takes
  the joints' damping implicitly should a URDF have any), Newton's solver,
  up to 100 iterations to a tolerance of 1e-8.
"""

import math
import tempfile
from pathlib import Path

import mujoco

from wbr_dyn.exceptions import UrdfError
from wbr_dyn.model.robot_model import RobotModel

from ..world_parameters import WorldParameters
from .ground import Ground
from .simulation_urdf import simulation_urdf

HAND = "wbr_hand"  # the mocap body of the lifting hand
GROUND_GROUP = 3  # the ground's geoms' group (rays cast against the ground alone)
_GROUND_BITS = 1  # ground: contype 1, conaffinity 0; wheels: contype 0, conaffinity 1


def _wheel_only_urdf(
    robot: RobotModel, params: WorldParameters
) -> tuple[str, dict[str, list[str]]]:
    """The simulation URDF's text with only the wheels' collision shapes.

    Returns:
        (that text, per side the links that turn with the wheel).
    """
    with tempfile.TemporaryDirectory() as folder:
        path, turning = simulation_urdf(
            robot, params.wheel_shape, Path(folder), params.payload_share
        )
        return path.read_text(encoding="utf-8"), turning


def _contact(geom: mujoco.MjsGeom, params: WorldParameters) -> None:
    own = params.mujoco
    geom.friction = [params.friction, 0.0, 0.0]
    geom.condim = own.condim
    geom.solref = [own.tyre_time_constant, own.tyre_damping_ratio]
    geom.solimp = [*own.impedance, 0.5, 2.0]


def _add_ground(spec: mujoco.MjSpec, ground: Ground, params: WorldParameters) -> list[str]:
    """The ground's geoms in the world body; their names."""
    world = spec.worldbody
    geoms = []
    if ground.kind == "plane":
        geoms.append(world.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[50.0, 5.0, 0.1]))
    elif ground.kind == "boxes":
        for box in ground.boxes:
            half = 0.5 * box.pitch
            geoms.append(
                world.add_geom(
                    type=mujoco.mjtGeom.mjGEOM_BOX,
                    size=list(box.half_extents),
                    pos=list(box.centre),
                    quat=[math.cos(half), 0.0, math.sin(half), 0.0],
                )
            )
    else:
        field = ground.height_field()
        x, y, heights = field.x, field.y, field.heights
        low, high = float(heights.min()), float(heights.max())
        relief = max(high - low, 1e-6)
        spec.add_hfield(
            name="ground",
            size=[0.5 * (x[-1] - x[0]), 0.5 * (y[-1] - y[0]), relief, 0.1],
            nrow=len(y),
            ncol=len(x),
            userdata=((heights - low) / relief).ravel().tolist(),
        )
        geoms.append(
            world.add_geom(
                type=mujoco.mjtGeom.mjGEOM_HFIELD,
                hfieldname="ground",
                pos=[0.5 * (x[0] + x[-1]), 0.5 * (y[0] + y[-1]), low],
            )
        )
    names = []
    for index, geom in enumerate(geoms):
        geom.name = f"wbr_ground_{index}"
        geom.contype, geom.conaffinity = _GROUND_BITS, 0
        geom.group = GROUND_GROUP
        _contact(geom, params)
        names.append(geom.name)
    return names


# Each wheel's contact sensor (MuJoCo's fixed-size copy of its contacts, for a compiled
# loop that cannot read the contact list): per slot found (the matched contacts' count),
# the force in the contact frame, the position, the normal and the first tangent.
CONTACT_SLOTS = 8
CONTACT_SLOT_WIDTH = 13
_CONTACT_DATA = sum(
    1 << int(field)
    for field in (
        mujoco.mjtConDataField.mjCONDATA_FOUND,
        mujoco.mjtConDataField.mjCONDATA_FORCE,
        mujoco.mjtConDataField.mjCONDATA_POS,
        mujoco.mjtConDataField.mjCONDATA_NORMAL,
        mujoco.mjtConDataField.mjCONDATA_TANGENT,
    )
)


def contact_sensor(side: str) -> str:
    """The name of the ``side`` wheel's contact sensor."""
    return f"wbr_contacts_{side}"


def wheel_geom_prefix(side: str) -> str:
    """How the names of the ``side`` wheel's collision geoms begin."""
    return f"wbr_wheel_{side}_"


def build_model(
    robot: RobotModel, ground: Ground, params: WorldParameters
) -> tuple[mujoco.MjModel, list[str]]:
    """(the compiled model, the names of the ground's geoms).

    The wheels' geoms' names begin with :func:`wheel_geom_prefix`.
    """
    text, turning = _wheel_only_urdf(robot, params)
    try:
        spec = mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise UrdfError(f"MuJoCo could not read {robot.urdf_path}: {exc}") from None
    base = spec.worldbody.first_body()
    base.add_freejoint(name="wbr_base")
    own = params.mujoco
    option = spec.option
    option.timestep = params.time_step
    option.gravity = [0.0, 0.0, -params.gravity]
    option.integrator = {
        "euler": mujoco.mjtIntegrator.mjINT_EULER,
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    }[own.integrator]
    option.cone = {
        "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC,
        "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL,
    }[own.cone]
    option.iterations = own.solver_iterations
    option.tolerance = own.solver_tolerance
    side_of = {link: side for side, links in turning.items() for link in links}
    for index, geom in enumerate(spec.geoms):  # only the wheels' are left
        geom.name = f"{wheel_geom_prefix(side_of[geom.parent.name])}{index}"
        geom.contype, geom.conaffinity = 0, _GROUND_BITS
        _contact(geom, params)
    model = robot.model
    for name in robot.joint_names():
        limit = float(model.effortLimit[model.joints[model.getJointId(name)].idx_v])
        spec.add_actuator(
            name=name,
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gainprm=[1.0] + [0.0] * 9,
            ctrlrange=[-limit, limit],
            ctrllimited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )
    wheel_bodies = {joint.name: body.name for body in spec.bodies for joint in body.joints}
    for side in ("left", "right"):  # every contact of the wheel's subtree (only wheels touch)
        spec.add_sensor(
            name=contact_sensor(side),
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=mujoco.mjtObj.mjOBJ_XBODY,
            objname=wheel_bodies[robot.description.legs[side].wheel],
            intprm=[_CONTACT_DATA, 0, CONTACT_SLOTS],
        )
    grounds = _add_ground(spec, ground, params)
    hand = spec.worldbody.add_body(name=HAND, mocap=True)
    weld = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
        name1=base.name,
        name2=hand.name,
        active=False,
    )
    # anchor, then the relative pose: the base held at the hand's frame; torque scale 1
    data = [0.0] * 6 + [1.0, 0.0, 0.0, 0.0, 1.0]
    weld.data = data + [0.0] * (len(weld.data) - len(data))
    try:
        compiled = spec.compile()
    except ValueError as exc:
        raise UrdfError(f"MuJoCo could not compile {robot.urdf_path}: {exc}") from None
    return compiled, grounds
