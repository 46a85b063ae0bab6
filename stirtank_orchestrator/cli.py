"""The ``stirtank`` command: one entry point, one sub-command per concern.

Each sub-command lives beside the code it drives; this file only wires them together.
"""

from __future__ import annotations

import errno
import os
import sys

import click

from stirtank_orchestrator import __version__
from stirtank_orchestrator.case.command import (
    check_command,
    init_command,
    mesh_command,
    run_command,
)
from stirtank_orchestrator.ert.post import post_command
from stirtank_orchestrator.report.command import report_command
from stirtank_orchestrator.report.validation import validate_command
from stirtank_orchestrator.stability.command import stability_command
from stirtank_orchestrator.sweep.command import status_command, sweep_command
from stirtank_orchestrator.toolchain import doctor_command
from stirtank_orchestrator.verify.command import verify_command

EXIT_CODES = """\b
Exit status (docs/cli.md has each command's own meanings):
  0  done (verify: target met)
  1  failed: verify target missed, doctor finds a gap, stability defect,
     post refused or failed, report failed while drawing
  2  bad input, refused before anything is written or launched
     (case file, pre-flight check, sweep file, options)
  3  a tool or the solver failed, divergence included (the solver's
     stability checks exit 3 and write divergence.json)
  4  run interrupted after a checkpoint: stirtank run --resume DIR"""


class FriendlyGroup(click.Group):
    """No traceback reaches a user: file-system and decoding faults become one line naming
    the path and the cause (exit 2: input), a tool's failure exit 3, anything unforeseen
    one line with how to see the traceback (``STIRTANK_DEBUG=1``)."""

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.ClickException, click.Abort, SystemExit):
            raise
        except KeyboardInterrupt:
            click.echo("stopped (Ctrl-C)", err=True)
            sys.exit(130)
        except Exception as exc:  # noqa: BLE001 - the one place that must catch all
            if os.environ.get("STIRTANK_DEBUG"):
                raise
            code, text = describe_failure(exc)
            click.echo(f"error: {text}", err=True)
            sys.exit(code)


def describe_failure(exc: BaseException) -> tuple[int, str]:
    """(exit status, one line) for an exception no command handled itself."""
    from stirtank_orchestrator.runner.local import ToolError

    if isinstance(exc, UnicodeDecodeError):
        return 2, (f"a file is not UTF-8 text ({exc.reason} at byte {exc.start}); save it as "
                   "UTF-8")
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        why = exc.strerror or str(exc)
        hint = {errno.EROFS: "the file system is read-only: use a writable folder",
                errno.EACCES: "no permission: use a folder you own",
                errno.ENOTDIR: "a path component is a file, not a folder",
                errno.ENOSPC: "the disk is full: free space or use another folder",
                errno.ENOENT: "no such file or folder"}.get(exc.errno or 0)
        return 2, f"{where}{why}" + (f"; hint: {hint}" if hint else "")
    if isinstance(exc, ToolError):
        return 3, str(exc)
    return 1, (f"internal error: {type(exc).__name__}: {exc} (run again with "
               "STIRTANK_DEBUG=1 for the traceback, and please report it)")


@click.group(cls=FriendlyGroup, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=EXIT_CODES)
@click.version_option(__version__, prog_name="stirtank")
def main() -> None:
    """Open CFD-DEM for solid-liquid stirred tanks (OpenFOAM v1912 + LIGGGHTS 3.8).

    A case is one TOML file: init writes it, run meshes and runs it, post computes the
    mixing indexes, report draws them with the error against run time; sweep runs many.

    Example: stirtank init --preset demo d && stirtank run d && stirtank post d &&
    stirtank report d
    """


main.add_command(post_command)
main.add_command(verify_command)
main.add_command(doctor_command)
main.add_command(init_command)
main.add_command(mesh_command)
main.add_command(check_command)
main.add_command(run_command)
main.add_command(sweep_command)
main.add_command(status_command)
main.add_command(report_command)
main.add_command(validate_command)
main.add_command(stability_command)

if __name__ == "__main__":  # pragma: no cover
    main()
