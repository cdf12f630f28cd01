"""The parameter files of configs/ against the parameter tree they set."""

import dataclasses
from pathlib import Path

import pytest

from analysis.reproduction.reproduction_report import setup_sentence
from sim.scenario import RunParameters
from sim.sensors import SensorParameters
from wbr_dyn.overrides import apply_overrides, load_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_config_file_sets_names_of_a_run_s_tree(path, robot):
    """Each file's dotted names exist in the run's parameter tree and pass validation."""
    apply_overrides(RunParameters.defaults(robot), load_config(path))


def test_noise_free_sensors_zero_every_noise_of_the_sensor_model_and_nothing_else(robot):
    """Every ``*_noise`` field of SensorParameters is set to zero; the biases (zero by
    default) and the delay keep their defaults."""
    tree = apply_overrides(
        RunParameters.defaults(robot), load_config(CONFIGS / "noise_free_sensors.toml")
    )
    defaults = SensorParameters()
    for field in dataclasses.fields(SensorParameters):
        value = getattr(tree.sensors, field.name)
        if field.name.endswith("_noise"):
            assert value == 0.0, field.name
        else:
            assert value == getattr(defaults, field.name), field.name
    assert any(f.name.endswith("_noise") for f in dataclasses.fields(SensorParameters))


def _job(sensors: dict | None, overrides: dict) -> dict:
    job = {
        "robot": {"urdf": "diablo.urdf", "total_mass": 21.0},
        "simulator": {"engine": "pybullet", "version": "3", "time_step": 0.001},
        "speeds": [0.5],
        "leg_lengths": [0.2],
        "seeds": [0],
        "runs": 2,
        "overrides": overrides,
    }
    if sensors is not None:
        job["sensors"] = sensors
    return job


def test_the_report_says_which_sensors_and_parameters_a_job_ran_with():
    """A job whose every noise is zero says so and lists what it set; a noisy one, or one
    recorded before the job kept its sensors, gives its noise seed."""
    quiet = {"accelerometer_noise": 0.0, "gyro_noise": 0.0, "delay_steps": 1}
    text = setup_sentence(_job(quiet, {"sensors.gyro_noise": "0.0"}))
    assert "noise-free sensors" in text and "`sensors.gyro_noise=0.0`" in text
    noisy = setup_sentence(_job({**quiet, "gyro_noise": 2e-3}, {}))
    assert "sensor noise seed 0" in noisy and "Parameters set" not in noisy
    assert "sensor noise seed 0" in setup_sentence(_job(None, {}))
