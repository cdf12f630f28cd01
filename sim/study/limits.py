"""How large a study may be, so that expanding it stays bounded in memory."""

# [-] the most runs a study may ask for: at about 2 s a run on two cores, more than a
# day. A larger one is several studies.
MAX_RUNS = 100_000
