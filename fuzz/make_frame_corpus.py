#!/usr/bin/env python3
"""Writes fuzz/corpus/frame/*.bin: frames of docs/protocol.md, encoded here in Python from the
document alone (not from the C++), so that tests/test_protocol.cpp can check that the two
readings of the document agree.  Run from the repository's root: python3 fuzz/make_frame_corpus.py

A frame on the wire: COBS(ctrl | seq | ack | payload | crc_hi | crc_lo) 0x00, ctrl = kind << 5 |
payload length; seq is a data frame's sequence number or a reset's session number, else 0; crc = CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no xorout)
of ctrl … payload."""
import os
import struct

DATA, DATAGRAM, ACK, NAK, RESET = 1, 2, 3, 4, 5


def crc16(data):
    c = 0xFFFF
    for b in data:
        c ^= b << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) if c & 0x8000 else c << 1
            c &= 0xFFFF
    return c


def cobs(raw):
    out, block = bytearray(), bytearray()
    for b in raw:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
    return bytes(out + bytes([len(block) + 1]) + block)


def frame(kind, seq, ack, payload=b''):
    assert len(payload) <= 31
    raw = bytes([kind << 5 | len(payload), seq if kind in (DATA, RESET) else 0, ack]) + bytes(payload)
    return cobs(raw + struct.pack('>H', crc16(raw))) + b'\x00'


assert crc16(b'123456789') == 0x29B1  # the variant's published check value

frames = {
    # set_beta: five speed bytes and the extruder's running total (uint16, little-endian: 931 steps)
    'set_beta': frame(DATA, 1, 0, bytes([0x10, 128, 128, 0, 255, 129]) + struct.pack('<H', 931)),
    # an ack, a nak, the bridge's announcement of its start (reset 0), a host's reset number 7
    'acks': frame(ACK, 0, 5) + frame(NAK, 0, 6) + frame(RESET, 0, 0) + frame(RESET, 7, 0),
    # configure: mode 0, acceleration 10, regulation and timeout on, watchdog 200 ms
    'configure': frame(DATA, 2, 0, bytes([0x12, 0, 10, 3]) + struct.pack('<H', 200)),
    # encoders: time 16 ms, applied 1, counts 0, -1, 0, 1, -32768
    'encoders': frame(DATAGRAM, 0, 2, bytes([0x90]) + struct.pack('<HH5h', 16, 1, 0, -1, 0, 1, -32768)),
    # hello (protocol 4), and identify: protocol 4, firmware 0.1.0, boards 0b111, watchdog 200
    'hello_identify': frame(DATA, 0, 0, bytes([0x01, 4])) +
                      frame(DATA, 0, 1, bytes([0x81, 4, 0, 1, 0, 7]) + struct.pack('<H', 200)),
    # status: batteries 12.6/12.5/12.4 V, currents 0.1 … 0.5 A, flags 0, bad frames 0, 1 command
    'status': frame(DATA, 3, 1, bytes([0x91, 126, 125, 124, 1, 2, 3, 4, 5]) + struct.pack('<HHI', 0, 0, 1)),
}
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'corpus', 'frame')
for name, data in frames.items():
    with open(os.path.join(here, name + '.bin'), 'wb') as f:
        f.write(data)
