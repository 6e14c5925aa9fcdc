"""`bookbot run NAME --foxglove PORT`: a Foxglove WebSocket client sees the tree tick.

foxglove-sdk 0.30 speaks the protocol under its new name, foxglove.sdk.v1 (the messages of
foxglove.websocket.v1); the client offers both.
"""

from __future__ import annotations

import asyncio
import json
import signal
import socket
import struct
import subprocess
import time
from pathlib import Path

import websockets

from tests.cli.conftest import bookbot_command

SUBPROTOCOLS = ("foxglove.sdk.v1", "foxglove.websocket.v1")


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
    return port


async def tree_states(port: int, wanted: int, deadline_s: float) -> list[dict[str, object]]:
    """Subscribe to /tree/state and collect ``wanted`` messages (decoded JSON)."""
    while True:
        try:
            socket_ = await websockets.connect(
                f"ws://127.0.0.1:{port}",
                subprotocols=[websockets.Subprotocol(name) for name in SUBPROTOCOLS],
            )
            break
        except OSError:
            if time.monotonic() > deadline_s:
                raise
            await asyncio.sleep(0.1)
    states: list[dict[str, object]] = []
    async with socket_:
        assert socket_.subprotocol in SUBPROTOCOLS
        while len(states) < wanted:
            message = await asyncio.wait_for(socket_.recv(), deadline_s - time.monotonic())
            if isinstance(message, str):
                op = json.loads(message)
                if op.get("op") == "advertise":
                    for channel in op["channels"]:
                        if channel["topic"] == "/tree/state":
                            request = {"id": 1, "channelId": channel["id"]}
                            await socket_.send(
                                json.dumps({"op": "subscribe", "subscriptions": [request]})
                            )
            elif message[0] == 0x01:  # message data: opcode, subscription, log time, payload
                subscription, _ = struct.unpack_from("<IQ", message, 1)
                assert subscription == 1
                states.append(json.loads(message[13:]))
    return states


def test_a_client_receives_tree_states_during_the_run(tmp_path: Path) -> None:
    tree = tmp_path / "slow.yaml"
    # A run long enough for any machine's load: the test stops it with SIGINT once it has
    # the states it wants (a 4 s run once ended before a starved client had subscribed).
    tree.write_text("tree: slow\nroot:\n  sequence: [{wait: {name: Pause, seconds: 60}}]\n")
    port = free_port()
    process = subprocess.Popen(
        [
            *bookbot_command(),
            "run",
            str(tree),
            "--realtime",
            "--rate",
            "10",
            "--quiet",
            "--foxglove",
            str(port),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        states = asyncio.run(tree_states(port, 3, time.monotonic() + 120))  # start-up under load
    finally:
        process.send_signal(signal.SIGINT)
        stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr  # stopped by the signal, as documented
    ticks = [int(str(state["tick"])) for state in states]
    assert ticks == sorted(ticks) and len(set(ticks)) == 3
    assert all(state["statuses"] == {"0": "RUNNING", "0.0": "RUNNING"} for state in states)
    assert "slow: INTERRUPTED (interrupted by SIGINT)" in stdout


def test_the_server_listens_on_loopback_only(tmp_path: Path) -> None:
    from bookbot_bt.recording.live import LiveBackend

    backend = LiveBackend(port=0)
    try:
        assert backend.host == "127.0.0.1" and backend.port > 0
        with socket.create_connection(("127.0.0.1", backend.port), timeout=5):
            pass
    finally:
        backend.close()


def test_a_port_in_use_or_out_of_range_is_refused(tmp_path: Path) -> None:
    tree = tmp_path / "quick.yaml"
    tree.write_text("tree: quick\nroot: {success: {}}\n")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        for value in (str(port), "70000", "http"):
            result = subprocess.run(
                [*bookbot_command(), "run", str(tree), "--quiet", "--foxglove", value],
                capture_output=True,
                text=True,
                timeout=60,
                check=False,
            )
            assert result.returncode == 2, result.stderr
            assert "Traceback" not in result.stderr
            assert "--foxglove" in result.stderr
