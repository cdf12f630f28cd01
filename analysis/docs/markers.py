"""Finding and rewriting the generated blocks of a Markdown page."""

import re
from collections.abc import Callable

from wbr_dyn.exceptions import ParameterError

BEGIN = "<!-- generated: {name} -->"
END = "<!-- end generated -->"
_BLOCK = re.compile(
    r"<!-- generated: (?P<name>[\w.:/@-]+) -->\n(?P<body>.*?)<!-- end generated -->", re.S
)


def block_names(text: str) -> list[str]:
    """The names of the page's generated blocks, in order."""
    return [match["name"] for match in _BLOCK.finditer(text)]


def rewrite(text: str, render: Callable[[str], str], source: str = "page") -> str:
    """``text`` with every generated block's body replaced by ``render(name)``."""
    unclosed = text.count("<!-- generated:") - len(block_names(text))
    if unclosed:
        raise ParameterError(f"{source}: {unclosed} generated block(s) without {END!r}")

    def replace(match: re.Match) -> str:
        body = render(match["name"]).strip("\n")
        return f"{BEGIN.format(name=match['name'])}\n{body}\n{END}"

    return _BLOCK.sub(replace, text)
