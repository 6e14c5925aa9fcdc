"""`bookbot serve`: the remote-browsing web service and its robot worker (docs/serve.md)."""

from __future__ import annotations

import argparse
import logging
import signal
import socket
import sys
from typing import Any

from bookbot_bt.commands.numbers import MAX_RATE_HZ, MAX_SEED, finite, whole

DEFAULT_DB = "bookbot-serve.db"
EXIT_INTERRUPTED = 130


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "serve",
        help="serve the remote-browsing web page and API over one robot",
        description="Start one web server and one robot worker (the simulated robot and "
        "library unless --config names hardware). Exit status: 0 after a clean stop, "
        "1 when the server cannot start, 2 invalid input, 130 interrupted (SIGINT/SIGTERM).",
    )
    parser.add_argument("--host", default="127.0.0.1", help="address to bind (127.0.0.1)")
    parser.add_argument(
        "--port", type=whole(0, 65535), default=8080, help="TCP port (8080; 0 picks a free one)"
    )
    parser.add_argument(
        "--db", default=DEFAULT_DB, metavar="PATH", help=f"SQLite file ({DEFAULT_DB})"
    )
    parser.add_argument(
        "--config", metavar="FILE", help="robot configuration (default: simulation)"
    )
    parser.add_argument(
        "--fast", action="store_true", help="run the simulated clock as fast as it goes"
    )
    parser.add_argument(
        "--operator-token-file",
        metavar="F",
        help="read the operator's token from F (else a new one is printed at start-up)",
    )
    parser.add_argument(
        "--seed", type=whole(0, MAX_SEED), help="the simulation's seed (default: the config's)"
    )
    parser.add_argument(
        "--rate",
        type=finite(0, MAX_RATE_HZ, low_open=True),
        default=20.0,
        metavar="HZ",
        help="tick rate (20)",
    )
    parser.add_argument(
        "--in-process",
        action="store_true",
        help="run the robot worker in the server's process (default: a process of its own)",
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    from bookbot_bt.errors import BookbotError

    if not 0 <= args.port <= 65535:
        raise BookbotError(f"--port must be 0 to 65535, got {args.port}")
    if args.rate <= 0:
        raise BookbotError(f"--rate must be positive, got {args.rate}")
    try:
        import uvicorn
    except ModuleNotFoundError as error:
        print(
            f"bookbot serve: {error.name} is missing;"
            " install the extra: pip install 'bookbot-bt[serve]'",
            file=sys.stderr,
        )
        return 1
    from bookbot_bt.serve.setup import open_service

    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    sock = _bind(args.host, args.port)
    if sock is None:
        return 1
    opened = open_service(
        db=args.db,
        config_path=args.config,
        fast=args.fast,
        token_file=args.operator_token_file,
        seed=args.seed,
        rate_hz=args.rate,
        robot_process=not args.in_process,
    )
    service, token, app = opened
    host, port = sock.getsockname()[:2]
    print(f"bookbot serve: http://{host}:{port}/ (operator page: http://{host}:{port}/operator)")
    if args.operator_token_file is None:
        print(f"bookbot serve: operator token: {token}")
    else:
        print(f"bookbot serve: operator token read from {args.operator_token_file}")
    sys.stdout.flush()
    config = uvicorn.Config(app, log_level="warning", access_log=False, timeout_graceful_shutdown=3)
    server = uvicorn.Server(config)
    previous = signal.signal(signal.SIGTERM, _terminated)
    interrupted = False
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        interrupted = True
    finally:
        signal.signal(signal.SIGTERM, previous)
        service.stop()
        service.store.close()
        sock.close()
    return EXIT_INTERRUPTED if interrupted or server.should_exit else 0


def _terminated(_signum: int, _frame: Any) -> None:
    raise KeyboardInterrupt


def _bind(host: str, port: int) -> socket.socket | None:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as error:
        sock.close()
        print(f"bookbot serve: cannot listen on {host}:{port}: {error.strerror}", file=sys.stderr)
        return None
    sock.listen(128)
    sock.set_inheritable(True)
    return sock
