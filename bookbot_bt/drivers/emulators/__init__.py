"""Software emulators of the serial devices, served on pseudo-terminals, with faults.

``emulator://NAME`` URLs open the emulator registered as NAME (`registry`).
"""

from bookbot_bt.drivers.emulators.camera import PatternCamera
from bookbot_bt.drivers.emulators.faults import Fault, FaultQueue
from bookbot_bt.drivers.emulators.odrive import ODriveEmulator, ODriveModel
from bookbot_bt.drivers.emulators.pty_server import PtyServer
from bookbot_bt.drivers.emulators.registry import lookup, register, start_odrive, start_servo_bus
from bookbot_bt.drivers.emulators.servo_bus import ServoBusEmulator, ServoBusModel
from bookbot_bt.drivers.emulators.xservo import XServo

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
