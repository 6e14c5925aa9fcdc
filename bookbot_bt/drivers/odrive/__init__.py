"""ODrive's ASCII protocol: the pure line codec, the client over a port, the base driver."""

from bookbot_bt.drivers.odrive.base import ODriveBase
from bookbot_bt.drivers.odrive.base_settings import BaseSettings, Wheel, read_base_settings
from bookbot_bt.drivers.odrive.client import ODriveClient
from bookbot_bt.drivers.odrive.protocol import LineReader, ReplyError, checksum, decode, encode

__all__ = [
    "BaseSettings",
    "LineReader",
    "ODriveBase",
    "ODriveClient",
    "ReplyError",
    "Wheel",
    "checksum",
    "decode",
    "encode",
    "read_base_settings",
]
