"""The robot.

Its URDF in Pinocchio, the planar leg of the paper, and the models the controllers are designed on
(the W-SDIP, the wheeled inverted pendulum).
"""
