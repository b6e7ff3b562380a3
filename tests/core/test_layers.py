"""The core names no module of the layers above it, in any form: no import (import-linter checks those) and
no module path in a string (an import_module argument, a plugin list), docstrings and comments aside."""

import ast
import re
from pathlib import Path

CORE = Path(__file__).resolve().parents[2] / "ttr_core"
UPPER = re.compile(r"\bttr_(plugins|adapters|experiments|tasks)(\.|$)")


def test_no_core_module_names_an_upper_layer_in_a_string():
    offenders = []
    for path in sorted(CORE.rglob("*.py")):
        tree = ast.parse(path.read_text())
        # docstrings (of modules, classes, functions and attributes) are bare string statements: prose
        skip = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant)}
        for node in ast.walk(tree):
            if (isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip
                    and UPPER.search(node.value)):
                offenders.append(f"{path.relative_to(CORE.parent)}:{node.lineno}: {node.value[:60]!r}")
    assert not offenders, "the core names upper layers:\n" + "\n".join(offenders)
