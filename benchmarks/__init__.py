"""Speed and memory figures of wbr-dyn, written to ``benchmarks/results.json``."""
