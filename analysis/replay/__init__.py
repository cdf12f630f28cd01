"""Replaying a run's log in meshcat."""
