#!/usr/bin/env python3
"""The bus load table of docs/can.md ("Bus load"), computed from the DBC's frame
lengths (hal/dbc/*.dbc, which hal_dbc_* check against the C++ codecs), and
compared with the table in the document (Python 3 standard library only).

  bus_load.py --dbc A.dbc --dbc B.dbc [--doc docs/can.md]
      prints the table; with --doc, exit 1 when the document's table (between
      <!-- bus-load: begin --> and <!-- bus-load: end -->) is another.

A frame's length is its worst case on the wire, every stuff bit it can have:
classic base format (11-bit id) with n data bytes: 34 + 8n bits from SOF to
the CRC, at most floor((33 + 8n) / 4) stuff bits in them, and 13 bits after
(CRC delimiter, ACK slot and delimiter, 7 EOF, 3 intermission); n = 8: 135
bits. CAN FD base format without bit rate switch (the camera's FD frame sets
no BRS, so every bit is at the nominal rate): 22 + 8n bits from SOF to the
data's end with at most floor((21 + 8n) / 4) stuff bits, the stuff count (4)
and CRC (17 bits for n <= 16, else 21) with a fixed stuff bit before them and
after every 4 of their bits, then the same 13; n = 32: 392 bits.
"""
import argparse
import math
import re
import sys

BO_RE = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)')
BEGIN = '<!-- bus-load: begin -->'
END = '<!-- bus-load: end -->'
PERIOD_MS = 20        # SYNC period tau
HEARTBEAT_MS = 50     # every node's producer heartbeat time


def classic_bits(n):
    stuffed = 34 + 8 * n
    return stuffed + (stuffed - 1) // 4 + 13


def fd_bits(n):
    stuffed = 22 + 8 * n
    crc = 17 if n <= 16 else 21
    fixed = math.ceil((4 + crc) / 4)
    return stuffed + (stuffed - 1) // 4 + 4 + crc + fixed + 13


def read_lengths(paths):
    lengths = {}
    for p in paths:
        with open(p, encoding='utf-8') as f:
            for line in f:
                m = BO_RE.match(line)
                if m:
                    lengths[m.group(2)] = int(m.group(3))
    return lengths


def table(lengths):
    def bits(name, fd=False):
        return fd_bits(lengths[name]) if fd else classic_bits(lengths[name])

    drives = ['DriveSetpoint%d' % j for j in range(1, 7)] + ['DriveFeedback%d' % j for j in range(1, 7)]
    base = bits('SYNC') + sum(bits(m) for m in drives)
    camera = {('Camera', False): sum(bits('CameraPoint%d' % p) for p in range(1, 5)),
              ('Camera', True): bits('CameraFeaturesFd', True),
              ('Camera2', False): sum(bits('Camera2Point%d' % p) for p in range(1, 5)),
              ('Camera2', True): bits('Camera2FeaturesFd', True)}
    heartbeat = bits('Heartbeat_Master')
    rows = ['| cell | frames per 20 ms | bits per 20 ms | cyclic kbit/s | heartbeats per 50 ms, kbit/s | '
            'total kbit/s | of 1 Mbit/s | of 500 kbit/s |',
            '|---|---|---|---|---|---|---|---|']
    for cameras in (1, 2):
        for fd in (False, True):
            names = ['Camera', 'Camera2'][:cameras]
            cyclic = base + sum(camera[(c, fd)] for c in names)
            frames = 1 + len(drives) + cameras * (1 if fd else 4)
            # Six drives, the cameras, the master and the simulator's world node.
            nodes = 6 + cameras + 1 + 1
            cyclic_kbit = cyclic / PERIOD_MS  # bits per ms = kbit/s
            hb_kbit = nodes * heartbeat / HEARTBEAT_MS
            total = cyclic_kbit + hb_kbit
            label = ('one camera' if cameras == 1 else 'two cameras') + (', FD frame' if fd else ', classic')
            rows.append('| %s | %d | %d | %.1f | %d x %d bits: %.1f | %.1f | %.1f %% | %.1f %% |' %
                        (label, frames, cyclic, cyclic_kbit, nodes, heartbeat, hb_kbit, total, total / 10,
                         total / 5))
    return '\n'.join(rows) + '\n'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--dbc', action='append', required=True)
    ap.add_argument('--doc')
    a = ap.parse_args()
    t = table(read_lengths(a.dbc))
    if a.doc is None:
        sys.stdout.write(t)
        return 0
    with open(a.doc, encoding='utf-8') as f:
        doc = f.read()
    if BEGIN not in doc or END not in doc:
        print('%s: no %s ... %s' % (a.doc, BEGIN, END))
        return 1
    shown = doc.split(BEGIN, 1)[1].split(END, 1)[0].strip('\n') + '\n'
    if shown != t:
        print('%s shows another bus load table; the DBC gives:\n%s' % (a.doc, t))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
