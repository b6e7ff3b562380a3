"""The README's `ttr solve` transcript is what the command prints (times and paths aside)."""

import re
from pathlib import Path

from ttr_core.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _normalize(text):
    return [re.sub(r"in \d+\.\d+ s: \S+", "in <time> s: <path>", line) for line in text.strip().splitlines()]


def test_readme_transcript_is_the_real_output(tmp_path, capsys, monkeypatch):
    """Two `ttr solve examples/dubins.yaml` runs print the README's lines: the solve, then the cache hit."""
    monkeypatch.chdir(ROOT)
    readme = (ROOT / "README.md").read_text()
    block = readme.split("```console\n", 1)[1].split("```", 1)[0]
    runs = [part for part in block.split("$ ttr solve examples/dubins.yaml\n") if part.strip()]
    assert len(runs) == 2
    for expected in runs:
        assert main(["solve", "examples/dubins.yaml", "--cache-dir", str(tmp_path)]) == 0
        assert _normalize(capsys.readouterr().out) == _normalize(expected)


def test_changelog_uses_the_four_sections_in_order():
    """Every release in CHANGELOG.md has Breaking changes, New features, Bug fixes, Deprecations, in that order."""
    text = (ROOT / "CHANGELOG.md").read_text()
    releases = re.split(r"^## ", text, flags=re.M)[1:]
    assert releases
    for release in releases:
        sections = re.findall(r"^### (.+)$", release, flags=re.M)
        assert sections == ["Breaking changes", "New features", "Bug fixes", "Deprecations"], release.splitlines()[0]
