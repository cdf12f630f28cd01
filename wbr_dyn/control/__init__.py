"""Controllers.

The one interface (:mod:`.controller`), the registry by name (:mod:`.registry`), the paper's height
channel, DIABLO's balance, the suspensions.
"""
