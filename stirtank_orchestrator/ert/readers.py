"""Readers for run output: LIGGGHTS ``dump custom`` text frames and OpenFOAM ASCII fields.

Parsing is done with one ``split`` and one array conversion per block, so a 63k-particle frame
reads in well under a second; column order always comes from the ``ITEM: ATOMS`` header.
"""

from __future__ import annotations

import glob as _glob
import os
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class ParticleFrame:
    """One DEM snapshot. Missing columns are None; diameters = 2 × radius."""

    timestep: int
    ids: np.ndarray | None
    positions: np.ndarray
    diameters: np.ndarray | None
    velocities: np.ndarray | None
    omega: np.ndarray | None
    source: str = ""
    #: the liquid's force on each bead (LIGGGHTS' dragforce), where the dump holds it
    forces: np.ndarray | None = None

    @property
    def n(self) -> int:
        return int(self.positions.shape[0])


def _vec(cols: dict[str, int], data: np.ndarray, names: Sequence[str]) -> np.ndarray | None:
    if all(n in cols for n in names):
        return np.ascontiguousarray(data[:, [cols[n] for n in names]])
    return None


def _parse_blocks(text: str, source: str) -> Iterator[ParticleFrame]:
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].strip()
        if not line:
            i += 1
            continue
        if not line.startswith("ITEM: TIMESTEP"):
            raise ValueError(f"{source}:{i + 1}: expected 'ITEM: TIMESTEP', got {line[:60]!r}")
        try:
            timestep = int(lines[i + 1].split()[0])
            if not lines[i + 2].startswith("ITEM: NUMBER OF ATOMS"):
                raise ValueError("missing 'ITEM: NUMBER OF ATOMS'")
            n = int(lines[i + 3].split()[0])
            if not lines[i + 4].startswith("ITEM: BOX BOUNDS"):
                raise ValueError("missing 'ITEM: BOX BOUNDS'")
            header = lines[i + 8]
        except (IndexError, ValueError) as exc:
            raise ValueError(f"{source}:{i + 1}: malformed dump header ({exc})") from exc
        if not header.startswith("ITEM: ATOMS"):
            raise ValueError(f"{source}:{i + 9}: expected 'ITEM: ATOMS ...', got {header[:60]!r}")
        names = header.split()[2:]
        cols = {nm: k for k, nm in enumerate(names)}
        for need in ("x", "y", "z"):
            if need not in cols:
                raise ValueError(f"{source}: dump columns {names} lack {need!r}")
        body = lines[i + 9 : i + 9 + n]
        if len(body) != n:
            raise ValueError(f"{source}: header says {n} atoms, file has {len(body)} lines")
        if n:
            try:
                flat = np.array(" ".join(body).split(), dtype=float)
            except ValueError as exc:
                raise ValueError(f"{source}: non-numeric atom data ({exc})") from exc
            if flat.size != n * len(names):
                raise ValueError(
                    f"{source}: {flat.size} numbers for {n} atoms × {len(names)} columns"
                )
            data = flat.reshape(n, len(names))
        else:
            data = np.zeros((0, len(names)))
        if "radius" in cols:
            diam = 2.0 * data[:, cols["radius"]]
        elif "diameter" in cols:
            diam = data[:, cols["diameter"]].copy()
        else:
            diam = None
        yield ParticleFrame(
            timestep=timestep,
            ids=data[:, cols["id"]].astype(np.int64) if "id" in cols else None,
            positions=_vec(cols, data, ("x", "y", "z")),  # type: ignore[arg-type]
            diameters=diam,
            velocities=_vec(cols, data, ("vx", "vy", "vz")),
            omega=_vec(cols, data, ("omegax", "omegay", "omegaz")),
            source=source,
            forces=_vec(cols, data, ("f_dragforce[1]", "f_dragforce[2]", "f_dragforce[3]")),
        )
        i += 9 + n


def _dump_text(path: Path) -> str:
    """A dump's text; one that is not text (binary, damaged) is named with the fix."""
    from stirtank_orchestrator.exit_status import BadInput

    try:
        return path.read_text()
    except UnicodeDecodeError as exc:
        raise BadInput(f"{path}: not a LIGGGHTS text dump (byte {exc.start} is not UTF-8 "
                       "text: binary or damaged); hint: remove it, or give --dumps a glob "
                       "that leaves it out") from None


def read_liggghts_dump(path: str | os.PathLike[str]) -> list[ParticleFrame]:
    """All frames in one dump file (usually one)."""
    p = Path(path)
    return list(_parse_blocks(_dump_text(p), str(p)))


_DIGITS = re.compile(r"(\d+)(?!.*\d)")


def dump_timestep(path: str | os.PathLike[str]) -> int:
    """Timestep of a dump file: from its first ``ITEM: TIMESTEP`` block (cheap read)."""
    with open(path, errors="replace") as fh:  # the full read names a binary file
        first = fh.readline()
        if not first.startswith("ITEM: TIMESTEP"):
            m = _DIGITS.search(Path(path).name)
            if m:
                return int(m.group(1))
            raise ValueError(f"{path}: not a LIGGGHTS dump (no 'ITEM: TIMESTEP')")
        return int(fh.readline().split()[0])


def find_dumps(pattern: str) -> list[str]:
    """Dump files matching a glob, sorted by timestep (then name)."""
    files = _glob.glob(pattern)
    return sorted(files, key=lambda f: (dump_timestep(f), f))


def read_liggghts_dumps(pattern: str) -> list[ParticleFrame]:
    """Every frame of every file matching ``pattern``, sorted by timestep."""
    frames = [fr for f in find_dumps(pattern) for fr in read_liggghts_dump(f)]
    return sorted(frames, key=lambda fr: fr.timestep)


# ---------------------------------------------------------------------------------------
# OpenFOAM ASCII fields

_INTERNAL = re.compile(r"internalField\s+(uniform|nonuniform)\s*")


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def _parse_list(text: str, pos: int, source: str) -> np.ndarray:
    """Parse ``List<scalar|vector> N ( ... )`` (or ``N{v}``) starting at text[pos:]."""
    m = re.compile(r"List<(scalar|vector)>\s*(\d+)\s*").match(text, pos)
    if not m:
        raise ValueError(f"{source}: expected 'List<scalar|vector> N (...)' after nonuniform")
    kind, n = m.group(1), int(m.group(2))
    rest = m.end()
    if text[rest] == "{":  # compact form N{value}
        end = text.index("}", rest)
        val = np.array(text[rest + 1 : end].replace("(", " ").replace(")", " ").split(), float)
        return np.tile(val, (n, 1)) if kind == "vector" else np.full(n, float(val[0]))
    if text[rest] != "(":
        raise ValueError(f"{source}: expected '(' after List size {n}")
    end = text.index(";", rest)
    body = text[rest + 1 : end].rstrip().rstrip(")")
    vals = np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)
    width = 3 if kind == "vector" else 1
    if vals.size != n * width:
        raise ValueError(f"{source}: List<{kind}> says {n} entries, found {vals.size // width}")
    return vals.reshape(n, 3) if kind == "vector" else vals


def read_foam_field(path: str | os.PathLike[str], n_cells: int | None = None) -> np.ndarray:
    """internalField of an ASCII volScalarField / volVectorField (or the ``C``/``V`` files
    of ``postProcess -func writeCellCentres``/``writeCellVolumes``). A ``uniform`` field needs
    ``n_cells`` to be expanded."""
    p = Path(path)
    text = _strip_comments(p.read_text())
    if "format" in text and re.search(r"format\s+binary", text):
        raise ValueError(f"{p}: binary OpenFOAM fields are not supported; write with ascii")
    m = _INTERNAL.search(text)
    if not m:
        raise ValueError(f"{p}: no internalField")
    if m.group(1) == "nonuniform":
        return _parse_list(text, m.end(), str(p))
    end = text.index(";", m.end())
    raw = text[m.end() : end].strip()
    vals = np.array(raw.replace("(", " ").replace(")", " ").split(), dtype=float)
    if n_cells is None:
        raise ValueError(f"{p}: uniform internalField; pass n_cells to expand it")
    return np.tile(vals, (n_cells, 1)) if vals.size == 3 else np.full(n_cells, float(vals[0]))


def foam_time_dirs(case_dir: str | os.PathLike[str], field: str = "voidfraction") -> list[Path]:
    """Time directories of a case that hold ``field``, in time order (0 excluded)."""
    out = []
    for d in Path(case_dir).iterdir():
        try:
            t = float(d.name)
        except ValueError:
            continue
        if d.is_dir() and t > 0 and (d / field).is_file():
            out.append((t, d))
    return [d for _, d in sorted(out)]


def latest_foam_time(case_dir: str | os.PathLike[str], field: str = "voidfraction") -> Path | None:
    """The latest time directory (after 0) that holds ``field``, or None."""
    times = foam_time_dirs(case_dir, field)
    return times[-1] if times else None


def latest_foam_time_name(case_dir: str | os.PathLike[str], field: str,
                          missing: Exception) -> str:
    """The name of the latest time directory holding ``field``; ``missing`` raised if none
    (each caller says what was expected there)."""
    last = latest_foam_time(case_dir, field)
    if last is None:
        raise missing
    return last.name


def read_void_fraction_series(
    case_dir: str | os.PathLike[str], field: str = "voidfraction"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[np.ndarray]]:
    """(times, cell centres (N, 3), cell volumes (N,), [voidfraction (N,) per time]).

    Cell centres/volumes are taken from ``C``/``V`` in the first time folder that has them
    (``0`` or ``constant`` included)."""
    case = Path(case_dir)
    dirs = foam_time_dirs(case, field)
    if not dirs:
        raise ValueError(f"{case}: no time folders with a {field!r} field")
    cand = [case / "0", case / "constant", *dirs]
    geo = next((d for d in cand if (d / "C").is_file() and (d / "V").is_file()), None)
    if geo is None:
        raise ValueError(
            f"{case}: no C and V files; run 'postProcess -func writeCellCentres' and "
            "'postProcess -func writeCellVolumes'"
        )
    c = read_foam_field(geo / "C")
    v = read_foam_field(geo / "V", n_cells=len(c))
    fields = [read_foam_field(d / field, n_cells=len(c)) for d in dirs]
    return np.array([float(d.name) for d in dirs]), c, v, fields
