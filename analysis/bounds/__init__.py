"""What a controller can reach: the causal bound, and the target stabilizer's prediction.

The controllers' comparison and the reproduction's report measure the stabilizers
against them.
"""
