#!/usr/bin/env python3
"""Checks that hal/dbc/*.dbc and the C++ codecs of hal/ agree (Python 3 standard
library only: a small DBC reader plus a candump log reader).

  dbc_check.py structure --dbc A.dbc [--dbc B.dbc]
      static checks: every message has a comment, little-endian signals that fit
      the DLC without overlapping, GenMsgCycleTime 20 ms for the cyclic messages.
  dbc_check.py cpp-to-dbc --golden EXE --dbc ... --workdir DIR [--seed N --rounds R]
      EXE encodes seeded random values with the C++ codecs; every frame is decoded
      here with the DBC and must give the C++ values within half a resolution
      step (round to nearest; so integer and flag signals must match exactly), with exactly the DBC's signal set.
  dbc_check.py dbc-to-cpp --golden EXE --dbc ... --workdir DIR [--seed N --rounds R]
      frames are encoded here from the DBC with random values in [min, max] (or
      from the VAL_ table); EXE decodes them with the C++ codecs and compares.
Exit status 0 when everything agrees.
"""
import argparse
import os
import random
import re
import subprocess
import sys

SG_RE = re.compile(
    r'^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"\s*(.*)$')
BO_RE = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)')
CM_BO_RE = re.compile(r'^CM_\s+BO_\s+(\d+)\s+"')
BA_RE = re.compile(r'^BA_\s+"(\w+)"\s+BO_\s+(\d+)\s+(\S+?)\s*;')
VAL_RE = re.compile(r'^VAL_\s+(\d+)\s+(\w+)\s+(.*);')
LOG_RE = re.compile(r'^\((\d+)\.(\d{6}|\d{9})\)\s+(\S+)\s+([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#(.*?)(\s+[TR])?$')
FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)
# Cyclic messages (one per SYNC period) by name pattern.
CYCLIC_20MS = re.compile(r'^(SYNC|DriveSetpoint\d|DriveFeedback\d|Camera2?Point\d|Camera2?FeaturesFd)$')


class Signal:
    def __init__(self, m):
        self.name = m.group(1)
        self.start = int(m.group(2))
        self.length = int(m.group(3))
        self.little_endian = m.group(4) == '1'
        self.signed = m.group(5) == '-'
        self.factor = float(m.group(6))
        self.offset = float(m.group(7))
        self.minimum = float(m.group(8))
        self.maximum = float(m.group(9))
        self.unit = m.group(10)
        self.values = {}

    def decode(self, payload):
        raw = (int.from_bytes(payload, 'little') >> self.start) & ((1 << self.length) - 1)
        if self.signed and raw & (1 << (self.length - 1)):
            raw -= 1 << self.length
        return raw * self.factor + self.offset

    def raw_range(self):
        lo = round((self.minimum - self.offset) / self.factor)
        hi = round((self.maximum - self.offset) / self.factor)
        return lo, hi

    def encode_raw(self, raw):
        if raw < 0:
            raw += 1 << self.length
        assert 0 <= raw < (1 << self.length), (self.name, raw)
        return raw << self.start


class Message:
    def __init__(self, frame_id, name, dlc, sender):
        self.frame_id = frame_id
        self.name = name
        self.dlc = dlc
        self.sender = sender
        self.signals = []
        self.comment = False
        self.attributes = {}

    @property
    def fd(self):
        return self.attributes.get('VFrameFormat') in ('14', '15')


def read_dbc(path):
    messages = {}
    current = None
    with open(path, encoding='utf-8') as f:
        for line in f:
            line = line.rstrip('\n')
            m = BO_RE.match(line)
            if m:
                current = Message(int(m.group(1)), m.group(2), int(m.group(3)), m.group(4))
                if current.frame_id in messages:
                    raise SystemExit(f'{path}: duplicate message id {current.frame_id}')
                messages[current.frame_id] = current
                continue
            m = SG_RE.match(line)
            if m:
                if current is None:
                    raise SystemExit(f'{path}: SG_ outside BO_: {line}')
                current.signals.append(Signal(m))
                continue
            if line.strip() == '':
                current = None
            m = CM_BO_RE.match(line)
            if m and int(m.group(1)) in messages:
                messages[int(m.group(1))].comment = True
            m = BA_RE.match(line)
            if m and int(m.group(2)) in messages:
                messages[int(m.group(2))].attributes[m.group(1)] = m.group(3)
            m = VAL_RE.match(line)
            if m and int(m.group(1)) in messages:
                sig = [s for s in messages[int(m.group(1))].signals if s.name == m.group(2)]
                pairs = re.findall(r'(\d+)\s+"([^"]*)"', m.group(3))
                sig[0].values = {int(k): v for k, v in pairs}
    return messages


def read_dbcs(paths):
    classic, fd = {}, {}
    for p in paths:
        for mid, msg in read_dbc(p).items():
            (fd if msg.fd else classic)[mid] = msg
    return classic, fd


def parse_log(path):
    """candump log -> list of (is_fd, id, payload bytes)."""
    frames = []
    with open(path, encoding='ascii') as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip('\n')
            if not line.startswith('('):
                continue
            m = LOG_RE.match(line)
            if not m:
                raise SystemExit(f'{path}:{number}: malformed line {line!r}')
            ident = int(m.group(4), 16)
            rest = m.group(5)
            is_fd = rest.startswith('#')
            data = rest[2:] if is_fd else rest
            if data.startswith('R'):
                raise SystemExit(f'{path}:{number}: remote frame in a golden log')
            frames.append((is_fd, ident, bytes.fromhex(data.replace('.', ''))))
    return frames


def read_values(path):
    values = {}
    with open(path, encoding='ascii') as f:
        for line in f:
            index, message, signal, value = line.split()
            entry = values.setdefault(int(index), [message, {}])
            if entry[0] != message:
                raise SystemExit(f'{path}: frame {index} names two messages')
            entry[1][signal] = float(value)
    return values


def check_structure(messages):
    errors = []
    for msg in messages:
        if not msg.comment:
            errors.append(f'{msg.name}: no CM_ comment')
        if msg.fd and msg.dlc not in FD_LENGTHS:
            errors.append(f'{msg.name}: FD length {msg.dlc} is not a CAN FD length')
        if not msg.fd and msg.dlc > 8:
            errors.append(f'{msg.name}: classic DLC {msg.dlc} > 8')
        used = 0
        for s in msg.signals:
            if not s.little_endian:
                errors.append(f'{msg.name}.{s.name}: not little-endian (@1)')
            if s.start + s.length > 8 * msg.dlc:
                errors.append(f'{msg.name}.{s.name}: bits {s.start}..{s.start + s.length - 1} beyond DLC {msg.dlc}')
            bits = ((1 << s.length) - 1) << s.start
            if used & bits:
                errors.append(f'{msg.name}.{s.name}: overlaps another signal')
            used |= bits
            lo, hi = s.raw_range()
            rmin, rmax = (-(1 << (s.length - 1)), (1 << (s.length - 1)) - 1) if s.signed else (0, (1 << s.length) - 1)
            if lo < rmin or hi > rmax:
                errors.append(f'{msg.name}.{s.name}: [min|max] not representable in {s.length} bits')
        cycle = msg.attributes.get('GenMsgCycleTime')
        if CYCLIC_20MS.match(msg.name) and cycle != '20':
            errors.append(f'{msg.name}: cyclic message without GenMsgCycleTime 20 (has {cycle})')
    return errors


def golden_command(args):
    runner = [part for part in args.emulator.split(',') if part]
    return runner + [args.golden]


def lookup(classic, fd, is_fd, ident):
    return (fd if is_fd else classic).get(ident)


def cpp_to_dbc(args, classic, fd):
    log = os.path.join(args.workdir, 'cpp_golden.log')
    values_path = os.path.join(args.workdir, 'cpp_golden.values')
    subprocess.run(golden_command(args) + ['encode', str(args.seed), str(args.rounds), log, values_path], check=True)
    frames = parse_log(log)
    values = read_values(values_path)
    if len(frames) != len(values):
        return [f'{len(frames)} frames but values for {len(values)}']
    errors = []
    seen = set()
    compared = 0
    for index, (is_fd, ident, payload) in enumerate(frames):
        msg = lookup(classic, fd, is_fd, ident)
        name, expected = values[index]
        if msg is None:
            errors.append(f'frame {index} ({name}): id 0x{ident:03X} fd={is_fd} not in the DBC')
            continue
        seen.add(msg.name)
        if msg.name != name:
            errors.append(f'frame {index}: DBC calls 0x{ident:03X} {msg.name}, C++ {name}')
            continue
        if len(payload) != msg.dlc:
            errors.append(f'frame {index} ({name}): {len(payload)} bytes, DBC says {msg.dlc}')
            continue
        names = {s.name for s in msg.signals}
        if names != set(expected):
            errors.append(f'{name}: DBC signals {sorted(names)} != C++ signals {sorted(expected)}')
            continue
        for s in msg.signals:
            got = s.decode(payload)
            want = expected[s.name]
            # Round-to-nearest quantisation: at most half a step; integer signals exact.
            if abs(got - want) > 0.5 * s.factor * (1 + 1e-9) + 1e-12 * abs(want):
                errors.append(f'frame {index} {name}.{s.name}: DBC decodes {got!r}, C++ encoded {want!r}')
            if not (s.minimum - s.factor <= got <= s.maximum + s.factor):
                errors.append(f'frame {index} {name}.{s.name}: {got!r} outside DBC range [{s.minimum}, {s.maximum}]')
            compared += 1
    missing = sorted({m.name for m in list(classic.values()) + list(fd.values())} - seen)
    if missing:
        errors.append(f'DBC messages the C++ side never produced: {missing}')
    print(f'cpp-to-dbc: {len(frames)} frames, {compared} signals compared, {len(errors)} errors')
    return errors


def dbc_to_cpp(args, classic, fd):
    rng = random.Random(args.seed)
    log = os.path.join(args.workdir, 'dbc_golden.log')
    values_path = os.path.join(args.workdir, 'dbc_golden.values')
    index = 0
    stamp = 1700000000 * 10**6
    with open(log, 'w', encoding='ascii') as lf, open(values_path, 'w', encoding='ascii') as vf:
        for _ in range(args.rounds):
            for is_fd, table in ((False, classic), (True, fd)):
                for msg in table.values():
                    word = 0
                    for s in msg.signals:
                        if s.values:
                            raw = rng.choice(sorted(s.values))
                        else:
                            lo, hi = s.raw_range()
                            pick = rng.randrange(8)
                            raw = lo if pick == 0 else hi if pick == 1 else rng.randint(lo, hi)
                        word |= s.encode_raw(raw)
                        vf.write(f'{index} {msg.name} {s.name} {raw * s.factor + s.offset!r}\n')
                    data = word.to_bytes(msg.dlc, 'little').hex().upper()
                    stamp += 250
                    text = f'{msg.frame_id:03X}##0{data}' if is_fd else f'{msg.frame_id:03X}#{data}'
                    lf.write(f'({stamp // 10**6:010d}.{stamp % 10**6:06d}) vcan0 {text}\n')
                    index += 1
    result = subprocess.run(golden_command(args) + ['decode', log, values_path])
    return [] if result.returncode == 0 else [f'C++ decoder disagrees with the DBC (exit {result.returncode})']


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('mode', choices=['structure', 'cpp-to-dbc', 'dbc-to-cpp'])
    ap.add_argument('--dbc', action='append', required=True)
    ap.add_argument('--golden')
    ap.add_argument('--emulator', default='', help='comma-separated command that runs --golden (cross builds)')
    ap.add_argument('--workdir', default='.')
    ap.add_argument('--seed', type=int, default=20240601)
    ap.add_argument('--rounds', type=int, default=60)
    args = ap.parse_args()
    classic, fd = read_dbcs(args.dbc)
    if not classic:
        print('no messages read from the DBC files', file=sys.stderr)
        return 1
    errors = check_structure(list(classic.values()) + list(fd.values()))
    if args.mode != 'structure' and not errors:
        if not args.golden:
            ap.error('--golden is required for this mode')
        os.makedirs(args.workdir, exist_ok=True)
        errors += (cpp_to_dbc if args.mode == 'cpp-to-dbc' else dbc_to_cpp)(args, classic, fd)
    for e in errors[:50]:
        print('error:', e, file=sys.stderr)
    if args.mode == 'structure':
        print(f'structure: {len(classic)} classic + {len(fd)} FD messages, {len(errors)} errors')
    return 1 if errors else 0


if __name__ == '__main__':
    sys.exit(main())
