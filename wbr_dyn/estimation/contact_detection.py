"""Ground contact detection from accelerations (Section III-A-1, Table I).

Inputs, per leg and step:

- ``head_vertical_acceleration`` zdd [m/s^2]: the head accelerometer's
  reading along the world vertical, a specific force that reads +g at rest.
  "zdd = g" means "the head is not accelerating".
- ``wheel_acceleration_z`` a_z [m/s^2]: the wheel centre's acceleration in the
  leg's base frame {O} from eq. (4), positive up (the wheel accelerating
  towards the hip, the leg retracting).

Each is classed as below, equal to or above its reference (g for zdd, 0 for
a_z) with a tolerance band, since "=" on measured accelerations needs one.

**Decision on Table I.** Its "Contact Status" column contradicts the bullet
rules above it in two rows, (zdd > g, a_z < 0) and (zdd > g, a_z = 0). We
follow the bullet rules, which agree with the table's "Force Estimation"
column: on the ground in exactly (zdd > g, a_z < 0), (zdd < g, a_z > 0) and
(zdd = g, a_z = 0); off the ground in the other six cases.

Both signals can be low-pass filtered, and the decision is debounced: it
switches to "off the ground" only after the raw rules have said so for
``off_ground_confirm_time`` and back only after ``touchdown_confirm_time``.
The detector starts on the ground. A NaN or infinite sample is ignored: the
filters and the decision hold, and :attr:`last_sample_valid` says so.
"""

import math
from dataclasses import dataclass

from ..validation import require_nonnegative, require_positive
from .low_pass_filter import LowPassFilter

BELOW, EQUAL, ABOVE = -1, 0, 1

# (zdd class, a_z class) -> on the ground, after the paper's bullet rules.
TABLE_I_ON_GROUND = {
    (ABOVE, ABOVE): False,  # picked up: leg retracting, head pushed up
    (ABOVE, BELOW): True,  # Table I's status column says "off"; bullets and "Required" say on
    (ABOVE, EQUAL): False,  # picked up in a static posture (Table I's status says "on")
    (BELOW, ABOVE): True,
    (BELOW, BELOW): False,  # free fall: head falling, leg extending
    (BELOW, EQUAL): False,  # free fall
    (EQUAL, ABOVE): False,  # placed on a platform
    (EQUAL, BELOW): False,  # passively supported
    (EQUAL, EQUAL): True,  # standing or driving steadily
}


@dataclass(frozen=True)
class ContactDetectionParameters:
    """Tolerance bands, filter and debounce of the Table I rules."""

    head_acceleration_band: float = 2.0  # [m/s^2] |zdd - g| within it counts as "zdd = g"
    wheel_acceleration_band: float = 2.0  # [m/s^2] |a_z| within it counts as "a_z = 0"
    filter_cutoff: float = 20.0  # [Hz] first-order low-pass on zdd and a_z; 0 = off
    off_ground_confirm_time: float = 0.010  # [s] raw "off" must last this long
    touchdown_confirm_time: float = 0.020  # [s] raw "on" must last this long
    gravity: float = 9.81  # [m/s^2]

    def __post_init__(self) -> None:
        require_positive("head_acceleration_band", self.head_acceleration_band)
        require_positive("wheel_acceleration_band", self.wheel_acceleration_band)
        require_nonnegative("filter_cutoff", self.filter_cutoff)
        require_nonnegative("off_ground_confirm_time", self.off_ground_confirm_time)
        require_nonnegative("touchdown_confirm_time", self.touchdown_confirm_time)
        require_positive("gravity", self.gravity)


def classify(value: float, reference: float, band: float) -> int:
    """BELOW, EQUAL or ABOVE: ``value`` against ``reference`` +/- ``band``.

    The band edges count as EQUAL.
    """
    if value > reference + band:
        return ABOVE
    if value < reference - band:
        return BELOW
    return EQUAL


def table_i_on_ground(
    head_vertical_acceleration: float,
    wheel_acceleration_z: float,
    parameters: ContactDetectionParameters,
) -> bool:
    """The raw Table I decision for one sample, without filter or debounce."""
    key = (
        classify(head_vertical_acceleration, parameters.gravity, parameters.head_acceleration_band),
        classify(wheel_acceleration_z, 0.0, parameters.wheel_acceleration_band),
    )
    return TABLE_I_ON_GROUND[key]


class ContactDetector:
    """Table I with filtered inputs and a debounced decision, for one leg."""

    __slots__ = (
        "_head_filter",
        "_pending_time",
        "_wheel_filter",
        "last_sample_valid",
        "on_ground",
        "parameters",
        "raw_on_ground",
    )

    def __init__(self, parameters: ContactDetectionParameters | None = None) -> None:
        self.parameters = parameters or ContactDetectionParameters()
        self._head_filter = LowPassFilter(self.parameters.filter_cutoff)
        self._wheel_filter = LowPassFilter(self.parameters.filter_cutoff)
        self.reset()

    def reset(self) -> None:
        """Back on the ground, filters empty."""
        self._head_filter.reset()
        self._wheel_filter.reset()
        self._pending_time = 0.0
        self.on_ground = True
        self.raw_on_ground = True
        self.last_sample_valid = True

    def step(
        self, head_vertical_acceleration: float, wheel_acceleration_z: float, dt: float
    ) -> bool:
        """Update with one sample [m/s^2] taken ``dt`` [s] after the last; True on the ground."""
        if not (math.isfinite(head_vertical_acceleration) and math.isfinite(wheel_acceleration_z)):
            self.last_sample_valid = False
            return self.on_ground
        self.last_sample_valid = True
        params = self.parameters
        zdd = self._head_filter.update(head_vertical_acceleration, dt)
        a_z = self._wheel_filter.update(wheel_acceleration_z, dt)
        self.raw_on_ground = raw = table_i_on_ground(zdd, a_z, params)
        if raw == self.on_ground:
            self._pending_time = 0.0
            return self.on_ground
        self._pending_time += dt
        confirm = params.touchdown_confirm_time if raw else params.off_ground_confirm_time
        if self._pending_time >= confirm - 1e-12:
            self.on_ground = raw
            self._pending_time = 0.0
        return self.on_ground
