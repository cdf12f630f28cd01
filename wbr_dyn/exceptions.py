"""The one exception family of wbr-dyn.

Every error the library raises on bad input derives from :class:`WbrDynError`,
so a caller (the ``wbr`` CLI among them) can catch bad input in one place and
report it in one line. Messages say what was wrong, the value, and what is
allowed.
"""


class WbrDynError(Exception):
    """Base class of every error wbr-dyn raises on bad input."""


class UrdfError(WbrDynError):
    """A robot description is missing, malformed, or lacks what wbr-dyn needs."""


class ParameterError(WbrDynError, ValueError):
    """A parameter is out of its allowed range (negative mass, NaN gain, ...)."""


class SingularLegError(WbrDynError, ArithmeticError):
    """The leg Jacobian is too close to singular (straight or folded leg)."""


class TerrainError(WbrDynError):
    """A terrain name or file is unknown or malformed."""


class RunLogError(WbrDynError):
    """A run log is missing, corrupt, foreign, or lacks a channel."""


class RunFailedError(WbrDynError):
    """A run of a set raised, and raised again when tried once more."""
