"""Load your own wheeled biped's URDF into Pinocchio and check the paper's planar leg
against it: kinematics on random configurations, the contact force at rest.

    python examples/validate_your_urdf.py path/to/robot.urdf [--description roles.toml]

Without a path it checks the DIABLO that ships with wbr-dyn. Exits 1 if a check fails.
"""

import argparse
import sys

from wbr_dyn.model.leg_validation import LegValidationTolerances, validate_planar_leg
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.model.static_stance import compare_static_estimates


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("urdf", nargs="?", default=None, help="the robot's URDF")
    parser.add_argument("--description", default=None, help="its roles (default: beside it)")
    parser.add_argument("--samples", type=int, default=200, help="random configurations")
    args = parser.parse_args(argv)
    # its roles: the file given, else a TOML beside it, else its kinematic tree
    robot = load_robot_model(args.urdf, args.description)
    tolerances = LegValidationTolerances()
    results = validate_planar_leg(robot, samples=args.samples, seed=0, tolerances=tolerances)
    print(f"{robot.name}: wheel radius {robot.parameters.wheel_radius:.4f} m")
    for result in results:  # the planar leg against Pinocchio, each leg
        for quantity, unit, error, tolerance in result.checks(tolerances):
            print(f"  {result.side:5} {quantity:22} {error:.2e} {unit} (within {tolerance:g})")
    stances = compare_static_estimates(robot)  # the force estimate against the statics
    for stance in stances:
        print(
            f"  leg {stance.leg_length:.3f} m: estimate {stance.estimate_z:7.2f} N, "
            f"through the leg {stance.through_leg_force_z:7.2f} N"
        )
    ok = all(result.passed(tolerances) for result in results) and all(
        abs(stance.error) <= stance.tolerance for stance in stances
    )
    print("all checks passed" if ok else "some checks FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
