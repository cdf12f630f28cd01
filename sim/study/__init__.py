"""Studies at scale: sweeps, random draws and Optuna tuning, on Dask, losing no run.

- :mod:`.study_file`: the study file (what varies, on which terrains, the objective);
- :mod:`.parameter_space`, :mod:`.terrain_cases`, :mod:`.objective`: its parts;
- :mod:`.run_spec`: a run and the hash that keys its results;
- :mod:`.run_task`: what a worker does with a run;
- :mod:`.executors`: Dask (LocalCluster or a scheduler) or serial;
- :mod:`.run_pool`: runs once each, skipped when done, retried once when failed;
- :mod:`.search`, :mod:`.trials`, :mod:`.study_runner`: grid, random and
  optimize, train and holdout, the table and the report.
"""
