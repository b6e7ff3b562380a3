"""docs/config.md names every field of the config schema (TTR problem and env wrapping)."""

from pathlib import Path
from typing import get_args

from pydantic import BaseModel

from ttr_adapters.config import EnvTTRConfig

DOC = Path(__file__).resolve().parents[1] / "docs" / "config.md"


def models_in(annotation) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (unions, lists, dicts, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in get_args(annotation) for m in models_in(arg)]


def field_names(model: type[BaseModel], seen: set) -> set[str]:
    names = set()
    for name, info in model.model_fields.items():
        names.add(info.alias or name)
        for sub in models_in(info.annotation):
            if sub not in seen:
                seen.add(sub)
                names |= field_names(sub, seen)
    return names


def test_every_config_field_is_documented():
    """Each field name of EnvTTRConfig and of every section and set type appears in backticks in docs/config.md."""
    text = DOC.read_text()
    names = field_names(EnvTTRConfig, set())
    assert {"goal_conditioned", "components", "define", "rotation", "resolution", "map", "inflate"} <= names
    missing = sorted(n for n in names if f"`{n}" not in text and f".{n}`" not in text and f"{n}:" not in text)
    assert not missing, f"docs/config.md does not mention the config fields {missing}"
