#!/usr/bin/python3
"""An allocatee written from the DroneCAN specification with python-can, independent of the
project's C++ core: it checks hil-can dna on the wire (IDs, tail bytes, the multi-frame
transfer CRC with the Allocation signature, the staged unique ID).

  python_allocatee.py IFACE UNIQUE_ID_HEX32 PREFERRED TIMEOUT_S

Prints "allocated N" and exits 0, or "timeout" and exits 1. Rules of the DSDL definition of
uavcan.protocol.dynamic_node_id.Allocation: random 600..1000 ms request period, 0..400 ms
follow-up delay, any Allocation restarts the request timer and cancels a pending follow-up.
"""
import random
import sys
import time

import can

SIGNATURE = 0x0B2A812620A11D40
PRIORITY = 30


def crc16(data, crc=0xFFFF):
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def transfer_crc(payload):
    return crc16(payload, crc16(SIGNATURE.to_bytes(8, "little")))


class Reassembly:
    """Allocation messages from any source: single frames, or multi-frame with the CRC."""

    def __init__(self):
        self.sessions = {}

    def feed(self, msg):
        if not msg.is_extended_id or msg.is_remote_frame or len(msg.data) < 1:
            return None
        ident = msg.arbitration_id
        if ident & 0x80:  # service
            return None
        source = ident & 0x7F
        type_id = (ident >> 8) & (0x3 if source == 0 else 0xFFFF)
        if type_id != 1:
            return None
        data = bytes(msg.data)
        tail = data[-1]
        start, end, toggle, tid = tail & 0x80, tail & 0x40, (tail >> 5) & 1, tail & 0x1F
        if start and end:
            return source, data[:-1]
        if source == 0:
            return None  # anonymous transfers are single-frame
        if start:
            self.sessions[source] = {"crc": data[0] | data[1] << 8, "buf": bytearray(data[2:-1]),
                                     "toggle": 1, "tid": tid}
            return None
        s = self.sessions.get(source)
        if s is None or s["tid"] != tid or s["toggle"] != toggle:
            self.sessions.pop(source, None)
            return None
        s["buf"] += data[:-1]
        s["toggle"] ^= 1
        if not end:
            return None
        del self.sessions[source]
        payload = bytes(s["buf"])
        if transfer_crc(payload) != s["crc"]:
            print(f"bad CRC from {source}", file=sys.stderr)
            return None
        return source, payload


def main():
    iface, uid, preferred, timeout = sys.argv[1], bytes.fromhex(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
    assert len(uid) == 16
    bus = can.interface.Bus(channel=iface, interface="socketcan")
    rx = Reassembly()
    tid = 0
    now = time.monotonic
    request_at = now() + random.uniform(0.6, 1.0)
    followup_at, offset = None, 0
    end = now() + timeout

    def send(first, part):
        nonlocal tid
        payload = bytes([(preferred << 1) | (1 if first else 0)]) + part
        discriminator = random.getrandbits(14)
        ident = PRIORITY << 24 | discriminator << 10 | 1 << 8
        bus.send(can.Message(arbitration_id=ident, is_extended_id=True,
                             data=payload + bytes([0xC0 | tid])))
        tid = (tid + 1) % 32

    while now() < end:
        if followup_at is not None and now() >= followup_at:
            followup_at = None
            send(False, uid[offset:offset + 6])
        if now() >= request_at:
            request_at = now() + random.uniform(0.6, 1.0)
            send(True, uid[:6])
        msg = bus.recv(0.005)
        if msg is None:
            continue
        got = rx.feed(msg)
        if got is None:
            continue
        source, payload = got
        request_at = now() + random.uniform(0.6, 1.0)  # any Allocation restarts the timer
        followup_at = None
        if source == 0:
            continue  # another allocatee
        node_id, part = payload[0] >> 1, payload[1:]
        if not part or uid[:len(part)] != part:
            continue
        if len(part) == 16:
            if node_id != 0:
                print(f"allocated {node_id}", flush=True)
                bus.shutdown()
                return 0
            continue
        offset = len(part)
        followup_at = now() + random.uniform(0.0, 0.4)
    print("timeout", flush=True)
    bus.shutdown()
    return 1


if __name__ == "__main__":
    sys.exit(main())
