"""The compiled step against the Python classes it mirrors (the reference).

Closed loops run both ways (``world.compiled``) and compared channel by channel, every
engine and paper terrain; the branches a paper terrain does not reach (the push's
refusal, the airborne mode) on runs that reach them; the kernel's pieces against the
Python functions they copy, on random inputs (the motors' clip beyond their bounds).
"""

import math
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sim.cli import main
from sim.compiled import numerics
from sim.compiled.compiled_controller import CompiledController, unsupported
from sim.compiled.controller_kernel import motors_clip
from sim.compiled.numerics import remainder
from sim.compiled.packing import kernel_arrays
from sim.compiled.sensors_kernel import sensors_read
from sim.fault_scenarios import fault_scenarios
from sim.runner import run
from sim.sensors import SensorParameters, Sensors
from wbr_dyn.control.controller import Observation
from wbr_dyn.control.curb_push import REFUSALS
from wbr_dyn.control.registry import make_controller
from wbr_dyn.control.shipped_controllers import SHIPPED as SHIPPED_CONTROLLERS
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.actuators import ActuatorModel, MotorLimits
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import StepTerrain

pytestmark = pytest.mark.simulation

TOLERANCE = 1e-9  # the issue's: equal channel by channel within 1e-9
SHIPPED = [name for name, *_ in SHIPPED_CONTROLLERS]
EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "crouching_baseline.py"


def _both(terrain, controller, overrides):
    python = run(terrain, controller, {**overrides, "world.compiled": False})
    compiled = run(terrain, controller, {**overrides, "world.compiled": True})
    return python, compiled


def _assert_equal_channels(python, compiled):
    assert python.status == compiled.status
    assert python.channels.keys() == compiled.channels.keys()
    for name, values in python.channels.items():
        assert values.shape == compiled.channels[name].shape, name
        difference = np.max(np.abs(values - compiled.channels[name]), initial=0.0)
        assert difference <= TOLERANCE, (name, difference)


@pytest.mark.parametrize("simulator", ["pybullet", "mujoco"])
@pytest.mark.parametrize(
    "terrain",  # CI's short form: rugged; make test-slow: all three
    [
        pytest.param("slope", marks=pytest.mark.slow),
        "rugged",
        pytest.param("sine", marks=pytest.mark.slow),
    ],
)
@pytest.mark.parametrize("controller", SHIPPED)
def test_compiled_and_python_logs_agree_within_1e_9_over_2_s(controller, terrain, simulator):
    python, compiled = _both(
        terrain, controller, {"world.simulator": simulator, "scenario.duration": 2.0}
    )
    assert round(python.time[-1], 9) == 2.0
    _assert_equal_channels(python, compiled)
    assert python.metadata["step"] == {
        "path": "python",
        "python_path_reason": "world.compiled is false",
        "loop": "python",
        "python_loop_reason": "world.compiled is false",
    }
    loop = {"mujoco": "", "pybullet": "pybullet is called from Python every step"}[simulator]
    assert compiled.metadata["step"] == {
        "path": "compiled",
        "python_path_reason": "",
        "loop": "python" if loop else "compiled",
        "python_loop_reason": loop,
    }


def test_a_refused_push_agrees():
    """A 5 cm curb at 0.2 m/s, past DIABLO's limit: the push grows, refuses and lets go."""
    curb = StepTerrain(step_height=0.05, top_length=0.5)
    python, compiled = _both(curb, "baseline", {"scenario.speed": 0.2, "world.simulator": "mujoco"})
    assert python["push_refusal"].max() in REFUSALS.values()
    assert python["push_torque"].max() > 1.0
    _assert_equal_channels(python, compiled)


@pytest.mark.parametrize("controller", ["admittance", "skyhook", "wiener-hold"])
def test_a_drop_agrees_through_the_airborne_mode_and_the_touchdown(controller):
    """The fault scenario ``dropped``: airborne, then a touchdown that resets the balance;
    the skyhook with its travel guard's impact damper on, the guard acting; the target
    stabilizer through its calibration standing and the landing's impact."""
    fault = fault_scenarios()["dropped"]
    overrides = {**fault.overrides, "controller.skyhook.settings.guard.impact_damping": True}
    if controller != "skyhook":
        del overrides["controller.skyhook.settings.guard.impact_damping"]
    python, compiled = _both(fault.terrain, controller, overrides)
    assert python["airborne"].max() == 1.0
    assert python["airborne"][-1] == 0.0
    if controller == "skyhook":
        assert python["stiff_blend"].max() > 0.0
    _assert_equal_channels(python, compiled)


def test_the_motors_clip_as_the_python_model_over_random_torques_and_speeds(robot):
    """Coupled wheel motors (c = 0.7 and -0.4) and bounds the samples cross on every side."""
    controller = make_controller("baseline", robot)
    motors = tuple(MotorLimits(10.0 + j, 4.0 + j, 20.0 + 5.0 * j) for j in range(6))
    left, right = controller._slots
    model = ActuatorModel(motors, ((left[1], left[2], 0.7), (right[1], right[2], -0.4)))
    controller._motors = model
    parameters, indices = kernel_arrays(controller)
    rng = np.random.default_rng(3)
    for _ in range(2000):
        torques = rng.normal(scale=8.0, size=6)
        speeds = rng.normal(scale=15.0, size=6)
        expected = model.clip(tuple(torques.tolist()), tuple(speeds.tolist()))
        clipped = torques.copy()
        motors_clip(parameters, indices, clipped, speeds)
        assert clipped.tolist() == list(expected)


@pytest.mark.parametrize("delay", [0, 1, 3])
def test_the_sensor_model_reads_as_the_python_one_to_the_bit(delay):
    """The same seed's noise, the orientation's small rotation and the delay's ring, on
    random readings (6 joints), against ``Sensors.read``."""
    parameters = replace(SensorParameters(), delay_steps=delay, gyro_bias=(0.01, -0.02, 0.03))
    python, compiled = Sensors(parameters, seed=4), Sensors(parameters, seed=4)
    ring = np.zeros((delay + 1, 28))
    ring_state = np.zeros(2, dtype=np.int64)
    out = np.empty(28)
    rng = np.random.default_rng(5)
    for _ in range(1500):  # past a block of 1024 rows
        true = rng.normal(size=28)
        true[18:22] /= np.linalg.norm(true[18:22])  # a unit quaternion
        values = true.tolist()
        expected = python.read(
            tuple(values[0:6]), tuple(values[6:12]), tuple(values[12:18]),
            tuple(values[18:22]), tuple(values[22:25]), tuple(values[25:28]),
        )  # fmt: skip
        index = compiled.advance()  # first: it may draw a new block
        sensors_read(ring, ring_state, compiled.block[index], true, out)
        assert out.tolist() == [
            *expected.joint_positions, *expected.joint_velocities, *expected.joint_torques,
            *expected.orientation, *expected.angular_velocity, *expected.linear_acceleration,
        ]  # fmt: skip


def test_the_kernels_cache_is_kept_per_version_of_their_sources(tmp_path):
    """numba checks only a function's own file: an edit to any kernel module must move
    the cache, or a caller would keep a callee's old machine code."""
    package = Path(numerics.__file__).parent
    assert numerics.CACHE.name == numerics.fingerprint(package)
    copy = tmp_path / "compiled"
    shutil.copytree(package, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = numerics.fingerprint(copy)
    assert before == numerics.fingerprint(package)
    callee = copy / "height_kernel.py"
    callee.write_text(callee.read_text().replace("FOLDED_LENGTH = 1e-6", "FOLDED_LENGTH = 2e-6"))
    assert numerics.fingerprint(copy) != before


def test_remainder_is_pythons_to_the_bit_and_at_its_ties():
    rng = np.random.default_rng(0)
    samples = [*rng.normal(scale=20.0, size=5000), *(k * math.pi for k in range(-9, 10))]
    for x in samples:  # k pi: the half-way ties of x mod 2 pi, to the even multiple
        assert remainder(x, math.tau) == math.remainder(x, math.tau)
    assert math.copysign(1.0, remainder(-0.0, math.tau)) == -1.0


def test_a_plugin_runs_unchanged_on_the_python_path_as_the_log_says(tmp_path):
    out = tmp_path / "crouch.npz"
    result = CliRunner().invoke(
        main,
        [
            "--plugin", str(EXAMPLE), "run", "--controller", "crouching-baseline",
            "--duration", "0.2", "--set", "world.compiled=true", "--out", str(out),
        ],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert RunLog.load(out).metadata["step"] == {
        "path": "python",
        "python_path_reason": "CrouchingBaseline is not a shipped controller",
        "loop": "python",
        "python_loop_reason": "CrouchingBaseline is not a shipped controller",
    }
    assert unsupported(object()) == "object is not a shipped controller"
    with pytest.raises(ParameterError, match=r"^no compiled step: object is not a shipped"):
        CompiledController(object())  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("controller", "period"),
    [
        ("admittance", "the admittance sampling time T = 0.001 s"),
        ("wiener-target", "the target design's sampling time 0.001 s"),
    ],
)
def test_a_bad_period_and_a_leg_length_command_that_is_not_finite_are_refused_as_in_python(
    robot, controller, period
):
    compiled = CompiledController(make_controller(controller, robot))
    python = make_controller(controller, robot)
    observation = _standing_observation()
    for built in (python, compiled):
        with pytest.raises(ParameterError) as error:
            built.step(observation, 0.002)
        assert str(error.value) == f"dt = 0.002 s differs from {period}; allowed within 1%"
    observation.leg_length_command = math.nan
    messages = []
    for built in (python, compiled):
        with pytest.raises(ParameterError) as error:
            built.step(observation, 0.001)
        messages.append(str(error.value))
    assert messages[0] == messages[1]
    assert messages[0].startswith("leg length command must be finite, got nan m")


def _standing_observation():
    return Observation(
        (0.0,) * 6, (0.0,) * 6, (0.0,) * 6, (0.0, 0.0, 0.0, 1.0), (0.0,) * 3, (0.0, 0.0, 9.81)
    )
