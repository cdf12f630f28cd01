"""The import graph of the three packages, read from their source (every import, the
ones inside functions too): the layering the README states, in its words, and no
circles."""

from pathlib import Path

import pytest

from sim.study.source_closure import PACKAGES, imported, module_files

ROOT = Path(__file__).resolve().parent.parent
ENGINES = ("pybullet", "mujoco")
# The README's sentence, which the tests below hold the imports to.
LAYERING = (
    "Dependencies point one way: `analysis` builds on `wbr_dyn`, and `sim` on both; "
    "`wbr_dyn` imports neither, `analysis` imports neither `sim` nor an engine, and no "
    "module imports one that imports it back."
)


def _scan() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(each module's imports among the packages, each module's other top-level imports),
    read by the same parser as the study cache key's (``sim.study.source_closure``)."""
    files = module_files(ROOT)
    graph, external = {}, {}
    for module, path in files.items():
        names = imported(module, path)
        graph[module] = {name for name in names if name in files} - {module}
        external[module] = {name.split(".")[0] for name in names} - set(PACKAGES)
    return graph, external


GRAPH, EXTERNAL = _scan()


def _in(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


@pytest.mark.parametrize(
    ("package", "forbidden"),
    [
        ("wbr_dyn", ("sim", "analysis")),
        ("analysis", ("sim",)),
    ],
)
def test_a_layer_imports_no_layer_above_it(package, forbidden):
    bad = sorted(
        f"{module} -> {target}"
        for module, targets in GRAPH.items()
        if _in(module, package)
        for target in targets
        if any(_in(target, name) for name in forbidden)
    )
    assert bad == []


@pytest.mark.parametrize("package", ["wbr_dyn", "analysis"])
def test_only_sim_imports_an_engine(package):
    bad = sorted(
        f"{module} -> {name}"
        for module, names in EXTERNAL.items()
        if _in(module, package)
        for name in names
        if name in ENGINES
    )
    assert bad == []


def test_the_library_imports_no_plotting_nor_viewer():
    bad = sorted(
        f"{module} -> {name}"
        for module, names in EXTERNAL.items()
        if _in(module, "wbr_dyn")
        for name in names
        if name in ("matplotlib", "meshcat")
    )
    assert bad == []


def test_no_import_circles():
    """Tarjan's strongly connected components of the module graph: each is one module
    (a package's ``__init__`` importing its own submodules is not a circle)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    circles: list[list[str]] = []

    def edges(module: str) -> set[str]:
        return {t for t in GRAPH[module] if not _in(t, module) and not _in(module, t)}

    def visit(module: str) -> None:
        index[module] = low[module] = len(index)
        stack.append(module)
        on_stack.add(module)
        for target in edges(module):
            if target not in index:
                visit(target)
                low[module] = min(low[module], low[target])
            elif target in on_stack:
                low[module] = min(low[module], index[target])
        if low[module] == index[module]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == module:
                    break
            if len(component) > 1:
                circles.append(sorted(component))

    for module in sorted(GRAPH):
        if module not in index:
            visit(module)
    assert circles == [], circles


def test_the_readme_states_the_layering_these_tests_enforce():
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert LAYERING in readme


def test_the_user_facing_modules_load_no_research_module():
    """Every module outside ``analysis.research`` and the docs generator (``analysis.docs``,
    which renders the research pages too) imported in a fresh interpreter: of the research
    room only the ``wbr research`` group's module is loaded (it imports its commands'
    modules when one runs); the rest is imported only when research is asked for
    (``wbr reproduce --research``, ``wbr research ...``)."""
    import subprocess
    import sys

    modules = sorted(
        m
        for m in GRAPH
        if not _in(m, "analysis.research") and not _in(m, "analysis.docs") and m != "sim.__main__"
    )
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        "print(sorted(m for m in sys.modules if m.startswith('analysis.research.')))\n"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.strip()
    assert loaded == "['analysis.research.research_cli']"
