"""The optimal active suspension: the LQR of the two-mass W-SDIP as a suspension law.

:func:`~wbr_dyn.control.quarter_car.suspension_gain` gives u = -K x on the state
[i, d, v_s, e, v_u] of :mod:`~wbr_dyn.control.quarter_car`, built from the URDF's
masses (sprung: what the legs carry; unsprung: the two wheels) and a tyre
stiffness. Written with the sensors' quantities (v_u = v_s - Ld):

    u = -K_i i - K_d d - (K_vs + K_vu) v_s + K_vu Ld - K_e e,

which is the law of :mod:`~wbr_dyn.control.suspension` with k = K_d, k_i = K_i,
c_p = -K_vu, c_sky = K_vs + K_vu. The tyres' deflection e is left out
(K_e = 0): the robot has no sensor of it, and PyBullet's wheels are rigid;
:meth:`LqrSuspensionParameters.law` checks that the quarter car stays
stable without it. v_s is the complementary filter's estimate.

**Default weights** (largest acceptable values, ours): head acceleration
1 m/s^2 (a tenth of g), head velocity 0.05 m/s, leg travel 20 mm, its integral
50 mm s, tyre deflection 2 mm, leg force 100 N for both legs.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ParameterError
from ..model.robot_model import RobotModel
from ..model.robot_parameters import RobotParameters
from ..validation import require_positive
from . import design_rules
from .quarter_car import QuarterCarModel, SuspensionWeights, closed_loop, suspension_gain
from .suspension import SuspensionLaw, SuspensionSettings


@dataclass(frozen=True)
class LqrSuspensionParameters:
    """Design of the LQR suspension (ours; see the module doc)."""

    weights: SuspensionWeights = field(default_factory=SuspensionWeights)
    tyre_stiffness: float = 6.0e4  # [N/m] both wheels (PyBullet's are stiffer)
    settings: SuspensionSettings = field(default_factory=SuspensionSettings)

    def __post_init__(self) -> None:
        require_positive("tyre_stiffness", self.tyre_stiffness)

    @classmethod
    def for_robot(cls, robot: RobotModel) -> "LqrSuspensionParameters":
        """The defaults for ``robot`` (:mod:`~wbr_dyn.control.design_rules`).

        Lengths and speeds of the weights scaled, the leg force a share of the carried weight, the
        tyres from the robot's weight.
        """
        scale = design_rules.length_scale(robot)
        written = SuspensionWeights()
        weights = SuspensionWeights(
            head_velocity=written.head_velocity * math.sqrt(scale),
            travel=written.travel * scale,
            travel_integral=written.travel_integral * scale * math.sqrt(scale),
            tyre_deflection=written.tyre_deflection * scale,
            force=design_rules.LQR_FORCE_SHARE * design_rules.carried_weight(robot),
        )
        return cls(
            weights=weights,
            tyre_stiffness=design_rules.tyre_stiffness(robot),
            settings=SuspensionSettings.for_robot(robot),
        )

    def model(self, robot: RobotParameters) -> QuarterCarModel:
        """The quarter car of ``robot``."""
        return QuarterCarModel(
            sprung_mass=robot.supported_mass,
            unsprung_mass=2.0 * robot.wheel_mass,
            tyre_stiffness=self.tyre_stiffness,
        )

    def gain(self, robot: RobotParameters) -> np.ndarray:
        """The full LQR gain K (order of ``quarter_car.STATES``)."""
        return suspension_gain(self.model(robot), self.weights)

    def law(self, robot: RobotParameters) -> SuspensionLaw:
        """The implemented law: K without the tyre term, in the suspension's gains."""
        k_i, k_d, k_vs, _, k_vu = self.gain(robot)[0]
        implemented = np.array([[k_i, k_d, k_vs, 0.0, k_vu]])
        poles = np.linalg.eigvals(closed_loop(self.model(robot), implemented)[0])
        if np.max(poles.real) >= 0.0:
            raise ParameterError(
                f"these weights give an LQR that is unstable without the tyre term "
                f"(poles {np.round(poles, 2)}); allowed: weights whose truncated loop is stable"
            )
        try:
            return SuspensionLaw(
                spring=float(k_d),
                integral=float(k_i),
                passive_damping=float(-k_vu),
                sky_damping=float(k_vs + k_vu),
                settings=self.settings,
            )
        except ParameterError as error:
            raise ParameterError(
                f"these weights give an LQR gain K = {np.round([k_i, k_d, k_vs, k_vu], 1)} "
                f"that is not a passive-plus-skyhook law ({error})"
            ) from None
