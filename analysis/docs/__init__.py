"""The docs' generated tables: every number in ``README.md`` and ``docs/`` comes from here.

Pages hold blocks between ``<!-- generated: NAME -->`` and ``<!-- end generated -->``;
``python -m analysis.docs build`` (``make docs``) rewrites each block from the
result files in ``docs/results/`` (and ``benchmarks/results.json``), which the
commands write (``make results``, ``make bench``); ``check`` says which blocks
differ from what the files give, and exits 1 if any does.
"""
