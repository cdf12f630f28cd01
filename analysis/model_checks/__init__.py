"""Checks of the model.

The planar leg and its forces against Pinocchio, the closed chain, k1/k2 fitting,
transmissibility, the W-SDIP, the obstacle limits.
"""
