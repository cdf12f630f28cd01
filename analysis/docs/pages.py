"""The pages that hold generated blocks, and rebuilding them in memory."""

from pathlib import Path

from . import (  # noqa: F401  (register)
    engine_blocks,
    estimate_blocks,
    harm_blocks,
    mobility_blocks,
    robot_blocks,
    study_blocks,
    target_blocks,
    testing_blocks,
)
from .blocks import Sources, render
from .markers import rewrite


def page_paths(root: Path) -> list[Path]:
    """``README.md`` and every Markdown page of ``docs/``."""
    return [root / "README.md", *sorted((root / "docs").glob("*.md"))]


def build_pages(sources: Sources, paths: list[Path]) -> dict[Path, tuple[str, str]]:
    """Per page: (its text now, its text with every block rendered afresh)."""
    pages = {}
    for path in paths:
        text = path.read_text(encoding="utf-8")
        pages[path] = (
            text,
            rewrite(text, lambda name: render(sources, name), str(path.relative_to(sources.root))),
        )
    return pages
