"""mkdocs hook: every formula becomes MathML when the site is built, so it renders with no network.

``pymdownx.arithmatex`` (generic mode) wraps each formula of a page in
``<span class="arithmatex">\\( ... \\)</span>`` (inline) or
``<div class="arithmatex">\\[ ... \\]</div>`` (display). This hook converts the TeX inside
with latex2mathml (pure Python) into ``<math>`` elements, which browsers render natively
(MathML Core), so the site needs no MathJax, no CDN and no JavaScript for its math. A
formula latex2mathml cannot convert fails the build with its page and its text; so does
TeX left outside a formula element (``$$`` that arithmatex did not take, for example in a
list item whose indentation broke the block).
"""

from __future__ import annotations

import html
import re

from latex2mathml.converter import convert
from mkdocs.exceptions import PluginError

FORMULA = re.compile(r'<(?P<tag>span|div) class="arithmatex">(?P<body>.*?)</(?P=tag)>', re.S)
DELIMITERS = {"span": (r"\(", r"\)"), "div": (r"\[", r"\]")}
LEFTOVER = re.compile(r"\$\$|\\\[|\\begin\{")


def _mathml(match: re.Match, page: str) -> str:
    tag, body = match["tag"], html.unescape(match["body"]).strip()
    opening, closing = DELIMITERS[tag]
    if not (body.startswith(opening) and body.endswith(closing)):
        raise PluginError(f"{page}: a formula without its {opening} ... {closing} delimiters: {body[:80]!r}")
    tex = body[len(opening):-len(closing)].strip()
    try:
        return convert(tex, display="block" if tag == "div" else "inline")
    except Exception as exc:  # latex2mathml raises its own exception types for unsupported TeX
        raise PluginError(f"{page}: the formula {tex[:80]!r} does not convert to MathML ({exc})") from exc


def on_page_content(html_text, page, config, files):  # noqa: ANN001, ANN201
    converted = FORMULA.sub(lambda m: _mathml(m, page.file.src_path), html_text)
    outside_code = re.sub(r"<(pre|code)[^>]*>.*?</\1>", "", converted, flags=re.S)
    outside_math = re.sub(r"<math.*?</math>", "", outside_code, flags=re.S)
    leftover = LEFTOVER.search(outside_math)
    if leftover:
        start = max(0, leftover.start() - 60)
        raise PluginError(f"{page.file.src_path}: TeX outside a formula, not rendered: "
                          f"{outside_math[start:leftover.end() + 60]!r}")
    return converted
