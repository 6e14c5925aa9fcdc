"""Framing a byte stream into Protocol 2.0 packets, resynchronising after garbage.

Pure: `PacketReader.feed(data)` takes whatever bytes arrived and returns the packets (and
the broken ones) they completed; no port, no thread, no clock. Like pyserial's
``threaded.Packetizer`` the port loop around it stays thin.
"""

from __future__ import annotations

from bookbot_bt.drivers.dynamixel.packet import HEADER, Packet, PacketError, decode, packet_length


class PacketReader:
    """Finds packets in a stream: skips bytes before a header, drops packets that fail."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        #: Bytes thrown away while looking for a header (garbage, broken packets).
        self.discarded = 0

    def clear(self) -> None:
        """Forget any partial packet (after a timeout, before a retry)."""
        self.discarded += len(self._buffer)
        self._buffer.clear()

    @property
    def pending(self) -> int:
        """Bytes held back as the start of a packet not yet complete."""
        return len(self._buffer)

    def feed(self, data: bytes) -> list[Packet | PacketError]:
        """Add ``data``; return each packet it completed, or the error of a broken one."""
        self._buffer += data
        out: list[Packet | PacketError] = []
        buffer = self._buffer
        while True:
            start = buffer.find(HEADER)
            if start < 0:
                # Keep a tail that may be the start of a header.
                keep = 0
                for size in (3, 2, 1):
                    if buffer.endswith(HEADER[:size]):
                        keep = size
                        break
                self.discarded += len(buffer) - keep
                del buffer[: len(buffer) - keep]
                return out
            if start:
                self.discarded += start
                del buffer[:start]
            if len(buffer) < 7:
                return out
            try:
                total = packet_length(bytes(buffer[:7]))
            except PacketError:
                self.discarded += 1
                del buffer[:1]
                continue
            if len(buffer) < total:
                return out
            try:
                out.append(decode(bytes(buffer[:total])))
            except PacketError as error:
                out.append(error)
                self.discarded += 1
                del buffer[:1]
                continue
            del buffer[:total]
