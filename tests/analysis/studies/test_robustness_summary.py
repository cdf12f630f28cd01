"""The stress matrix's summary: families from labels, outcomes counted by hand."""

import pytest

from analysis.studies.robustness_summary import (
    family_rows,
    label_fields,
    stall_rows,
    terrain_family,
)


@pytest.mark.parametrize(
    ("label", "family"),
    [
        ("step[step_height=0.03]", "curb"),
        ("step[side=left,step_height=0.02]", "curb, one wheel"),
        ("step[step_height=-0.01,top_length=0.05]", "pothole"),
        ("ledge[ledge_height=-0.05]", "drop-off"),
        ("ledge[ledge_height=0.02,side=right]", "ledge up, one wheel"),
        ("slope[angle=0.1745,ramp_length=2]", "ramp"),
        ("rugged[bump_height=0.03,spacing=0.05]", "rugged"),
        ("slope", "ramp"),
    ],
)
def test_a_label_names_its_family(label, family):
    assert terrain_family(label) == family


def test_label_fields_read_what_the_study_wrote():
    assert label_fields("sine[amplitude=0.01,wavelength=0.2,cycles=2]") == (
        "sine",
        {"amplitude": "0.01", "wavelength": "0.2", "cycles": "2"},
    )


def _run(key, terrain, speed, status, pitch, controller="skyhook"):
    common = {"key": key, "controller": controller, "terrain": terrain, "speed": speed}
    common |= {"seed": 0, "status": status, "outcome": "ok"}
    return [
        {**common, "quantity": "z", "metric": "RMSE", "reference": "lowpass", "value": 0.01},
        {**common, "quantity": "max_pitch", "metric": "value", "reference": "", "value": pitch},
    ]


def test_outcomes_are_counted_and_the_mildest_fall_named():
    rows = (
        _run("a", "step[step_height=0.06]", 0.5, "fell", 1.2)
        + _run("b", "step[step_height=0.04]", 1.0, "fell", 1.1)
        + _run("c", "step[step_height=0.04]", 0.8, "fell", 0.9)
        + _run("d", "step[step_height=0.02]", 1.0, "completed", 0.05)
        + _run("e", "step[step_height=-0.02,top_length=0.2]", 1.0, "stopped-short", 0.02)
        + _run("f", "step[step_height=-0.04,top_length=0.2]", 0.2, "stalled", 0.03)
    )
    found = {row[1]: row for row in family_rows(rows)}
    assert found["curb"] == (
        "skyhook",
        "curb",
        "4",
        "1",
        "3",
        "0",
        "0",
        "0",
        "1.200",
        "step[step_height=0.04] at 0.8 m/s",
    )
    assert found["pothole"][2:7] == ("2", "0", "0", "1", "1")
    assert found["pothole"][-1] == "-"


def test_the_stalled_cells_are_listed_mildest_first_with_each_controllers_share():
    """Three controllers, three cells: the 4 cm curb at 0.5 m/s stalls one run of two for
    skyhook and none for the baseline, the 6 cm curb at 0.2 m/s both of each, the 2 cm
    curb nothing (left out); the milder curb comes first; a controller with no run in a
    cell shows "-" there."""
    rows = (
        _run("a", "step[step_height=0.06]", 0.2, "stalled", 0.01)
        + _run("b", "step[step_height=0.06]", 0.2, "stalled", 0.01)
        + _run("c", "step[step_height=0.06]", 0.2, "stalled", 0.01, "baseline")
        + _run("d", "step[step_height=0.06]", 0.2, "stalled", 0.01, "baseline")
        + _run("e", "step[step_height=0.04]", 0.5, "stalled", 0.01)
        + _run("f", "step[step_height=0.04]", 0.5, "completed", 0.01)
        + _run("g", "step[step_height=0.04]", 0.5, "completed", 0.01, "baseline")
        + _run("h", "step[step_height=0.02]", 0.5, "completed", 0.01)
        + _run("i", "step[step_height=0.06]", 0.2, "completed", 0.01, "admittance")
    )
    headers, found = stall_rows(rows)
    assert headers == ("family", "cell", "skyhook", "baseline", "admittance")
    assert found == [
        ("curb", "step[step_height=0.04] at 0.5 m/s", "1 of 2", "0 of 1", "-"),
        ("curb", "step[step_height=0.06] at 0.2 m/s", "2 of 2", "2 of 2", "0 of 1"),
    ]
