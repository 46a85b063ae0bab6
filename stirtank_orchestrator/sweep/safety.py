"""Names and paths that may reach a file system, a batch script or an argv list.

Why so strict: member names become folder names and lines of the list file a Slurm
array element reads. Only ``[A-Za-z0-9._-]`` (not starting with a dot or a dash) is
accepted, and every part of an output path must be such a name; a space, ``;``, ``$()``,
a quote or ``..`` is refused before anything is written, with a hint.
"""

from __future__ import annotations

import re
from pathlib import Path

from stirtank_orchestrator.exit_status import BadInput

SAFE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9._-]*$")
MAX_NAME = 100


class UnsafeError(BadInput):
    """A name or path that is refused."""


def check_name(name: object, what: str) -> str:
    """``name`` if it is a safe folder name, else :class:`UnsafeError` naming ``what``."""
    if not isinstance(name, str) or not SAFE_NAME.match(name) or len(name) > MAX_NAME:
        raise UnsafeError(
            f"{what} = {name!r}: not a safe name; allowed: letters, digits, '.', '_', '-' "
            f"(not first: '.' or '-'), at most {MAX_NAME} characters; hint: e.g. "
            f"'rpm-550' or '1A'")
    return name


def check_path(path: Path, what: str) -> Path:
    """``path`` (absolute) if each of its parts is a safe name; ``..`` is refused."""
    if ".." in Path(path).parts:
        raise UnsafeError(f"{what} = {str(path)!r}: '..' is not allowed; hint: give the "
                          "folder itself")
    full = Path(path).absolute()
    for i, part in enumerate(full.parts):
        if i == 0 and part == full.anchor:
            continue
        if not SAFE_NAME.match(part):
            raise UnsafeError(
                f"{what} = {str(path)!r}: the part {part!r} is not a safe folder name; "
                "allowed: letters, digits, '.', '_', '-' in each part; hint: "
                "choose a folder without spaces or shell characters")
    return full
