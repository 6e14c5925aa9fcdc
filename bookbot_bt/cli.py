"""The `bookbot` command.

Every sub-command lives in a module of `bookbot_bt.commands` that defines
``register(subparsers)``. Those modules import only the standard library at module level;
heavy libraries (OpenCV, Pinocchio) are imported inside the handlers that need them, so
that `bookbot --help` and `bookbot validate` start quickly.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
from collections.abc import Sequence

from bookbot_bt import __version__
from bookbot_bt.errors import BookbotError

#: Sub-command modules, in the order `bookbot --help` lists them.
COMMAND_MODULES = (
    "run",
    "validate",
    "show",
    "skills",
    "schema",
    "replay",
    "perceive",
    "calibrate",
    "robot",
    "devices",
    "sim",
    "bench",
    "serve",
    "catalogue",
)

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_INVALID = 2
EXIT_INTERRUPTED = 130


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser with every installed sub-command.

    Given a command line ``argv`` that starts with a sub-command, only that one is
    registered (and no completion): registering them all imports every command's modules
    (the bench suites, the completion library), which `bookbot validate` would pay for at
    each start.
    """
    parser = argparse.ArgumentParser(
        prog="bookbot",
        description="Run, check and inspect the behaviour trees of the book-fetching robot.",
    )
    parser.add_argument("--version", action="version", version=f"bookbot {__version__}")
    wanted = _named_command(argv)
    if wanted is None:
        _add_completion(parser)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in (wanted,) if wanted is not None else COMMAND_MODULES:
        try:
            module = importlib.import_module(f"bookbot_bt.commands.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"bookbot_bt.commands.{name}":
                raise
            continue
        module.register(subparsers)
    return parser


def _named_command(argv: Sequence[str] | None) -> str | None:
    """The sub-command ``argv`` starts with, when it is one (else None: build them all)."""
    if not argv or argv[0] not in COMMAND_MODULES or "--print-completion" in argv:
        return None
    return argv[0]


def _add_completion(parser: argparse.ArgumentParser) -> None:
    """`bookbot --print-completion bash|zsh`: a completion script for the shell (shtab)."""
    try:
        import shtab
    except ImportError:  # pragma: no cover - a dependency; completion is a convenience
        return
    shtab.add_argument_to(parser, ["--print-completion"], help="print a bash/zsh completion script")


def _interrupted(signum: int, _frame: object) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the `bookbot` console script; returns the exit status."""
    _closed_streams_to_devnull()
    try:
        if threading.current_thread() is threading.main_thread():
            # Until a command installs its own handling (`run` notes signals and stops the
            # robot safely), SIGTERM ends the command as SIGINT does: exit 130, no
            # traceback. Installed inside the `try`: a SIGTERM that lands in the very next
            # bytecode (the handler runs there) is caught too, not left to escape `main`.
            signal.signal(signal.SIGTERM, _interrupted)
        return _main(argv)
    except KeyboardInterrupt as error:
        name = str(error) or "SIGINT"
        print(f"bookbot: interrupted by {name}", file=sys.stderr)
        return EXIT_INTERRUPTED


def _main(argv: Sequence[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help (0) or a usage error (2, argparse's message printed)
        return done.code if isinstance(done.code, int) else EXIT_INVALID
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return EXIT_INVALID
    try:
        status: int = handler(args)
    except BookbotError as error:
        print(f"bookbot: {error}", file=sys.stderr)
        return EXIT_INVALID
    except UnicodeDecodeError as error:  # a reader that did not name its file: still input
        bad = error.object[error.start : error.start + 1].hex()
        print(f"bookbot: an input file is not UTF-8 text (byte 0x{bad})", file=sys.stderr)
        return EXIT_INVALID
    except BrokenPipeError:
        return EXIT_OK
    return status


def _closed_streams_to_devnull() -> None:
    """A closed stdout or stderr (`>&-`) reads as None; libraries need a file there."""
    for name in ("stdout", "stderr"):
        if getattr(sys, name) is None:
            setattr(sys, name, open(os.devnull, "w"))  # noqa: SIM115  (kept for the process)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
