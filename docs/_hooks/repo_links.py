"""mkdocs hook: a link from a docs page to a repository file outside docs/ points at a copy in the site.

Pages link to the examples, tests, benchmarks and results they describe
(``../examples/rsl_rl_car.py``). Those files are not docs pages, and the project has no
public repository to link to, so the site carries them: each linked file is copied to
``<site>/repo/<path>`` after the build, and the link points there, relative to the page, so
it resolves offline from ``out/site/index.html`` as from a server. A link to a file that
does not exist anywhere is left alone, so the strict build still fails on it.
"""

from __future__ import annotations

import posixpath
import re
import shutil
from pathlib import Path

LINK = re.compile(r"\]\((?!https?://|#|mailto:)([^)\s#]+)(#[^)\s]*)?\)")
HREF = re.compile(r'href="repo-file:([^"#]+)(#[^"]*)?"')
_LINKED: set[str] = set()


def on_page_markdown(markdown, page, config, files):  # noqa: ANN001, ANN201
    docs_dir = Path(config["docs_dir"]).resolve()
    root = docs_dir.parent
    page_dir = (docs_dir / page.file.src_path).parent

    def rewrite(match: re.Match) -> str:
        target, anchor = match.group(1), match.group(2) or ""
        path = (page_dir / target).resolve()
        inside_docs = docs_dir in path.parents or path == docs_dir
        if inside_docs or not path.is_file() or root not in path.parents:
            return match.group(0)
        relative = path.relative_to(root).as_posix()
        _LINKED.add(relative)
        return f"](repo-file:{relative}{anchor})"  # a scheme: mkdocs leaves it to on_page_content

    return LINK.sub(rewrite, markdown)


def on_page_content(html, page, config, files):  # noqa: ANN001, ANN201
    page_dir = posixpath.dirname(page.url.rstrip("/")) if not page.url.endswith("/") else page.url.rstrip("/")
    depth_base = page_dir or "."

    def href(match: re.Match) -> str:
        target = posixpath.relpath(f"repo/{match.group(1)}", depth_base)
        return f'href="{target}{match.group(2) or ""}"'

    return HREF.sub(href, html)


def on_post_build(config):  # noqa: ANN001, ANN201
    root = Path(config["docs_dir"]).resolve().parent
    site = Path(config["site_dir"])
    for relative in sorted(_LINKED):
        target = site / "repo" / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(root / relative, target)
