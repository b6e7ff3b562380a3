"""mkdocs hook: a link from a docs page to a repository file outside docs/ becomes a link to the repository.

Pages link to the examples, tests and benchmarks they describe (``../examples/rsl_rl_car.py``).
Those files are not part of the site, so each such link is pointed at ``repo_url`` (the
file's path under ``blob/main``) when the file exists; a link to a file that does not
exist anywhere is left alone, so the strict build still fails on it.
"""

from __future__ import annotations

import re
from pathlib import Path

LINK = re.compile(r"\]\((?!https?://|#|mailto:)([^)\s#]+)(#[^)\s]*)?\)")


def on_page_markdown(markdown, page, config, files):  # noqa: ANN001, ANN201
    docs_dir = Path(config["docs_dir"]).resolve()
    root = docs_dir.parent
    page_dir = (docs_dir / page.file.src_path).parent
    repo = config.get("repo_url", "").rstrip("/")

    def rewrite(match: re.Match) -> str:
        target, anchor = match.group(1), match.group(2) or ""
        path = (page_dir / target).resolve()
        inside_docs = docs_dir in path.parents or path == docs_dir
        if inside_docs or not path.exists() or root not in path.parents:
            return match.group(0)
        return f"]({repo}/blob/main/{path.relative_to(root).as_posix()}{anchor})"

    return LINK.sub(rewrite, markdown)
