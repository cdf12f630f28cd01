"""Fault scenarios' results and figures."""
