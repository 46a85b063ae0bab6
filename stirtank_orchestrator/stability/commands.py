"""``stirtank stability``: run the matrix, print one line per case, write JSON and the table.

Exit status: 0 every case stable or refused, 3 a defect (a case ran and failed a check,
diverged or crashed), 2 bad input.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import BadInput, Failed, StatusCommand
from stirtank_orchestrator.stability.matrix import CASES, by_name


@click.command("stability", cls=StatusCommand)
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Write every case's verdict, criterion, figures and wall time here.")
@click.option("--only", multiple=True, metavar="NAME",
              help="Run only these cases (repeatable); valid: " + ", ".join(c.name for c in CASES))
@click.option("--np", "n_procs", type=click.IntRange(1, 64), default=2, show_default=True)
@click.option("--keep", type=click.Path(file_okay=False, path_type=Path),
              help="Keep the case folders here (default: a temporary folder, removed).")
@click.option("--page", "--readme", "page", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the table into this page between the stability-table markers "
                   "(the project's is docs/stability.md; --readme is the old name).")
def stability_command(json_path: Path | None, only: tuple[str, ...], n_procs: int,
                      keep: Path | None, page: Path | None) -> None:
    """Stiff and extreme cases: each is stable or refused at pre-flight, never garbage.

    Exit status: 0 every case stable or refused, 2 bad input, 3 a defect.

    Example: stirtank stability --only base --only youngs-1GPa-raw --json s.json
    """
    from stirtank_orchestrator.stability.matrix_run import run_matrix
    from stirtank_orchestrator.stability.table import markdown, replace_in_page, write_json

    cases = by_name(list(only))
    if json_path is not None and not json_path.parent.is_dir():
        raise BadInput(f"--json {json_path}: folder {json_path.parent} does not exist")
    with tempfile.TemporaryDirectory(prefix="stirtank-stability-") as tmp:
        work = keep if keep is not None else Path(tmp)
        records = run_matrix(cases, work, n_procs=n_procs, echo=click.echo)
    if json_path is not None:
        write_json(json_path, records, n_procs)
    if page is not None and not replace_in_page(page, markdown(records)):
        click.echo(f"warning: {page} has no stability-table markers", err=True)
    defects = [r["name"] for r in records if r["verdict"] not in ("stable", "refused")]
    if defects:
        raise Failed(f"defects (neither stable nor refused): {', '.join(defects)}")
