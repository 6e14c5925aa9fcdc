"""ODrive's ASCII protocol: the pure line codec, the client over a port, the base driver."""

from drivers.odrive.base import ODriveBase
from drivers.odrive.base_settings import BaseSettings, Wheel, read_base_settings
from drivers.odrive.client import ODriveClient
from drivers.odrive.protocol import LineReader, ReplyError, checksum, decode, encode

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
