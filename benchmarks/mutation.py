"""``make mutate``: mutation testing of the modules that compute physics, metrics,
references and run outcomes, and each module's score in a result file.

mutmut (``[tool.mutmut]`` in ``pyproject.toml`` names the modules) changes one
thing at a time in a copy of the packages (``mutants/``, a sign, a comparison,
a constant, an argument) and runs the tests that reach the changed function;
a mutant the tests still pass on survived. The score of a module is the share
of its mutants killed (a test failed, or timed out), over those checked:

    score = (killed + timeout) / (killed + timeout + survived + no tests).

Each survivor is listed with its change, and with its verdict from
``tests/mutation_verdicts.toml`` where one is given (``equivalent``: no
behaviour changes; ``gap``: a test is owed). Not part of CI: it takes hours on two
cores, so it runs in parts (``patterns``): a run rewrites its modules' entries in the
result file, each dated, and keeps the others' as an earlier run left them. Each run
is logged with its patterns, its wall time (mutmut's pass that maps tests to functions
included) and how many of its mutants hold a result after it.
"""

import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from collections import Counter
from datetime import UTC, datetime
from fnmatch import fnmatch
from importlib import metadata
from pathlib import Path

from mutmut.stats import status_by_exit_code

ROOT = Path(__file__).resolve().parent.parent
MUTANTS = ROOT / "mutants"
VERDICTS = ROOT / "tests" / "mutation_verdicts.toml"
KILLED = ("killed", "timeout", "caught by type check")
CHECKED = (*KILLED, "survived", "no tests")


# One BLAS thread per mutant: each worker is a process of its own, and two workers whose
# BLAS each spins two threads on two cores slow every small solve many times over.
SINGLE_THREADED = {
    name: "1" for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
}


def _mutmut(*arguments: str) -> subprocess.CompletedProcess[str]:
    script = Path(sys.executable).with_name("mutmut")
    return subprocess.run(
        [str(script), *arguments],
        cwd=ROOT,
        env={**os.environ, **SINGLE_THREADED},
        capture_output=True,
        text=True,
        check=False,
    )


def _module(meta: Path) -> str:
    """The dotted module a ``mutants/.../name.py.meta`` file records."""
    relative = meta.relative_to(MUTANTS).with_suffix("").with_suffix("")
    return ".".join(relative.parts)


def _change(name: str) -> str:
    """The lines mutant ``name`` changes, as ``-old`` / ``+new``."""
    shown = _mutmut("show", name).stdout.splitlines()
    return "\n".join(
        line.strip() for line in shown if line[:1] in "+-" and not line.startswith(("+++", "---"))
    )


def checked(patterns: tuple[str, ...] = ()) -> int:
    """How many mutants ``mutants/`` holds a result for (of those ``patterns`` name)."""
    return sum(
        code is not None and (not patterns or any(fnmatch(name, p) for p in patterns))
        for meta in MUTANTS.rglob("*.meta")
        for name, code in json.loads(meta.read_text())["exit_code_by_key"].items()
    )


def collect(patterns: tuple[str, ...] = ()) -> dict[str, object]:
    """Each module's counts and score, and each survivor with its change and verdict.

    ``patterns``: only the modules with a mutant they name (a partial run's own; mutmut
    forgets the results its changed tests reach everywhere, and the other modules keep
    their entries from the run that checked them whole).
    """
    verdicts = tomllib.loads(VERDICTS.read_text()) if VERDICTS.is_file() else {}
    modules: dict[str, dict[str, object]] = {}
    survivors = []
    for meta in sorted(MUTANTS.rglob("*.meta")):
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        if not any(code is not None for code in codes.values()):
            continue  # not run
        if patterns and not any(fnmatch(n, p) for n in codes for p in patterns):
            continue  # not this run's
        statuses = {name: status_by_exit_code[code] for name, code in codes.items()}
        counts = Counter(statuses.values())
        checked = sum(counts[status] for status in CHECKED)
        killed = sum(counts[status] for status in KILLED)
        modules[_module(meta)] = {
            "mutants": len(codes),
            **{status: counts[status] for status in CHECKED},
            "not checked": counts["not checked"],  # a run stopped before them
            "score": killed / checked if checked else None,
        }
        for name in sorted(n for n, s in statuses.items() if s in ("survived", "no tests")):
            verdict = verdicts.get(name, {})
            survivors.append(
                {
                    "name": name,
                    "status": statuses[name],
                    "change": _change(name),
                    "verdict": verdict.get("verdict", ""),
                    "why": verdict.get("why", ""),
                }
            )
    metas = list(MUTANTS.rglob("*.meta"))
    ran = max((meta.stat().st_mtime for meta in metas), default=0.0)  # the run's last result
    date = datetime.fromtimestamp(ran, UTC).isoformat(timespec="seconds")
    tool = f"mutmut {metadata.version('mutmut')}"
    for entry in modules.values():
        entry["date"], entry["tool"] = date, tool
    return {"modules": modules, "survivors": survivors}


def _of(name: str, module: str) -> bool:
    return name.startswith(module + ".")


def _exists(module: str) -> bool:
    """A module of the source tree still there (one renamed or removed has no score)."""
    return (ROOT / (module.replace(".", "/") + ".py")).is_file()


def merged(previous: dict[str, object], record: dict[str, object]) -> dict[str, object]:
    """``record`` over ``previous``: its modules' entries and survivors replace theirs, and
    the modules it did not run keep theirs (dated by their own run; a file written
    before entries were dated gives them its own date and tool), unless they are gone
    from the source tree."""
    fresh: dict = record["modules"]  # type: ignore[assignment]
    kept = {}
    for module, entry in previous.get("modules", {}).items():  # type: ignore[union-attr]
        if module not in fresh and _exists(module):
            entry.setdefault("date", previous.get("date", ""))
            entry.setdefault("tool", previous.get("tool", ""))
            kept[module] = entry
    survivors = [
        s
        for s in previous.get("survivors", [])  # type: ignore[union-attr]
        if any(_of(s["name"], module) for module in kept)
    ]
    return {
        "runs": [*previous.get("runs", []), *record.get("runs", [])],  # type: ignore[misc]
        "modules": dict(sorted({**kept, **fresh}.items())),
        "survivors": sorted(
            survivors + record["survivors"],  # type: ignore[operator]
            key=lambda s: s["name"],
        ),
    }


def with_verdicts(record: dict[str, object]) -> None:
    """Each survivor's verdict and reason as ``tests/mutation_verdicts.toml`` gives them now,
    those a partial run kept from an earlier one included."""
    verdicts = tomllib.loads(VERDICTS.read_text()) if VERDICTS.is_file() else {}
    for survivor in record["survivors"]:  # type: ignore[attr-defined]
        verdict = verdicts.get(survivor["name"], {})
        survivor["verdict"], survivor["why"] = verdict.get("verdict", ""), verdict.get("why", "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "patterns",
        nargs="*",
        help="mutant names to run, with * (e.g. 'wbr_dyn.estimation.*'; default: all)",
    )
    parser.add_argument("--workers", type=int, default=2, help="parallel mutants")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "results" / "mutation.json")
    parser.add_argument(
        "--report-only", action="store_true", help="report what mutants/ holds, run nothing"
    )
    args = parser.parse_args()
    runs = []
    if not args.report_only:
        start = time.monotonic()
        done = _mutmut("run", "--max-children", str(args.workers), *args.patterns)
        if done.returncode != 0:
            sys.exit(f"mutmut run failed ({done.returncode}):\n{done.stdout[-2000:]}{done.stderr}")
        runs.append(
            {
                "date": datetime.now(UTC).isoformat(timespec="seconds"),
                "patterns": args.patterns or ["*"],
                "workers": args.workers,
                "seconds": round(time.monotonic() - start, 1),  # the stats pass included
                # its mutants with a result after it (mutmut forgets, before it runs, the
                # results its changed tests reach, so a difference could go negative)
                "checked": checked(tuple(args.patterns)),
            }
        )
    record = {"runs": runs, **collect(tuple(args.patterns))}
    if args.out.is_file():
        record = merged(json.loads(args.out.read_text()), record)
    with_verdicts(record)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    temporary = args.out.with_suffix(".tmp")
    temporary.write_text(json.dumps(record, indent=1) + "\n")
    temporary.replace(args.out)
    for module, entry in record["modules"].items():  # type: ignore[union-attr]
        score = entry["score"]
        print(
            f"{module}: {entry['mutants']} mutants, score {score:.0%}"
            if score is not None
            else module
        )
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
