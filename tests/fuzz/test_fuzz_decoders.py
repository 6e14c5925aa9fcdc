"""The Dynamixel and ODrive decoders on random and mutated bytes: packets, lines or their
own errors (`PacketError`, `ReplyError`), never another exception, never stuck."""

from __future__ import annotations

from functools import partial

from hypothesis import given
from hypothesis import strategies as st

from bookbot_bt.drivers.dynamixel import packet as pk
from bookbot_bt.drivers.dynamixel.reader import PacketReader
from bookbot_bt.drivers.odrive import protocol as od
from tests.fuzz.bounds import FUZZ, bounded

VALID = [
    pk.encode_status(1, 0, bytes(8)),
    pk.encode_status(7, 0x80, b"\xff\xff\xfd\x00"),  # data that needs byte stuffing
    pk.ping(3),
    pk.sync_read([1, 2, 3], 128, 8),
    pk.sync_write(116, {1: b"\x00\x08\x00\x00", 2: b"\x10\x00\x00\x00"}),
]


@st.composite
def mutated_stream(draw: st.DrawFn) -> bytes:
    stream = bytearray(b"".join(draw(st.lists(st.sampled_from(VALID), min_size=1, max_size=4))))
    for _ in range(draw(st.integers(0, 6))):
        at = draw(st.integers(0, len(stream)))
        how = draw(st.sampled_from(("flip", "insert", "delete")))
        if how == "flip" and at < len(stream):
            stream[at] ^= draw(st.integers(1, 255))
        elif how == "insert":
            stream[at:at] = draw(
                st.sampled_from([b"\xff\xff\xfd\x00", b"\xff\xff\xfd", b"\xfd", b"\x00" * 3])
            )
        else:
            del stream[at : at + draw(st.integers(1, 5))]
    return bytes(stream)


def feed_in_chunks(stream: bytes, sizes: list[int]) -> list[pk.Packet | pk.PacketError]:
    reader = PacketReader()
    out: list[pk.Packet | pk.PacketError] = []
    at = 0
    for size in [*sizes, len(stream)]:
        out += reader.feed(stream[at : at + size])
        at += size
    assert reader.pending <= len(stream)
    return out


@FUZZ
@given(
    stream=st.binary(max_size=600) | mutated_stream(),
    sizes=st.lists(st.integers(1, 40), max_size=8),
)
def test_the_packet_reader_never_raises(stream: bytes, sizes: list[int]) -> None:
    items = bounded(lambda: feed_in_chunks(stream, sizes), ())
    assert items is not None
    for item in items:
        assert isinstance(item, (pk.Packet, pk.PacketError))


@FUZZ
@given(raw=st.binary(max_size=300) | mutated_stream())
def test_decode_gives_a_packet_or_a_packet_error(raw: bytes) -> None:
    bounded(lambda: pk.decode(raw), (pk.PacketError,))
    bounded(lambda: pk.packet_length(raw[:7]), (pk.PacketError,))


@FUZZ
@given(packet=st.sampled_from(VALID))
def test_valid_packets_survive_any_split(packet: bytes) -> None:
    for cut in range(1, len(packet)):
        items = feed_in_chunks(b"\x00\xff" + packet, [cut])
        assert [type(item) for item in items] == [pk.Packet]


ODRIVE_LINES = [b"0.5 1.25", b"12*42", b"", b"unknown command", b"invalid property"]


@FUZZ
@given(
    raw=st.binary(max_size=400)
    | st.lists(st.sampled_from(ODRIVE_LINES), max_size=5).map(b"\r\n".join),
    checksum=st.booleans(),
)
def test_odrive_lines_decode_or_raise_reply_error(raw: bytes, checksum: bool) -> None:
    reader = od.LineReader()
    lines = bounded(lambda: reader.feed(raw), ())
    assert lines is not None
    for line in lines:
        text = bounded(partial(od.decode, line, with_checksum=checksum), (od.ReplyError,))
        if text is not None:
            bounded(partial(od.parse_feedback, text), (od.ReplyError,))
            bounded(partial(od.parse_number, text), (od.ReplyError,))
