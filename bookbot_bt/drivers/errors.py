"""The drivers' branch of the exception tree."""

from __future__ import annotations

from bookbot_bt.errors import BookbotError


class DriverError(BookbotError):
    """A device could not do what was asked; the message names the device."""

    def __init__(self, message: str, *, device: str = "") -> None:
        self.device = device
        super().__init__(f"{device}: {message}" if device else message)


class DriverTimeout(DriverError):
    """A device did not answer within its timeout (after the bounded retries)."""


class ChecksumError(DriverError):
    """A reply arrived with a checksum (CRC) that does not match its contents."""


class HardwareFault(DriverError):
    """A device reported a hardware error; carries its id and raw error bits."""

    def __init__(
        self, message: str, *, device: str = "", device_id: int = 0, error_bits: int = 0
    ) -> None:
        self.device_id = device_id
        self.error_bits = error_bits
        detail = f"{message} (id {device_id}, error bits 0x{error_bits:02x})"
        super().__init__(detail, device=device)


class LimitError(DriverError):
    """A goal lies outside a joint's (or a device's) limits; nothing was sent."""

    def __init__(self, message: str, *, device: str = "", joint: str = "") -> None:
        self.joint = joint
        super().__init__(message, device=device)
