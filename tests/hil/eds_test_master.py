#!/usr/bin/env python3
"""An independent CANopen test master, written from the EDS file and CiA 301/402
only (not from the project's master), against a simulated drive on SocketCAN.

Usage: eds_test_master.py --iface vcan0 --eds hal/eds/ilc_servo_drive.eds --node 1

It reads the drive's EDS with configparser and then, on the bus (python-can):
  1. NMT reset node, waits for the boot-up message;
  2. SDO upload of 0x1000 (device type) and 0x1018:1..4 (identity), compared
     with the EDS ([1000] DefaultValue, [DeviceInfo], $NODEID for the serial);
     the device name 0x1008 by a segmented upload; 0x1019 (whether SYNC has a counter);
  3. a remap while the PDO is valid must be refused (abort 0x08000022), then the
     CiA 301 remapping: RPDO1 = controlword 0x6040 + target velocity 0x60FF,
     TPDO1 = statusword 0x6041 + position actual 0x6064, TPDO2 = velocity actual
     0x606C (each object's size from its EDS DataType, each checked PDOMapping=1);
  4. mode 0x6060 = 9 (cyclic synchronous velocity), read back in 0x6061;
  5. NMT start, then the CiA 402 enable sequence through the RPDO, one command a
     SYNC: shutdown (6), switch on (7), enable operation (15), each checked in the
     statusword of TPDO1 (CiA 402 state patterns);
  6. velocity set-points in the units the EDS names for 0x60FF and 0x6064: RPDO
     before each SYNC, the drive's velocity actual (TPDO2) equal to the
     set-point from the next SYNC on, its position rising by velocity x period
     per SYNC; then halt (bit 8): velocity 0;
  7. quick stop by the option code the EDS lists (0x605A = 5: slow down on the
     profile deceleration 0x6084 and stay in Quick stop active): the velocity
     actual falls by 0x6084 x the interpolation period 0x60C2 per SYNC to 0,
     statusword Quick stop active; enable operation leads back; the error
     history 0x1003 is empty (no EMCY was sent);
  8. NMT enter pre-operational.
Prints a line per step; exits 0 when every check held, 1 otherwise.
"""
import argparse
import configparser
import struct
import sys
import time

import can

TYPES = {0x0001: (1, False), 0x0002: (1, True), 0x0003: (2, True), 0x0004: (4, True), 0x0005: (1, False),
         0x0006: (2, False), 0x0007: (4, False), 0x0010: (3, True)}
ABORTS = {0x05030000: "toggle bit not alternated", 0x05040000: "SDO protocol timed out",
          0x05040001: "command specifier not valid", 0x06010002: "write to a read-only object",
          0x06020000: "object does not exist", 0x06040041: "object cannot be mapped",
          0x06040042: "PDO length exceeded", 0x06070010: "length mismatch", 0x06090011: "sub-index does not exist",
          0x06090030: "value range exceeded", 0x08000022: "not in the present device state"}


class Failed(Exception):
    pass


class Checked(Failed):
    """A failed check, already printed."""


class SdoAbort(Exception):
    def __init__(self, code):
        super().__init__(f"SDO abort 0x{code:08X} ({ABORTS.get(code, 'other')})")
        self.code = code


class Eds:
    def __init__(self, path, node):
        self.p = configparser.ConfigParser(interpolation=None)
        self.p.optionxform = str
        self.p.read(path, encoding="ascii")
        self.node = node

    def section(self, index, sub):
        name = f"{index:04X}"
        if f"{name}sub{sub:X}" in self.p:
            return self.p[f"{name}sub{sub:X}"]
        if sub == 0 and name in self.p:
            return self.p[name]
        raise Failed(f"the EDS has no object 0x{index:04X}:{sub}")

    def size(self, index, sub):
        return TYPES[int(self.section(index, sub)["DataType"], 0)]

    def default(self, index, sub):
        text = self.section(index, sub)["DefaultValue"].strip()
        if text.startswith("$NODEID"):
            rest = text[len("$NODEID"):].lstrip("+").strip()
            return self.node + (int(rest, 0) if rest else 0)
        return int(text, 0)

    def unit(self, index, sub):
        """The unit the EDS's ParameterName gives in parentheses, e.g. (1e-6 rad/s) -> (1e-6, 'rad/s')."""
        name = self.section(index, sub)["ParameterName"]
        if "(" not in name or not name.endswith(")"):
            raise Failed(f"0x{index:04X}:{sub} '{name}' names no unit")
        scale, _, what = name[name.rindex("(") + 1:-1].partition(" ")
        return float(scale), what

    def mapping_entry(self, index, sub, direction):
        s = self.section(index, sub)
        if s.get("PDOMapping", "0").strip() != "1":
            raise Failed(f"0x{index:04X}:{sub} is not PDO-mappable in the EDS")
        if direction == "rx" and s["AccessType"] not in ("rw", "wo"):
            raise Failed(f"0x{index:04X}:{sub} is not writable: no RPDO can carry it")
        size, _ = self.size(index, sub)
        return index << 16 | sub << 8 | (8 * size)


class Master:
    def __init__(self, bus, node, eds):
        self.bus, self.node, self.eds = bus, node, eds
        self.sync_counter = 0
        self.counter_max = 0

    def recv(self, want, timeout=2.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            m = self.bus.recv(max(0.0, end - time.monotonic()))
            if m is not None and not m.is_error_frame and not m.is_extended_id and want(m):
                return m
        return None

    def send(self, cob, data):
        self.bus.send(can.Message(arbitration_id=cob, data=bytes(data), is_extended_id=False))

    def nmt(self, command):
        self.send(0x000, [command, self.node])

    # ---- SDO (CiA 301): expedited download, expedited and segmented upload
    def sdo(self, request):
        self.send(0x600 + self.node, request)
        m = self.recv(lambda m: m.arbitration_id == 0x580 + self.node and len(m.data) == 8)
        if m is None:
            raise Failed("no SDO response")
        if m.data[0] == 0x80:
            raise SdoAbort(struct.unpack_from("<I", m.data, 4)[0])
        return bytes(m.data)

    def upload(self, index, sub):
        r = self.sdo([0x40, index & 0xFF, index >> 8, sub, 0, 0, 0, 0])
        if r[0] >> 5 != 2 or struct.unpack_from("<H", r, 1)[0] != index or r[3] != sub:
            raise Failed(f"unexpected upload response {r.hex()}")
        if r[0] & 0x02:  # expedited
            n = 4 - ((r[0] >> 2) & 3) if r[0] & 0x01 else 4
            return r[4:4 + n]
        size = struct.unpack_from("<I", r, 4)[0]
        data, toggle = b"", 0
        while True:
            s = self.sdo([0x60 | toggle, 0, 0, 0, 0, 0, 0, 0])
            if s[0] >> 5 != 0 or (s[0] & 0x10) != toggle:
                raise Failed(f"bad upload segment {s.hex()}")
            data += s[1:8 - ((s[0] >> 1) & 7)]
            toggle ^= 0x10
            if s[0] & 0x01:
                break
        if len(data) != size:
            raise Failed(f"segmented upload of {len(data)} bytes, {size} announced")
        return data

    def upload_int(self, index, sub):
        size, signed = self.eds.size(index, sub)
        raw = self.upload(index, sub)
        if len(raw) != size:
            raise Failed(f"0x{index:04X}:{sub}: {len(raw)} bytes, the EDS type has {size}")
        return int.from_bytes(raw, "little", signed=signed)

    def download(self, index, sub, value):
        size, signed = self.eds.size(index, sub)
        data = value.to_bytes(size, "little", signed=signed)
        r = self.sdo([0x23 | ((4 - size) << 2), index & 0xFF, index >> 8, sub, *data, *([0] * (4 - size))])
        if r[0] != 0x60 or struct.unpack_from("<H", r, 1)[0] != index or r[3] != sub:
            raise Failed(f"unexpected download response {r.hex()}")

    def remap(self, comm, mapping, entries):
        cob = self.upload_int(comm, 1) & 0x7FF
        self.download(comm, 1, 0x80000000 | cob)  # not valid while it is remapped
        self.download(mapping, 0, 0)
        for i, e in enumerate(entries, 1):
            self.download(mapping, i, e)
        self.download(mapping, 0, len(entries))
        self.download(comm, 1, cob)
        return cob

    # ---- the cycle
    def sync(self):
        if self.counter_max:
            self.sync_counter = self.sync_counter % self.counter_max + 1
            self.send(0x080, [self.sync_counter])
        else:
            self.send(0x080, [])

    def cycle(self, controlword, velocity, tpdo1, tpdo2):
        """RPDO (set-point for the next SYNC), SYNC, then the TPDOs of that SYNC."""
        self.send(0x200 + self.node, struct.pack("<Hi", controlword, velocity))
        self.sync()
        got = {}
        while len(got) < 2:
            m = self.recv(lambda m: m.arbitration_id in (tpdo1, tpdo2), timeout=2.0)
            if m is None:
                raise Failed(f"TPDOs of SYNC {self.sync_counter} missing: {sorted(got)}")
            got[m.arbitration_id] = bytes(m.data)
        status, position = struct.unpack("<Hi", got[tpdo1])
        (velocity_actual,) = struct.unpack("<i", got[tpdo2])
        return status, position, velocity_actual


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        raise Checked(what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--eds", required=True)
    ap.add_argument("--node", type=lambda s: int(s, 0), default=1)
    args = ap.parse_args()
    eds = Eds(args.eds, args.node)
    bus = can.Bus(interface="socketcan", channel=args.iface, receive_own_messages=False)
    m = Master(bus, args.node, eds)
    try:
        m.nmt(129)  # reset node
        boot = m.recv(lambda f: f.arbitration_id == 0x700 + args.node and list(f.data) == [0], timeout=5.0)
        check(boot is not None, f"node {args.node}: boot-up message after NMT reset node")
        device_type = m.upload_int(0x1000, 0)
        check(device_type == eds.default(0x1000, 0) and device_type & 0xFFFF == 402,
              f"0x1000 device type 0x{device_type:08X}: CiA 402, as the EDS says")
        info = eds.p["DeviceInfo"]
        for sub, key in ((1, "VendorNumber"), (2, "ProductNumber"), (3, "RevisionNumber")):
            v = m.upload_int(0x1018, sub)
            check(v == int(info[key], 0), f"0x1018:{sub} = 0x{v:08X} = [DeviceInfo] {key}")
        check(m.upload_int(0x1018, 4) == eds.default(0x1018, 4), "0x1018:4 serial number as the EDS ($NODEID)")
        name = m.upload(0x1008, 0).decode("ascii")
        check(name == eds.section(0x1008, 0)["DefaultValue"], f"0x1008 (segmented upload): '{name}'")
        m.counter_max = m.upload_int(0x1019, 0)
        check(m.counter_max == 240, f"0x1019 = {m.counter_max}: SYNC carries a counter 1..{m.counter_max}")

        try:
            m.download(0x1600, 0, 0)
            check(False, "a remap of RPDO1 while it is valid is refused")
        except SdoAbort as a:
            check(a.code == 0x08000022, f"a remap of RPDO1 while it is valid is refused: {a}")
        rx = [eds.mapping_entry(0x6040, 0, "rx"), eds.mapping_entry(0x60FF, 0, "rx")]
        rpdo = m.remap(0x1400, 0x1600, rx)
        tpdo1 = m.remap(0x1800, 0x1A00, [eds.mapping_entry(0x6041, 0, "tx"), eds.mapping_entry(0x6064, 0, "tx")])
        tpdo2 = m.remap(0x1801, 0x1A01, [eds.mapping_entry(0x606C, 0, "tx")])
        check([m.upload_int(0x1600, i) for i in (0, 1, 2)] == [2] + rx,
              f"RPDO1 0x{rpdo:03X} mapped: controlword + target velocity")
        check(m.upload_int(0x1A01, 1) == 0x606C0020, f"TPDO1 0x{tpdo1:03X} statusword + position, TPDO2 0x{tpdo2:03X} velocity")
        m.download(0x1400, 5, 0)  # no RPDO deadline: the VM's timing is not what is tested here
        m.download(0x6060, 0, 9)
        check(m.upload_int(0x6061, 0) == 9, "0x6060 = 9: cyclic synchronous velocity (0x6061 = 9)")

        m.nmt(1)  # start
        hb = m.recv(lambda f: f.arbitration_id == 0x700 + args.node and list(f.data) == [5], timeout=2.0)
        check(hb is not None, "NMT start: heartbeat reports Operational")
        for cw, mask, pattern, state in ((0x06, 0x6F, 0x21, "Ready to switch on"), (0x07, 0x6F, 0x23, "Switched on"),
                                         (0x0F, 0x6F, 0x27, "Operation enabled")):
            m.cycle(cw, 0, tpdo1, tpdo2)  # takes effect at this SYNC: the TPDOs of the next show it
            status, _, _ = m.cycle(cw, 0, tpdo1, tpdo2)
            check(status & mask == pattern, f"controlword 0x{cw:04X} -> statusword 0x{status:04X}: {state}")

        v_unit, v_what = eds.unit(0x60FF, 0)
        p_unit, p_what = eds.unit(0x6064, 0)
        check(v_what == "rad/s" and p_what == "rad" and eds.unit(0x606C, 0) == (v_unit, v_what),
              f"units from the EDS: 0x60FF / 0x606C {v_unit:g} {v_what}, 0x6064 {p_unit:g} {p_what}")
        v = round(0.5 / v_unit)  # 0.5 rad/s
        step = round(0.5 * 0.020 / p_unit)  # the position per 20 ms period
        _, p0, _ = m.cycle(0x0F, v, tpdo1, tpdo2)
        positions, velocities = [], []
        for _ in range(5):
            _, p, va = m.cycle(0x0F, v, tpdo1, tpdo2)
            positions.append(p)
            velocities.append(va)
        check(all(va == v for va in velocities), f"velocity actual {velocities} = the set-point from the next SYNC on")
        steps = [b - a for a, b in zip([p0] + positions, positions)]
        check(all(abs(s - step) <= 1 for s in steps), f"position steps {steps} = 0.5 rad/s x 20 ms (+-1 count of rounding)")
        m.cycle(0x010F, v, tpdo1, tpdo2)
        status, _, va = m.cycle(0x010F, v, tpdo1, tpdo2)
        check(va == 0 and status & 0x6F == 0x27, f"halt (bit 8): velocity {va}, still Operation enabled")

        # Quick stop by 0x605A = 5 (CiA 402: slow down on the slow down ramp, stay in Quick stop active).
        a_unit, a_what = eds.unit(0x6084, 0)
        check(a_what == "rad/s^2" and eds.default(0x605A, 0) in range(0, 9), f"0x6084 in {a_unit:g} {a_what}")
        qs = eds.section(0x605A, 0)
        check(int(qs["LowLimit"], 0) <= 5 <= int(qs["HighLimit"], 0), "0x605A = 5 lies in the EDS's limits")
        m.download(0x605A, 0, 5)
        m.download(0x6084, 0, round(5.0 / a_unit))  # 5 rad/s^2
        period = m.upload_int(0x60C2, 1) * 10.0 ** m.upload_int(0x60C2, 2)
        decrement = round(5.0 * period / v_unit)
        m.cycle(0x0F, v, tpdo1, tpdo2)
        _, _, va = m.cycle(0x0F, v, tpdo1, tpdo2)
        check(va == v, f"moving again at {va}")
        ramp, states = [], []
        for _ in range(round(v / decrement) + 1):
            status, _, va = m.cycle(0x0002, v, tpdo1, tpdo2)  # quick stop (x01x), held
            ramp.append(va)
            states.append(status & 0x6F)
        want = [max(0, v - k * decrement) for k in range(1, len(ramp) + 1)]
        check(all(abs(a - b) <= 1 for a, b in zip(ramp, want)),
              f"quick stop ramp {ramp}: {decrement} per {period * 1000:g} ms period (0x6084 x 0x60C2)")
        check(all(st == 0x07 for st in states), f"statusword state bits {[hex(x) for x in states]}: Quick stop active")
        m.cycle(0x0F, 0, tpdo1, tpdo2)
        status, _, _ = m.cycle(0x0F, 0, tpdo1, tpdo2)
        check(status & 0x6F == 0x27, f"enable operation from Quick stop active (option 5): statusword 0x{status:04X}")
        check(m.upload_int(0x1003, 0) == 0, "0x1003 pre-defined error field: no error signalled")
        m.nmt(128)
        print(f"test master: drive {args.node} brought up from the EDS, remapped, enabled and run in mode 9")
        return 0
    except Checked:
        return 1
    except (Failed, SdoAbort) as e:
        print(f"FAIL {e}")
        return 1
    finally:
        bus.shutdown()


if __name__ == "__main__":
    sys.exit(main())
