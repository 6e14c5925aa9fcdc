"""A signal at any moment of start-up is obeyed: devices opened are stopped, exit 130."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

from bookbot_bt.config import load_config
from bookbot_bt.drivers import factory
from bookbot_bt.drivers.arm import DynamixelArm
from bookbot_bt.drivers.emulators.registry import is_registered
from bookbot_bt.drivers.gripper import DynamixelGripper
from bookbot_bt.drivers.odrive.base import ODriveBase
from bookbot_bt.interrupt import Interrupt, Interrupted
from tests.cli.conftest import bookbot_command

EMULATOR_CONFIG = Path(__file__).resolve().parents[2] / "docs" / "robot-emulator.yaml"


def wait_until_bookbot_handles_sigterm(pid: int, timeout_s: float = 30.0) -> None:
    """Wait until the child catches SIGTERM: `bookbot`'s entry point installs its handler
    first thing (CPython itself leaves SIGTERM at the default).

    Before that no program can obey a signal (the interpreter is still starting and
    importing; docs/cli.md: such a signal ends the process with 143), and on a loaded
    machine that can take longer than the delays below; the delays count from here, so
    the SIGTERM still lands in bookbot's own start-up.
    """
    status = Path(f"/proc/{pid}/status")
    if not status.exists():  # not Linux: fall back to the delay alone
        return
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for line in status.read_text().splitlines():
            if line.startswith("SigCgt:") and int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1:
                return
        time.sleep(0.005)
    raise AssertionError("the child never installed its SIGTERM handler")


@pytest.mark.parametrize("delay_s", [0.3, 1.0, 2.5])
def test_sigterm_during_start_up_ends_the_run_with_130(tmp_path: Path, delay_s: float) -> None:
    process = subprocess.Popen(
        [*bookbot_command(), "run", "fetch_book", "--realtime", "--seed", "1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    started_s = time.monotonic()
    wait_until_bookbot_handles_sigterm(process.pid)
    time.sleep(max(0.0, delay_s - (time.monotonic() - started_s)))
    process.send_signal(signal.SIGTERM)
    sent_s = time.monotonic()
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr
    assert "SIGTERM" in stdout + stderr
    assert "SUCCESS" not in stdout  # the mission did not run on
    assert time.monotonic() - sent_s < 20  # one start-up step, not the whole fetch


def test_a_signal_while_a_device_opens_stops_those_opened_and_opens_no_more(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    stopped: list[str] = []
    for cls, name in ((DynamixelArm, "arm"), (DynamixelGripper, "gripper"), (ODriveBase, "base")):
        original = cls.stop

        def spy(self: Any, _original: Any = original, _name: str = name) -> None:
            stopped.append(_name)
            _original(self)

        monkeypatch.setattr(cls, "stop", spy)
    opened: list[str] = []
    laser = factory._Builder.laser
    camera = factory._Builder.camera

    def slow_laser(self: factory._Builder) -> Any:
        opened.append("laser")
        os.kill(os.getpid(), signal.SIGTERM)  # arrives while the laser's port opens
        time.sleep(0.2)
        return laser(self)

    def spy_camera(self: factory._Builder) -> Any:
        opened.append("camera")
        return camera(self)

    monkeypatch.setattr(factory._Builder, "laser", slow_laser)
    monkeypatch.setattr(factory._Builder, "camera", spy_camera)
    interrupt = Interrupt()
    with (
        interrupt.installed(),
        pytest.raises(Interrupted, match=r"SIGTERM while opening devices\.laser"),
    ):
        factory.build_drivers(load_config(EMULATOR_CONFIG), interrupt=interrupt)
    assert opened == ["laser"]  # the camera was never opened
    assert sorted(stopped) == ["arm", "base", "gripper"]  # every device opened got a stop
    assert not is_registered("dynamixel") and not is_registered("odrive")  # all closed


def test_without_a_signal_the_build_is_unchanged() -> None:
    interrupt = Interrupt()
    with interrupt.installed():
        drivers = factory.build_drivers(load_config(EMULATOR_CONFIG), interrupt=interrupt)
    assert drivers.close_all() == []


def test_a_sigterm_the_moment_the_handler_is_installed_still_exits_130(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The handler runs at the next bytecode after the signal: a SIGTERM landing right as
    `main` installs it must be caught by `main` (exit 130), not escape it as an uncaught
    KeyboardInterrupt (the process then dies by SIGINT: status -2)."""
    from bookbot_bt import cli

    real_signal = signal.signal
    before = signal.getsignal(signal.SIGTERM)

    def install_then_signal(signum: int, handler: Any) -> Any:
        previous = real_signal(signum, handler)
        if signum == signal.SIGTERM and handler is not signal.SIG_DFL:
            signal.raise_signal(signal.SIGTERM)
        return previous

    monkeypatch.setattr(cli.signal, "signal", install_then_signal)
    try:
        status = cli.main(["--help"])
    finally:
        real_signal(signal.SIGTERM, before)
    assert status == 130
    assert "interrupted by SIGTERM" in capsys.readouterr().err
