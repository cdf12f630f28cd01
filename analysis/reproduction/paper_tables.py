"""The paper's own result tables (Tables II-IV), shown beside ours.

These are the paper's published figures (Webots 2023a, DIABLO at full scale,
0.5 m/s, constant desired leg length), not results of this toolkit.
Experiment 1's text says 38.2% and 0.5660 m/s for the velocity P2P; the
table's 0.3660 m/s and 38.3% are the consistent pair, used here.
"""

EXPERIMENTS = {
    "slope": "Experiment 1: single slope (10 deg up, 1 m flat, 10 deg down)",
    "rugged": "Experiment 2: high-frequency rugged terrain",
    "sine": "Experiment 3: continuous sinusoidal undulation",
}

# experiment -> (quantity, metric) -> (baseline, proposed, improvement [%])
PAPER = {
    "slope": {
        ("z", "MAE"): (0.0103, 0.0032, 68.9),
        ("z", "RMSE"): (0.0143, 0.0049, 65.7),
        ("z", "P2P"): (0.0625, 0.0402, 35.7),
        ("v_z", "MAE"): (0.0157, 0.0144, 8.3),
        ("v_z", "RMSE"): (0.0538, 0.0354, 34.2),
        ("v_z", "P2P"): (0.5928, 0.3660, 38.3),
    },
    "rugged": {
        ("z", "MAE"): (0.0169, 0.0051, 69.8),
        ("z", "RMSE"): (0.0185, 0.0064, 65.4),
        ("z", "P2P"): (0.0793, 0.0406, 48.8),
        ("v_z", "MAE"): (0.0422, 0.0377, 10.7),
        ("v_z", "RMSE"): (0.0839, 0.0623, 25.7),
        ("v_z", "P2P"): (0.6357, 0.4530, 28.7),
    },
    "sine": {
        ("z", "MAE"): (0.0179, 0.0091, 49.2),
        ("z", "RMSE"): (0.0224, 0.0114, 49.1),
        ("z", "P2P"): (0.0849, 0.0520, 38.8),
        ("v_z", "MAE"): (0.0416, 0.0287, 31.0),
        ("v_z", "RMSE"): (0.0725, 0.0481, 33.7),
        ("v_z", "P2P"): (0.3861, 0.3311, 14.2),
    },
}

# The paper's claim (abstract, Section IV): position MAE and RMSE at least 49%
# better and P2P at least 35% better than the baseline, on every terrain.
CLAIMS = {("z", "MAE"): 49.0, ("z", "RMSE"): 49.0, ("z", "P2P"): 35.0}  # [%]
