"""The source files a study's run executes, for its cache key.

A run executes the library (``wbr_dyn``: model, estimation, control, terrain;
all of it, since the registry imports controllers by name) and the modules of
``sim`` and ``analysis`` that :mod:`sim.study.run_task` imports, directly or
through others, at the top of a file or inside a function: the runner, the
engines, the sensors and the rows a run's results hold. Report, figure, CLI
and docs code is not among them, so editing it keeps a study's runs.
"""

import ast
from pathlib import Path

ENTRY = "sim.study.run_task"  # the module a study's worker runs a run through
LIBRARY = "wbr_dyn"
PACKAGES = ("wbr_dyn", "sim", "analysis")


def module_files(root: Path) -> dict[str, Path]:
    """Every module of the packages under ``root``, by dotted name."""
    files = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            files[".".join(parts)] = path
    return files


def imported(module: str, path: Path) -> set[str]:
    """The dotted names ``module`` imports anywhere in its file, relative ones resolved.

    ``from a import b`` gives a and a.b: b may be a module.
    """
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            names.add(target)
            names.update(f"{target}.{alias.name}" for alias in node.names)
    return names


def run_sources(root: Path) -> list[Path]:
    """The files under ``root`` (the folder holding the packages) a run executes, sorted.

    Every module of the library, and the closure of :data:`ENTRY`'s imports, each
    module's packages' ``__init__`` included (importing a module runs them).
    """
    files = module_files(root)
    seen: set[str] = set()
    todo = [ENTRY, *(name for name in files if name.split(".")[0] == LIBRARY)]
    while todo:
        module = todo.pop()
        if module in seen or module not in files:
            continue
        seen.add(module)
        parts = module.split(".")
        todo.extend(".".join(parts[:end]) for end in range(1, len(parts)))
        todo.extend(imported(module, files[module]))
    return sorted(files[name] for name in seen)
