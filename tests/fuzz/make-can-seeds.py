#!/usr/bin/env python3
"""Writes the seed corpus of the can fuzz target (corpus/can/) from valid frames of the hand's
protocol (docs/can-protocol.md), in the target's input format (can_fuzzer.cpp): a bus-mode byte,
then steps of one operation byte and, for frame operations, flags, identifier (2 bytes,
little-endian), length and data."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "can")

# operations (can_fuzzer.cpp: op % 12)
HOST, INJECT, HAND, READ, WRITE, WAIT, START, RECOVER, CYCLE = 0, 3, 4, 6, 7, 8, 9, 10, 11
FD, BRS, ERROR = 1, 2, 4


def frame(op, ident, data, flags=0):
    return bytes([op, flags]) + struct.pack("<H", ident) + bytes([len(data)]) + bytes(data)


def status(mode=1, fault=0, bus=0, timeout_ms=20, rate=1000):
    return bytes([mode, fault, 1, bus]) + struct.pack("<HH", timeout_ms, rate)


def state_fd(finger, seq, mode=1):
    q = struct.pack("<hhh", 1000, 2000, 1500)
    dq = struct.pack("<hhh", 10, -10, 0)
    tau = struct.pack("<hhh", 50, -50, 5)
    return finger, struct.pack("<I", seq) + bytes([mode, 0]) + q + dq + tau


def fd_session():
    out = bytes([0])  # FD
    out += frame(INJECT, 0x700, status())
    for f in range(5):
        ident, data = state_fd(f, 1)
        out += frame(INJECT, 0x200 + ident, data, FD | BRS)
    out += bytes([START])
    for seq in range(2, 4):
        for f in range(5):
            ident, data = state_fd(f, seq)
            out += frame(HOST, 0x200 + ident, data, FD | BRS)
        out += bytes([READ, WRITE, 100, WAIT])
    out += frame(HOST, 0x010, [1, 0xFF, 0, 0, 7, 0, 0, 0])  # hand fault: command watchdog
    out += bytes([RECOVER, 1])
    return out


def classic_session():
    out = bytes([1])  # classic
    out += frame(INJECT, 0x700, status(bus=1, rate=200, timeout_ms=60))
    for f in range(5):
        for part in range(3):
            data = struct.pack("<hhhH", 100 * part, 200, -300, 1)
            out += frame(INJECT, 0x300 + 4 * f + part, data)
    out += bytes([START, READ, WRITE, 128, WAIT])
    return out


def emulator_session():
    out = bytes([0])
    out += frame(HAND, 0x040, [1, 0, 0, 0, 1, 0, 0, 0])  # control: enable, token 1
    cmd = struct.pack("<I", 5) + bytes([1, 5, 0, 0]) + struct.pack("<15h", *range(-7, 8))
    out += frame(HAND, 0x100, cmd + bytes(48 - len(cmd)), FD | BRS)
    out += bytes([CYCLE, 10])
    out += frame(HAND, 0x040, [3, 0, 0, 0, 2, 0, 0, 0])  # control: clear
    out += frame(HAND, 0x000, [0, 0, 0, 0, 1, 0, 0, 0])  # emergency stop from the host
    return out


def emulator_classic_session():
    out = bytes([1])
    out += frame(HAND, 0x040, [1, 0, 0, 0, 9, 0, 0, 0])
    for f in range(5):
        out += frame(HAND, 0x110 + f, list(struct.pack("<hhh", 100, -100, 50)) + [3, 1])
    out += bytes([CYCLE, 50])
    return out


def bus_errors():
    out = bytes([0])
    out += frame(HOST, 0x004, [0, 0x0C, 0, 0, 0, 0, 96, 0], ERROR)  # controller: warning
    out += frame(HOST, 0x004, [0, 0x30, 0, 0, 0, 0, 128, 0], ERROR)  # error passive
    out += frame(HOST, 0x040 | 0x200, [0, 0, 0, 0, 0, 0, 255, 0], ERROR)  # bus-off, counters
    out += frame(HOST, 0x100, [0] * 8, ERROR)  # restarted
    out += frame(HOST, 0x000, [1, 1, 0, 0, 3, 0, 0, 0])  # emergency stop from the hand
    return out


SEEDS = {
    "fd-session": fd_session(),
    "classic-session": classic_session(),
    "emulator-fd": emulator_session(),
    "emulator-classic": emulator_classic_session(),
    "bus-errors": bus_errors(),
}

os.makedirs(OUT, exist_ok=True)
for name, data in SEEDS.items():
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)
