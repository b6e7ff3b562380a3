"""Generated blocks: the tables of the README and ``docs/`` pages, rendered from stored results.

A page holds a published table between two HTML comments, which Markdown and mkdocs do not
show::

    <!-- generated from results/paper/summary.md -->
    | task | algorithm | ... |
    <!-- end generated -->

The source is a path relative to the repository root (the folder that holds the page's
``docs/``, or the README's folder):

* a Markdown file (``.md``) is copied as it is;
* a JSON file (``.json``) written by a benchmark in ``benchmarks/`` is rendered from its
  ``"table"`` entry, ``{"columns": [...], "rows": [[...], ...]}``, as a Markdown table,
  followed by the ``"command"`` that produced it and its ``"date"``;
* ``FILE.json#NAME`` renders the table ``"tables"[NAME]`` of a file that holds several.

:func:`refresh_page` rewrites a page's blocks from their sources (``ttr experiment plot``
does it for the pages an experiment names, ``python -m ttr_experiments.pages`` for every
page), and :func:`stale_blocks` lists those that differ, which the tests check for every page.
"""

from __future__ import annotations

import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from ttr_core.files import atomic_write_text

BEGIN = re.compile(r"^<!-- generated from (?P<source>\S+) -->\n", re.M)
END = "<!-- end generated -->"
FENCE = re.compile(r"^(`{3,}|~{3,})[^\n]*\n.*?^\1[ \t]*$", re.M | re.S)


@dataclass(frozen=True)
class Block:
    """One generated block of a page.

    Attributes:
        source: the source's path as the page writes it (relative to the repository root).
        start: the offset of the block's first content character in the page's text.
        end: the offset of its end marker.
        body: the block's current content.
    """

    source: str
    start: int
    end: int
    body: str


def blocks(text: str, page: str | Path = "<page>") -> list[Block]:
    """The generated blocks of a page's text, in order (markers inside fenced code are examples, not blocks).

    Raises:
        ValueError: a begin marker without its end marker, naming the page and the source.
    """
    fences = [(m.start(), m.end()) for m in FENCE.finditer(text)]
    found = []
    for match in BEGIN.finditer(text):
        if any(start <= match.start() < stop for start, stop in fences):
            continue  # an example of the syntax in a code block, not a block
        end = text.find(END, match.end())
        if end < 0:
            raise ValueError(f"{page}: the block 'generated from {match['source']}' has no {END!r} line")
        found.append(Block(match["source"], match.end(), end, text[match.end():end]))
    return found


def markdown_table(columns: list[str], rows: list[list]) -> str:
    """A Markdown table of ``rows`` under ``columns``; cells are written with ``str``."""
    lines = ["| " + " | ".join(map(str, columns)) + " |", "|" + " --- |" * len(columns)]
    lines += ["| " + " | ".join(map(str, row)) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def render(source: str, root: Path) -> str:
    """The content a block with this ``source`` must hold.

    Raises:
        ValueError: the source file does not exist, is of another kind, or lacks the table.
    """
    name, _, table_name = source.partition("#")
    path = Path(root) / name
    if not path.is_file():
        raise ValueError(f"generated block source {source!r}: no file {str(path)!r}; run the command that writes it")
    if path.suffix == ".md" and not table_name:
        return path.read_text()
    if path.suffix != ".json":
        raise ValueError(f"generated block source {source!r}: use a .md file, or a .json file written by a benchmark")
    data = json.loads(path.read_text())
    table = data.get("tables", {}).get(table_name) if table_name else data.get("table")
    if not isinstance(table, dict) or "columns" not in table or "rows" not in table:
        wanted = f"tables.{table_name}" if table_name else "table"
        raise ValueError(f"generated block source {source!r}: {str(path)!r} has no {wanted!r} entry with "
                         "'columns' and 'rows'")
    text = markdown_table(table["columns"], table["rows"])
    note = [f"`{data['command']}`" if data.get("command") else "", data.get("date", "")]
    note_text = ", ".join(part for part in note if part)
    return text + (f"\n<small>From `{name}` ({note_text}).</small>\n" if note_text else "")


def stale_blocks(page: Path, root: Path) -> list[str]:
    """The sources of the page's blocks whose content differs from what they render to."""
    text = Path(page).read_text()
    return [b.source for b in blocks(text, page) if b.body != render(b.source, root)]


def refresh_page(page: Path, root: Path) -> bool:
    """Rewrite the page's generated blocks from their sources (atomically).

    Returns:
        True when the page changed.
    """
    page = Path(page)
    text = page.read_text()
    new, position = [], 0
    for block in blocks(text, page):
        new += [text[position:block.start], render(block.source, root)]
        position = block.end
    new.append(text[position:])
    updated = "".join(new)
    if updated == text:
        return False
    atomic_write_text(page, updated)
    return True


def pages(root: Path) -> list[Path]:
    """The README and every Markdown page under ``docs/`` of the repository at ``root``."""
    root = Path(root)
    return [p for p in [root / "README.md", *sorted((root / "docs").rglob("*.md"))] if p.is_file()]


def main(argv: list[str] | None = None) -> int:
    """``python -m ttr_experiments.pages [--check] [ROOT]``: refresh (or check) every page's blocks."""
    args = list(sys.argv[1:] if argv is None else argv)
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    root = Path(args[0] if args else ".")
    stale = 0
    for page in pages(root):
        try:
            if check:
                for source in stale_blocks(page, root):
                    print(f"{page}: the block from {source} is stale", file=sys.stderr)
                    stale += 1
            elif refresh_page(page, root):
                print(f"updated {page}")
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
