"""The docs' math hook: TeX becomes MathML when the site is built, and what cannot fails the build."""

import importlib.util
from pathlib import Path
from types import SimpleNamespace

import pytest

pytest.importorskip("latex2mathml")
from mkdocs.exceptions import PluginError  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("math_hook", ROOT / "docs" / "_hooks" / "math.py")
math_hook = importlib.util.module_from_spec(spec)
spec.loader.exec_module(math_hook)
PAGE = SimpleNamespace(file=SimpleNamespace(src_path="page.md"))


def convert(html):
    return math_hook.on_page_content(html, PAGE, {}, None)


def test_display_and_inline_formulas_become_mathml():
    html = ('<p>a <span class="arithmatex">\\(\\phi = 0\\)</span></p>'
            '<div class="arithmatex">\\[r = \\begin{cases} 1 &amp; x \\\\ 0 &amp; y \\end{cases}\\]</div>')
    out = convert(html)
    assert out.count("<math") == 2 and 'display="block"' in out and "arithmatex" not in out
    assert "<mtable" in out  # the cases environment is a MathML table, not text


def test_tex_that_does_not_convert_fails_the_build_naming_the_page():
    with pytest.raises(PluginError, match="page.md.*does not convert"):
        convert('<div class="arithmatex">\\[\\frac{1}{\\]</div>')


def test_tex_left_outside_a_formula_fails_the_build():
    """Display math that the Markdown did not take as a formula (a list item whose indentation broke it)."""
    with pytest.raises(PluginError, match="TeX outside a formula"):
        convert("<p>$$x = 1$$</p>")
    assert "$$" in convert("<pre><code>$$ in a code sample is fine</code></pre>")
