"""The ``stirtank`` command's exit statuses, and the one rule that maps an error to one.

Commands never pick a number. They raise: an error of one of the families below (the
package's own errors derive from them), or anything else. :func:`status_of` turns it into
the status and the one line the user reads; ``cli.py`` applies it to every command, and
scripts that run ``stirtank`` (sweep members, Slurm jobs) read the same :class:`ExitStatus`.
"""

from __future__ import annotations

import errno
import os
from enum import IntEnum

import click


class ExitStatus(IntEnum):
    """What a ``stirtank`` command's exit status means (``stirtank --help`` prints it)."""

    DONE = 0
    #: refused before anything is written or launched: case file, pre-flight, sweep file,
    #: options, a locked case, a checkpoint that does not fit, a damaged file named
    BAD_INPUT = 2
    #: failed: a tool or the solver (divergence included: the solver itself exits 3 on
    #: it), a step after the input was accepted, or the answer is no (verify target
    #: missed, a stability defect, a toolchain gap); also an internal error
    RUN_FAILED = 3
    FAILED = 3
    #: stopped on a signal or Ctrl-C; a run after writing a checkpoint (``--resume``)
    CHECKPOINTED = 4
    INTERRUPTED = 4


class StatusError(Exception):
    """An error that says which status it ends a command with, and its line's first word."""

    status: ExitStatus = ExitStatus.FAILED
    label: str = "error"


class BadInput(StatusError, ValueError):
    """The user's input is refused before anything is written or launched."""

    status = ExitStatus.BAD_INPUT


class RunFailed(StatusError, RuntimeError):
    """A tool (gmsh, an OpenFOAM utility, sbatch) or the solver failed."""

    status = ExitStatus.RUN_FAILED


class StoppedAtCheckpoint(StatusError, RuntimeError):
    """A stop signal ended the run after it wrote a checkpoint."""

    status = ExitStatus.CHECKPOINTED
    label = "stopped"


class Failed(StatusError):
    """The command ran and its answer is no, or a step after the input was accepted failed."""

    status = ExitStatus.FAILED


_OS_HINTS = {errno.EROFS: "the file system is read-only: use a writable folder",
             errno.EACCES: "no permission: use a folder you own",
             errno.ENOTDIR: "a path component is a file, not a folder",
             errno.ENOSPC: "the disk is full: free space or use another folder",
             errno.ENOENT: "no such file or folder"}


def status_of(exc: BaseException) -> tuple[ExitStatus, str]:
    """(exit status, the one line to print) for any error that reaches the command line."""
    if isinstance(exc, StatusError):
        return exc.status, f"{exc.label}: {exc}"
    if isinstance(exc, KeyboardInterrupt):
        return ExitStatus.INTERRUPTED, "stopped (Ctrl-C)"
    if isinstance(exc, UnicodeDecodeError):
        return ExitStatus.BAD_INPUT, (f"error: a file is not UTF-8 text ({exc.reason} at byte "
                                      f"{exc.start}); save it as UTF-8")
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        hint = _OS_HINTS.get(exc.errno or 0)
        # a folder the user named that cannot be written is refused input; a disk that
        # fills on the way is a failure of the step that was writing
        status = ExitStatus.FAILED if exc.errno in (errno.ENOSPC, errno.EDQUOT) else \
            ExitStatus.BAD_INPUT
        return status, (f"error: {where}{exc.strerror or exc}"
                        + (f"; hint: {hint}" if hint else ""))
    return ExitStatus.FAILED, (f"error: internal error: {type(exc).__name__}: {exc} (run again "
                               "with STIRTANK_DEBUG=1 for the traceback, and please report it)")


def help_text() -> str:
    """The statuses as ``stirtank --help`` lists them (click's no-rewrap marker first)."""
    return """\b
Exit status, every command (docs/cli.md has each one's own cases):
  0  done (verify: target met)
  2  bad input or refused, nothing written or launched (case file,
     pre-flight check, sweep file, options, a damaged file named)
  3  failed: a tool or the solver (divergence included: divergence.json),
     verify target missed, doctor finds a gap, stability defect, post
     found no results, report failed while drawing
  4  interrupted (a signal, Ctrl-C); a run after writing a checkpoint:
     stirtank run --resume DIR"""


class _EndsWithStatus:
    """What a raised error ends a command with: :func:`status_of`'s status and line, never a
    traceback (``STIRTANK_DEBUG=1`` shows the traceback of an unforeseen one)."""

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)  # type: ignore[misc]
        except (click.exceptions.Exit, click.ClickException, click.Abort):
            raise
        except (Exception, KeyboardInterrupt) as exc:  # noqa: BLE001 - the one place
            if os.environ.get("STIRTANK_DEBUG") and not isinstance(exc, StatusError):
                raise
            status, line = status_of(exc)
            click.echo(line, err=True)
            ctx.exit(int(status))


class StatusCommand(_EndsWithStatus, click.Command):
    """A ``stirtank`` sub-command (``@click.command(cls=StatusCommand)``)."""


class StatusGroup(_EndsWithStatus, click.Group):
    """The ``stirtank`` group: the same rule for faults outside any sub-command."""
