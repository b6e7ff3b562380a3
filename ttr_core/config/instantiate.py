"""Build a plugin from its config parameters: ``cls(**params)`` with every parameter validated and named.

Example:
    >>> @dataclasses.dataclass(frozen=True)
    ... class Car:
    ...     speed: float = 1.0
    >>> instantiate(Car, {"speed": "2*pi"}, "model.params", "model 'car'").speed == 2 * math.pi
    True
    >>> instantiate(Car, {"sped": 1.0}, "model.params", "model 'car'")
    Traceback (most recent call last):
    ...
    ttr_core.errors.ConfigError: model.params.sped: model 'car' has no parameter 'sped' (did you mean 'speed'?); its parameters are ['speed']
"""

from __future__ import annotations

import dataclasses
import difflib
import inspect
import math
import re
from typing import Any

from pydantic import TypeAdapter, ValidationError

from ttr_core.config.numbers import flat as _flat
from ttr_core.config.numbers import numbers_in as _numbers
from ttr_core.config.yaml_reader import short_repr as _short
from ttr_core.errors import ConfigError


def instantiate(cls: Any, params: dict[str, Any], field_path: str, what: str) -> Any:
    """``cls(**params)`` with the parameters validated: a dataclass's fields by type (numeric
    strings such as ``"1e-3"`` become numbers), an unknown name named with the valid ones.

    Args:
        cls: a dataclass (validated field by field) or any callable.
        params: the keyword parameters from the config.
        field_path: where they sit in the config, e.g. ``"transform.params"``.
        what: what is built, for the message, e.g. ``"transform 'ttr'"``.

    Raises:
        ConfigError: naming ``field_path.<name>``, the value and the valid parameters.
    """
    if dataclasses.is_dataclass(cls):
        names = sorted(f.name for f in dataclasses.fields(cls) if f.init)
        unknown = sorted(set(params) - set(names))
        if unknown:
            close = difflib.get_close_matches(unknown[0], names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(f"{field_path}.{unknown[0]}: {what} has no parameter {unknown[0]!r}{hint}; "
                              f"its parameters are {names}", field=f"{field_path}.{unknown[0]}",
                              value=params[unknown[0]])
        try:
            params = {name: _numbers(value) for name, value in params.items()}
        except ValueError as exc:
            raise ConfigError(f"{field_path}: {exc} for {what}", field=field_path, value=params) from None
        try:
            built = TypeAdapter(cls).validate_python(params)
        except ValidationError as exc:
            err = exc.errors()[0]
            loc = ".".join(str(p) for p in err["loc"])
            value = err.get("input")
            if not loc:  # a check across fields (__post_init__): name the parameter its message names
                named = [n for n in params if re.search(rf"\b{re.escape(n)}\b", err["msg"])]
                loc = named[0] if named else next(iter(params), "")
                value = params.get(loc, value)
            raise ConfigError(f"{field_path}.{loc}: {err['msg']} (got {_short(value)}) for {what}",
                              field=f"{field_path}.{loc}", value=value) from None
        for name in params:
            value = getattr(built, name, None)
            if any(isinstance(v, float) and not math.isfinite(v) for v in _flat(value)):
                raise ConfigError(f"{field_path}.{name}: {value!r} is not finite; write a finite number for {what}",
                                  field=f"{field_path}.{name}", value=value)
        return built
    try:
        params = {name: _numbers(value) if name in _numeric_parameters(cls) else value for name, value in params.items()}
    except ValueError as exc:
        raise ConfigError(f"{field_path}: {exc} for {what}", field=field_path, value=params) from None
    try:
        return cls(**params)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError) and (exc.field or "").startswith(f"{field_path}."):
            raise  # it names its field already (an expression of the model's params)
        raise ConfigError(f"{field_path}: {exc} ({what})", field=field_path, value=params) from exc


def _numeric_parameters(fn: Any) -> set[str]:
    """The parameters of a callable whose annotation names ``float`` or ``int`` (read as numbers)."""
    try:
        parameters = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):
        return set()
    return {p.name for p in parameters if re.search(r"\b(float|int)\b", str(p.annotation))}
