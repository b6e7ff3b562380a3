"""The cross-set barrier figure (ttr_experiments.barrier_figure): its parsing, and the stored table and PNG."""

from pathlib import Path

import pytest

from ttr_experiments.barrier_figure import OUTPUT, POINTS_KEY, points_markdown, ppo_points

ROOT = Path(__file__).resolve().parents[2]

BARRIERS = """#### PPO: mean success AUC (runs) of each reward, by the layout's distance barrier

| task | stratum | barrier (m) | recipe | distance_progress | sparse |
| --- | --- | --- | --- | --- | --- |
| a | open | 0.00 | 0.50 (3) | 0.75 (3) | 0.00 (3) |
| b | blocked | 1.25 | 0.40 (2) | - | 0.00 (3) |
| c | blocked | 2.50 | 0.60 (3) | 0.10 (3) | - |

#### SAC: mean success AUC (runs) of each reward, by the layout's distance barrier

| task | stratum | barrier (m) | recipe | distance_progress |
| --- | --- | --- | --- | --- |
| a | open | 0.00 | 0.99 (1) | 0.99 (1) |
"""


def test_ppo_points_read_the_ppo_table_by_column_name_and_skip_missing_cells():
    assert ppo_points(BARRIERS) == [("a", 0.0, 0.5, 0.75), ("c", 2.5, 0.6, 0.1)]
    assert ppo_points(BARRIERS, other="sparse") == [("a", 0.0, 0.5, 0.0), ("b", 1.25, 0.4, 0.0)]
    assert ppo_points("#### SAC: nothing") == []


def test_the_stored_table_and_figure_are_what_the_barrier_tables_give():
    """results/barrier_gain.md is points_markdown() of the stored barriers.md files, and the PNG was drawn from it."""
    PIL = pytest.importorskip("PIL.Image")
    from ttr_core.hashing import stable_hash

    table = (ROOT / f"{OUTPUT}.md").read_text()
    assert table == points_markdown(ROOT)
    with PIL.open(ROOT / f"{OUTPUT}.png") as image:
        assert image.text[POINTS_KEY] == stable_hash(table, length=64)
    # the page shows a copy: the same bytes
    assert (ROOT / "docs" / "images" / "barrier_gain.png").read_bytes() == (ROOT / f"{OUTPUT}.png").read_bytes()
