"""The in-process emulators that ``emulator://NAME`` URLs name.

`start_servo_bus` and `start_odrive` start an emulator on a pseudo-terminal and register
it under a name; `bookbot_bt.drivers.ports.open_port` then opens its terminal for ``emulator://NAME``.
A stopped emulator leaves the registry.
"""

from __future__ import annotations

import threading
from collections.abc import Iterable
from typing import TYPE_CHECKING

from bookbot_bt.clock import Clock

if TYPE_CHECKING:
    from bookbot_bt.drivers.emulators.odrive import ODriveEmulator
    from bookbot_bt.drivers.emulators.pty_server import PtyServer
    from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator

_emulators: dict[str, PtyServer] = {}
_lock = threading.Lock()


def register(name: str, emulator: PtyServer) -> None:
    """Make ``emulator`` reachable as ``emulator://name``; it leaves when stopped."""
    with _lock:
        if name in _emulators and _emulators[name].running:
            raise ValueError(f"an emulator named {name!r} is already running")
        _emulators[name] = emulator


def lookup(name: str) -> PtyServer:
    """The running emulator named ``name``; `KeyError` naming the running ones if none."""
    with _lock:
        emulator = _emulators.get(name)
        if emulator is None or not emulator.running:
            _emulators.pop(name, None)
            known = ", ".join(sorted(_emulators)) or "none"
            raise KeyError(f"no emulator named {name!r} is running (running: {known})")
        return emulator


def is_registered(name: str) -> bool:
    """Whether an emulator named ``name`` is running."""
    try:
        lookup(name)
    except KeyError:
        return False
    return True


def unregister(name: str) -> None:
    """Forget ``name`` (does not stop the emulator)."""
    with _lock:
        _emulators.pop(name, None)


def start_servo_bus(
    name: str, ids: Iterable[int], *, clock: Clock | None = None
) -> ServoBusEmulator:
    """Start an X-series bus emulator holding ``ids`` and register it as ``name``."""
    from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator

    emulator = ServoBusEmulator(ids, clock=clock, name=name)
    register(name, emulator)
    return emulator.start()


def start_odrive(name: str, *, clock: Clock | None = None) -> ODriveEmulator:
    """Start a two-axis ODrive emulator and register it as ``name``."""
    from bookbot_bt.drivers.emulators.odrive import ODriveEmulator

    emulator = ODriveEmulator(clock=clock, name=name)
    register(name, emulator)
    return emulator.start()
