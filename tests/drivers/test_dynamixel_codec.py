"""The Protocol 2.0 codec against the examples of the ROBOTIS e-Manual, and its invariants."""

from __future__ import annotations

import random

import pytest

from bookbot_bt.drivers.dynamixel import packet as pk
from bookbot_bt.drivers.dynamixel.crc import CRC_TABLE
from bookbot_bt.drivers.dynamixel.reader import PacketReader


def h(text: str) -> bytes:
    return bytes.fromhex(text)


def test_crc_table_starts_like_the_published_one() -> None:
    assert CRC_TABLE[:8] == (0x0000, 0x8005, 0x800F, 0x000A, 0x801B, 0x001E, 0x0014, 0x8011)
    assert CRC_TABLE[255] == 0x0202


@pytest.mark.parametrize(
    ("built", "expected"),
    [
        (pk.ping(1), "FF FF FD 00 01 03 00 01 19 4E"),
        (pk.ping(pk.BROADCAST_ID), "FF FF FD 00 FE 03 00 01 31 42"),
        (pk.read(1, 132, 4), "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15"),
        (pk.write(1, 116, pk.le(512, 4)), "FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89"),
        (pk.reboot(1), "FF FF FD 00 01 03 00 08 2F 4E"),
        (pk.sync_read([1, 2], 132, 4), "FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA"),
        (
            pk.sync_write(116, {1: pk.le(150, 4), 2: pk.le(170, 4)}),
            "FF FF FD 00 FE 11 00 83 74 00 04 00 01 96 00 00 00 02 AA 00 00 00 82 87",
        ),
        (pk.encode_status(1, 0, h("06 04 26")), "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"),
        (pk.encode_status(1, 0, pk.le(166, 4)), "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"),
        (pk.encode_status(1), "FF FF FD 00 01 04 00 55 00 A1 0C"),
    ],
)
def test_packets_match_the_manual(built: bytes, expected: str) -> None:
    assert built == h(expected)


def test_status_packet_of_a_ping_decodes_model_and_firmware() -> None:
    reply = pk.decode(h("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"))
    assert reply.is_status and reply.device_id == 1 and reply.error == 0
    assert pk.from_le(reply.params[:2]) == 1030 and reply.params[2] == 0x26


def test_stuffing_inserts_fd_after_the_header_pattern_and_round_trips() -> None:
    data = h("FF FF FD 01")
    packet = pk.write(1, 116, data)
    assert h("FF FF FD FD 01") in packet[7:]
    assert pk.decode(packet).params == pk.le(116, 2) + data


def test_error_byte_is_decoded() -> None:
    status = pk.decode(pk.encode_status(3, 0x80 | 0x06))
    assert status.alert and status.error_number == 6
    assert status.error_text() == "data limit error, hardware alert"
    assert pk.describe_error(0x07) == "access error"
    assert pk.describe_error(0) == ""


def test_a_flipped_byte_fails_the_crc() -> None:
    packet = bytearray(pk.read(1, 132, 4))
    packet[9] ^= 0x01
    with pytest.raises(pk.CrcMismatch):
        pk.decode(bytes(packet))


def test_random_packets_round_trip_through_the_reader_in_random_chunks() -> None:
    rng = random.Random(5)
    sent = []
    stream = b""
    for _ in range(200):
        params = bytes(rng.choice((0xFF, 0xFD, 0x00, rng.randrange(256))) for _ in range(12))
        device_id = rng.randrange(0, 253)
        error = rng.choice((0, 0x80, 0x06))
        sent.append((device_id, error, params))
        stream += pk.encode_status(device_id, error, params)
    reader = PacketReader()
    got = []
    position = 0
    while position < len(stream):
        size = rng.randrange(1, 40)
        got.extend(reader.feed(stream[position : position + size]))
        position += size
    assert [(p.device_id, p.error, p.params) for p in got if isinstance(p, pk.Packet)] == sent
    assert reader.discarded == 0


def test_reader_resynchronises_after_garbage_and_a_broken_packet() -> None:
    good = pk.encode_status(2, 0, b"\x01\x02")
    broken = bytearray(pk.encode_status(1, 0, b"\x03\x04"))
    broken[-1] ^= 0xFF
    reader = PacketReader()
    items = reader.feed(b"\x00\xff\xff\xfd\x13" + bytes(broken) + b"\xaa" + good)
    packets = [item for item in items if isinstance(item, pk.Packet)]
    errors = [item for item in items if isinstance(item, pk.CrcMismatch)]
    assert [p.device_id for p in packets] == [2]
    assert len(errors) == 1
    assert reader.pending == 0


def test_sync_write_needs_one_length() -> None:
    with pytest.raises(ValueError, match="one length"):
        pk.sync_write(116, {1: b"\x00\x00", 2: b"\x00"})
