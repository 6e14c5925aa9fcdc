"""ODrive's ASCII protocol: the pure line codec, the client over a port, the base driver."""

from drivers.odrive.base import ODriveBase, Wheel
from drivers.odrive.client import ODriveClient
from drivers.odrive.protocol import LineReader, ReplyError, checksum, decode, encode

__all__ = [
    "LineReader",
    "ODriveBase",
    "ODriveClient",
    "ReplyError",
    "Wheel",
    "checksum",
    "decode",
    "encode",
]
