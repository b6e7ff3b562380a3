"""Per-agent configs (ttr_core.config.agents) and `ttr check` / `ttr solve` on them."""

import pytest
import yaml

from ttr_core.cli.main import main
from ttr_core.config.agents import agent_configs, is_per_agent, merge
from ttr_core.errors import ConfigError

MULTI = "examples/multi_car_ttr.yaml"


def test_common_is_deep_merged_into_each_agent_and_neither_is_changed():
    common = {"grid": {"shape": [5, 5], "lower": [0, 0]}, "goal": {"type": "box"}, "dims": [0, 1]}
    data = {"common": common, "agents": {"a": {"grid": {"shape": [7, 7]}, "dims": [2]}, "b": None}}
    found = agent_configs(data)
    assert found["a"] == {"grid": {"shape": [7, 7], "lower": [0, 0]}, "goal": {"type": "box"}, "dims": [2]}
    assert found["b"] == common and found["b"] is not common
    assert common["grid"]["shape"] == [5, 5]  # not changed by the merge
    assert is_per_agent(data) and not is_per_agent(common)
    assert merge({"x": [1, 2]}, {"x": [3]}) == {"x": [3]}  # lists are replaced, not merged


@pytest.mark.parametrize("data, field", [({"agents": [1, 2]}, "agents"), ({"agents": {"a": 3}}, "agents"),
                                         ({"common": [1], "agents": {"a": {}}}, "common")])
def test_malformed_per_agent_sections_are_one_named_error(data, field):
    with pytest.raises(ConfigError) as info:
        agent_configs(data)
    assert info.value.field == field


def test_check_and_solve_report_every_agents_ttr(tmp_path, capsys):
    """The PettingZoo format: check validates each agent's merged section, solve solves (or loads) each TTR."""
    assert main(["check", MULTI, "--cache-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "2 agents (car_0, car_1)" in out and "agents.car_0: valid" in out and "agents.car_1: valid" in out
    assert out.count("cached: no") == 2
    assert main(["solve", MULTI, "--cache-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count("solved in") == 2 and "agents.car_1:" in out
    main(["check", MULTI, "--cache-dir", str(tmp_path)])
    assert capsys.readouterr().out.count("cached: yes") == 2  # two distinct TTRs (two goals), both cached


def test_a_wrong_agent_section_is_named_with_the_agent(tmp_path, capsys):
    config = yaml.safe_load(open(MULTI))
    config["agents"]["car_1"]["goal"]["radius"] = -1
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["check", str(path), "--cache-dir", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "agents.car_1" in err and "radius" in err and err.count("\n") <= 3
    assert main(["solve", MULTI, "-o", str(tmp_path / "one.npz"), "--cache-dir", str(tmp_path)]) == 2
    assert "one per agent" in capsys.readouterr().err
