"""Software emulators of the serial devices, served on pseudo-terminals, with faults.

``emulator://NAME`` URLs open the emulator registered as NAME (`registry`).
"""

from drivers.emulators.camera import PatternCamera
from drivers.emulators.faults import Fault, FaultQueue
from drivers.emulators.odrive import ODriveEmulator, ODriveModel
from drivers.emulators.pty_server import PtyServer
from drivers.emulators.registry import lookup, register, start_odrive, start_servo_bus
from drivers.emulators.servo_bus import ServoBusEmulator, ServoBusModel
from drivers.emulators.xservo import XServo

__all__ = [
    "Fault",
    "FaultQueue",
    "ODriveEmulator",
    "ODriveModel",
    "PatternCamera",
    "PtyServer",
    "ServoBusEmulator",
    "ServoBusModel",
    "XServo",
    "lookup",
    "register",
    "start_odrive",
    "start_servo_bus",
]
