"""The model families the solver can select, from one file (``data/models.toml``).

Why one file: the case model's allowed names and hints, the pre-flight's Python copies
and docs/models.md once each kept their own list of drag laws, so a new law touched six
files in two languages. Now the names live here, and a test holds them to the C++
sources' run-time selection tables.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from typing import Any

FAMILIES = ("drag", "void_fraction", "turbulent_drag")


@lru_cache(maxsize=1)
def registry() -> dict[str, dict[str, dict[str, Any]]]:
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib  # type: ignore[no-redef]
    text = resources.files("stirtank_orchestrator").joinpath("data/models.toml").read_text()
    return tomllib.loads(text)


def names(family: str) -> tuple[str, ...]:
    """The family's model names, the default first."""
    models = registry()[family]
    return tuple(sorted(models, key=lambda n: (not models[n].get("default", False), n)))


def default(family: str) -> str:
    return names(family)[0]


def hint(family: str) -> str:
    """The case file's hint line: every name, the default marked."""
    return " | ".join(f"{n} (default)" if registry()[family][n].get("default") else n
                      for n in names(family))
