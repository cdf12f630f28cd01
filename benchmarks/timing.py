"""Timing helper: microseconds per call, robust to a busy machine."""

import statistics
import timeit
from collections.abc import Callable


def microseconds_per_call(function: Callable[[], object], repeat: int = 7) -> dict[str, float]:
    """Median and best of ``repeat`` timing rounds [us per call].

    Each round calls ``function`` enough times to last about 0.2 s.
    """
    timer = timeit.Timer(function)
    number, _ = timer.autorange()
    number = max(number, 1)
    rounds = [t / number * 1e6 for t in timer.repeat(repeat=repeat, number=number)]
    return {
        "median_us": statistics.median(rounds),
        "best_us": min(rounds),
        "calls_per_round": number,
    }
