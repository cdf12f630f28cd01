"""Replaying run logs in meshcat: live on loopback, or as one offline HTML file.

The scene: the robot drawn from its URDF's visual shapes (Pinocchio's
geometry model: boxes, cylinders, spheres and STL, DAE or OBJ meshes, package://
paths found in the folders above the URDF; its collision shapes instead when the
meshes would make the file heavy, ``scene_geometry``), the terrain as a mesh of its exact
height function, the head's path, and at each wheel two vertical arrows,
the estimated (support through the leg plus the wheel's weight, blue; when
the controller logs ``support_force_estimate``) and the simulator's contact
force (green), 1 m per ``FORCE_SCALE`` newtons. A second
log (``compare``) draws a second, tinted robot beside the first. The
animation comes with meshcat's own controls. A log of a run that fell
replays up to the fall.

The camera opens on the robot: aimed a little ahead of it at half its head
height, from the side and slightly behind (``CAMERA_OFFSET``), so the robot
and the terrain it is about to drive over fill the view. meshcat's orbit
controls always aim at the world's origin, so the scene is shifted to put
the aim there (meshcat's grid and axes, which stay behind, are hidden). With
``follow`` the shift moves with the first robot's head, so the camera rides
along; the mouse still orbits and zooms about the aim.
"""

import contextlib
import io
import math
import time
from dataclasses import dataclass
from pathlib import Path

import meshcat
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from meshcat.animation import Animation

from wbr_dyn.exceptions import ParameterError, RunLogError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.paths import package_folders
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.kinds import Terrain

from ..model_checks.full_model_comparison import configurations
from ..output.result_files import write_atomically

FORCE_SCALE = 1000.0  # [N] per metre of arrow
CAMERA_OFFSET = (-0.45, -1.1, 0.35)  # [m] camera from its aim, world frame (behind, right, up)
CAMERA_LEAD = 0.4  # [m] the aim is this far ahead of the robot's head, along x
# [B] the mesh files a replay may embed per robot drawn (scene_geometry)
MESH_BYTES_LIMIT = 4 * 2**20
REQUIRED_CHANNELS = (
    "head_position",
    "head_orientation",
    "joint_positions",
    "joint_velocities",
    "head_velocity",
    "head_angular_velocity",
    "wheel_position",
    "contact_force_true",
)
_Y_TO_Z = pin.rpy.rpyToMatrix(math.pi / 2, 0.0, 0.0)  # three.js cylinders run along y


@dataclass(frozen=True)
class ReplayOptions:
    """What part of a run to play, and how fast."""

    speed: float = 1.0  # [-] playback speed, 1 = real time
    start: float = 0.0  # [s] of the log
    end: float = math.inf  # [s]
    fps: int = 30  # frames per second of the animation
    follow: bool = False  # the camera's aim moves with the robot

    def __post_init__(self) -> None:
        if not (math.isfinite(self.speed) and self.speed > 0.0):
            raise ParameterError(f"playback speed must be > 0, got {self.speed!r}")
        if not self.start < self.end or self.start < 0.0:
            raise ParameterError(
                f"time range must have 0 <= start < end, got [{self.start}, {self.end}]"
            )
        if not isinstance(self.fps, int) or self.fps < 1:
            raise ParameterError(f"fps must be an integer >= 1, got {self.fps!r}")


def check_log(log: RunLog, source: str = "run log") -> None:
    """A clear error for a log without the channels a replay needs."""
    missing = [name for name in REQUIRED_CHANNELS if name not in log.channels]
    if missing:
        raise RunLogError(f"{source} cannot be replayed: it lacks channels {missing}")
    if len(log) < 2:
        raise RunLogError(f"{source} has {len(log)} samples; a replay needs at least 2")
    if "terrain" not in log.metadata:
        raise RunLogError(f"{source} names no terrain in its metadata")


def _geometry(obj: pin.GeometryObject) -> tuple[mg.Geometry, np.ndarray]:
    """A meshcat geometry for a URDF primitive, and its extra local rotation."""
    shape = obj.geometry
    kind = type(shape).__name__
    if kind == "Box":
        return mg.Box(list(2.0 * shape.halfSide)), np.eye(4)
    if kind == "Cylinder":
        extra = np.eye(4)
        extra[:3, :3] = _Y_TO_Z
        return mg.Cylinder(2.0 * shape.halfLength, shape.radius), extra
    if kind == "Sphere":
        return mg.Sphere(shape.radius), np.eye(4)
    loader = _MESH_LOADERS.get(Path(obj.meshPath).suffix.lower())
    if loader is not None and Path(obj.meshPath).is_file():
        return loader(obj.meshPath), np.diag([*obj.meshScale, 1.0])
    raise ParameterError(
        f"replay draws boxes, cylinders, spheres and STL, DAE or OBJ meshes; {obj.name} is a "
        f"{kind} ({obj.meshPath or 'no file'})"
    )


# Mesh files meshcat can show, by suffix.
_MESH_LOADERS = {
    ".stl": mg.StlMeshGeometry.from_file,
    ".dae": mg.DaeMeshGeometry.from_file,
    ".obj": mg.ObjMeshGeometry.from_file,
}


def _colour(rgba: np.ndarray, tint: bool) -> tuple[int, float]:
    red, green, blue, alpha = (float(c) for c in rgba)
    if tint:
        red, green, blue = 0.5 * red + 0.5, 0.5 * green + 0.25, 0.5 * blue
    value = (int(255 * red) << 16) + (int(255 * green) << 8) + int(255 * blue)
    return value, (0.6 if tint else alpha)


def _terrain_mesh(terrain: Terrain, x_range: tuple[float, float]) -> mg.TriangularMeshGeometry:
    x = np.arange(x_range[0], x_range[1], 0.01)
    y = np.linspace(-0.6, 0.6, 13)
    grid_x, grid_y = np.meshgrid(x, y)
    z = terrain.height(grid_x, grid_y)
    vertices = np.column_stack([grid_x.ravel(), grid_y.ravel(), z.ravel()])
    columns = len(x)
    faces = []
    for i in range(len(y) - 1):
        for j in range(columns - 1):
            a, b = i * columns + j, i * columns + j + 1
            c, d = a + columns, b + columns
            faces += [[a, b, d], [a, d, c]]
    return mg.TriangularMeshGeometry(vertices, np.array(faces))


def _is_mesh(obj: pin.GeometryObject) -> bool:
    return type(obj.geometry).__name__ not in ("Box", "Cylinder", "Sphere")


def scene_geometry(robot: RobotModel) -> tuple[pin.GeometryModel, str]:
    """The shapes a replay draws, and which of the URDF's they are ("visual" or "collision").

    The visual shapes (package:// paths resolved in the folders above the URDF)
    unless their mesh files pass ``MESH_BYTES_LIMIT`` together and the collision
    shapes are all primitives: a replay embeds every mesh it draws, per robot.
    """
    folders = [str(folder) for folder in package_folders(robot.urdf_path)]

    def build(kind: pin.GeometryType) -> pin.GeometryModel:
        return pin.buildGeomFromUrdf(robot.model, str(robot.urdf_path), kind, package_dirs=folders)

    visual = build(pin.GeometryType.VISUAL)
    size = sum(  # each use of a mesh file is embedded again
        Path(obj.meshPath).stat().st_size
        for obj in visual.geometryObjects
        if _is_mesh(obj) and Path(obj.meshPath).is_file()
    )
    if size <= MESH_BYTES_LIMIT:
        return visual, "visual"
    collision = build(pin.GeometryType.COLLISION)
    if any(_is_mesh(obj) for obj in collision.geometryObjects):
        return visual, "visual"
    return collision, "collision"


class ReplayScene:
    """Builds the scene and its animation in a meshcat visualizer."""

    def __init__(self, robot: RobotModel, logs: dict[str, RunLog]) -> None:
        for name, log in logs.items():
            check_log(log, name)
        self.robot = robot
        self.logs = logs
        self.visual, self.shapes_from = scene_geometry(robot)
        self._shapes = [_geometry(obj) for obj in self.visual.geometryObjects]
        self.terrain = terrain_from_record(next(iter(logs.values())).metadata["terrain"])

    def draw(self, vis: meshcat.Visualizer, options: ReplayOptions) -> None:
        """Objects, then the animation."""
        first = next(iter(self.logs.values()))
        x = first["head_position"][:, 0]
        vis["terrain"].set_object(
            _terrain_mesh(self.terrain, (x.min() - 0.5, x.max() + 0.5)),
            mg.MeshLambertMaterial(color=0x9C8B72),
        )
        animation = Animation(default_framerate=options.fps)
        for index, log in enumerate(self.logs.values()):
            prefix = "robot" if index == 0 else f"compare_{index}"
            self._draw_robot(vis, prefix, index > 0, "support_force_estimate" in log.channels)
            path = log["head_position"]
            vis[f"{prefix}_path"].set_object(
                mg.Line(
                    mg.PointsGeometry(path[::20].T),
                    mg.LineBasicMaterial(color=0x7030A0 if index == 0 else 0xE07020),
                )
            )
            self._animate(animation, vis, prefix, log, options)
        vis.set_animation(animation, play=True, repetitions=1)
        start = int(np.clip(np.searchsorted(first.time, options.start), 0, len(first) - 1))
        vis.set_transform(_scene_shift(first["head_position"][start]))
        for helper in ("/Grid", "/Axes"):
            vis[helper].set_property("visible", False)
        # The camera sits in three.js axes (y up): world (x, y, z) is (x, z, -y).
        dx, dy, dz = CAMERA_OFFSET
        vis["/Cameras/default/rotated/<object>"].set_property("position", [dx, dz, -dy])

    def _draw_robot(
        self, vis: meshcat.Visualizer, prefix: str, tint: bool, estimated: bool
    ) -> None:
        """The robot's shapes, and its force arrows (the estimate's when it has one)."""
        for obj, (geometry, _) in zip(self.visual.geometryObjects, self._shapes, strict=True):
            colour, opacity = _colour(obj.meshColor, tint)
            material = mg.MeshLambertMaterial(
                color=colour, opacity=opacity, transparent=opacity < 1.0
            )
            vis[f"{prefix}/{obj.name}"].set_object(geometry, material)
        for side in ("left", "right"):
            kinds = (
                (("estimate", 0x1F5FD0), ("true", 0x20A040)) if estimated else (("true", 0x20A040),)
            )
            for kind, colour in kinds:
                arrow = vis[f"{prefix}_forces/{side}_{kind}"]
                arrow["shaft"].set_object(
                    mg.Cylinder(1.0, 0.006), mg.MeshLambertMaterial(color=colour)
                )
                offset = np.eye(4)
                offset[1, 3] = 0.5  # the cylinder from 0 to 1 along its axis
                arrow["shaft"].set_transform(offset)

    def _animate(
        self,
        animation: Animation,
        vis: meshcat.Visualizer,
        prefix: str,
        log: RunLog,
        options: ReplayOptions,
    ) -> None:
        time_axis = log.time
        stop = min(options.end, float(time_axis[-1]))
        if options.start >= stop:
            raise ParameterError(
                f"time range starts at {options.start} s, after the log's end ({stop:.3f} s)"
            )
        frame_times = np.arange(options.start, stop, options.speed / options.fps)
        indices = np.clip(np.searchsorted(time_axis, frame_times), 0, len(log) - 1)
        model, data = self.robot.model, self.robot.model.createData()
        geometry_data = self.visual.createData()
        q, _ = configurations(log, self.robot)
        extras = [extra for _, extra in self._shapes]
        wheel_weight = self.robot.parameters.wheel_mass * self.robot.parameters.gravity
        wheels = log["wheel_position"].reshape(-1, 2, 3)
        estimated = "support_force_estimate" in log.channels
        follow = options.follow and prefix == "robot"  # the first robot leads the camera
        rotate = np.eye(4)
        rotate[:3, :3] = _Y_TO_Z
        for frame, sample in enumerate(indices):
            pin.forwardKinematics(model, data, q[sample])
            pin.updateGeometryPlacements(model, data, self.visual, geometry_data)
            with animation.at_frame(vis, frame) as scene:
                for obj, placement, extra in zip(
                    self.visual.geometryObjects, geometry_data.oMg, extras, strict=True
                ):
                    scene[f"{prefix}/{obj.name}"].set_transform(placement.homogeneous @ extra)
                if follow:
                    scene.set_transform(_scene_shift(log["head_position"][sample]))
                for i, side in enumerate(("left", "right")):
                    forces = {"true": log["contact_force_true"][sample, i]}
                    if estimated:
                        forces["estimate"] = log["support_force_estimate"][sample, i] + wheel_weight
                    for kind, force in forces.items():
                        pose = rotate.copy()
                        side_step = 0.02 if kind == "true" else -0.02  # [m] beside each other
                        pose[:3, 3] = wheels[sample, i] + np.array([0.0, side_step, 0.0])
                        arrow = scene[f"{prefix}_forces/{side}_{kind}"]
                        arrow.set_transform(pose)
                        arrow.set_property(
                            "scale", "vector3", [1.0, max(force, 0.0) / FORCE_SCALE, 1.0]
                        )


def _scene_shift(head: np.ndarray) -> np.ndarray:
    """The transform that brings the camera's aim to the world's origin.

    The aim: ``CAMERA_LEAD`` [m] ahead of the head, on its path, at half its height.
    """
    shift = np.eye(4)
    shift[:3, 3] = (-float(head[0]) - CAMERA_LEAD, -float(head[1]), -0.5 * float(head[2]))
    return shift


def _quiet_visualizer() -> meshcat.Visualizer:
    """A meshcat server on loopback, its banner kept off our output."""
    with contextlib.redirect_stdout(io.StringIO()):
        return meshcat.Visualizer()


def _stop(vis: meshcat.Visualizer) -> None:
    """Close our end at once, then stop the server.

    Nothing is left to linger over, whatever Ctrl-C interrupted.
    """
    socket = getattr(vis.window, "zmq_socket", None)
    if socket is not None:
        socket.close(linger=0)
    process = getattr(vis.window, "server_proc", None)
    if process is not None:
        process.terminate()
        process.wait(timeout=10)


def write_html(
    robot: RobotModel, logs: dict[str, RunLog], path: Path, options: ReplayOptions
) -> Path:
    """A self-contained offline HTML file of the replay (meshcat's static HTML)."""
    scene = ReplayScene(robot, logs)
    vis = _quiet_visualizer()
    try:
        scene.draw(vis, options)
        html = vis.static_html()
    finally:
        _stop(vis)
    return write_atomically(Path(path), lambda stream: stream.write(html))


def serve(
    robot: RobotModel,
    logs: dict[str, RunLog],
    options: ReplayOptions,
    announce: callable = print,
    duration: float | None = None,
) -> None:
    """Start a viewer on loopback, play, and keep serving until Ctrl-C (or ``duration`` s)."""
    scene = ReplayScene(robot, logs)
    vis = _quiet_visualizer()
    try:
        scene.draw(vis, options)
        announce(f"meshcat replay at {vis.url()} (Ctrl-C to stop)")
        started = time.monotonic()
        while duration is None or time.monotonic() - started < duration:
            time.sleep(0.2)
    except KeyboardInterrupt:
        announce("stopped")
    finally:
        _stop(vis)
