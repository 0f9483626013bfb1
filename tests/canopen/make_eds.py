#!/usr/bin/env python3
"""Writes hal/eds/*.eds from the C++ dictionaries (the dump_dictionary program).

Usage: make_eds.py DUMP_DICTIONARY OUT_DIR

Run it after a change of drive_dictionary.hpp or camera_dictionary.hpp; the
CTest canopen.eds_matches_the_dictionary (check_eds.py) fails until the
files agree again. What the C++ tables do not hold is here: the file and
device information, the comments, the names of records and arrays, and which
default values are $NODEID expressions (each is checked against the dump).
"""
import collections
import subprocess
import sys

# (device, index, sub) -> the offset of a DefaultValue written as $NODEID+offset
NODEID = {("drive", 0x1014, 0): 0x80, ("drive", 0x1400, 1): 0x200, ("drive", 0x1800, 1): 0x180,
          ("drive", 0x1801, 1): 0x80000280, ("drive", 0x1018, 4): 0,
          ("camera", 0x1014, 0): 0x80, ("camera", 0x1018, 4): 0}
for _p in range(4):
    NODEID[("camera", 0x1800 + _p, 1)] = 0x180 + 0x100 * _p
PARENT = {0x1003: ("Pre-defined error field", 0x8), 0x1016: ("Consumer heartbeat time", 0x8), 0x1018: ("Identity object", 0x9),
          0x1400: ("RPDO1 communication parameter", 0x9), 0x1600: ("RPDO1 mapping parameter", 0x9),
          0x2000: ("Project set-point layout", 0x9), 0x2001: ("Project feedback layout", 0x9),
          0x60C2: ("Interpolation time period", 0x9)}
for _p in range(4):
    PARENT[0x1800 + _p] = (f"TPDO{_p + 1} communication parameter", 0x9)
    PARENT[0x1A00 + _p] = (f"TPDO{_p + 1} mapping parameter", 0x9)
    PARENT[0x2100 + _p] = (f"Image point {_p + 1}", 0x9)
# Values shown in hexadecimal (ids, COB-IDs, mapping entries, bit fields).
HEX = {0x1000, 0x1005, 0x1014, 0x1016, 0x1018, 0x1400, 0x1600, 0x1800, 0x1801, 0x1A00, 0x1A01, 0x6502}
HEX |= {0x1800 + p for p in range(4)} | {0x1A00 + p for p in range(4)}
INFO = {
    "drive": dict(file="ilc_servo_drive.eds", product="ilc-servo joint drive", number=1, node=1,
                  desc="Joint drive of the ilc-servo cell (nodes 1..6): CiA 402 cyclic synchronous velocity",
                  comments=["The simulated joint drive of ilc-servo (hal/include/ilc/canopen/drive_dictionary.hpp).",
                            "Units (no factor group), all of the joint: 0x6064 position actual 1e-6 rad; 0x606C velocity",
                            "actual and 0x60FF target velocity 1e-6 rad/s; 0x6083, 0x6084, 0x6085 1e-6 rad/s^2; 0x2001:1",
                            "1e-3 rad/s; 0x1006 and 0x1007 microseconds; 0x1016, 0x1017, 0x1400:5 milliseconds. A master",
                            "drives with other units by a per-drive scaling (ilc-servo's cell file: counts_per_rad).",
                            "After a reset RPDO1/TPDO1 hold the project layout of docs/can.md (SYNC counter and control",
                            "byte in 0x2000/0x2001); a master maps the standard one over SDO: RPDO1 0x6040 + 0x60FF,",
                            "TPDO1 0x6041 + 0x6064, TPDO2 0x606C. Vendor-ID 0: not a registered vendor.",
                            "Checked against the C++ dictionary by tests/canopen/check_eds.py (written by make_eds.py)."]),
    "camera": dict(file="ilc_servo_camera.eds", product="ilc-servo camera", number=2, node=0x10,
                   desc="Camera of the ilc-servo cell (node 0x10): four image points in four synchronous TPDOs",
                   comments=["The simulated camera of ilc-servo (hal/include/ilc/canopen/camera_dictionary.hpp).",
                             "Image point p is TPDO p+1: u, v (INTEGER24, 1e-9 m on the sensor), the SYNC counter answered,",
                             "the point byte (bits 0-1 the index, bit 7 valid). With --camera-fd it sends one FD frame instead.",
                             "Vendor-ID 0: not a registered vendor.",
                             "Checked against the C++ dictionary by tests/canopen/check_eds.py (written by make_eds.py)."]),
}


def main(argv):
    dump = subprocess.run([argv[1]], check=True, capture_output=True, text=True).stdout
    rows = [line.split("\t") for line in dump.splitlines()]
    for dev, info in INFO.items():
        node = info["node"]
        by_index = collections.OrderedDict()
        for r in rows:
            if r[0] == dev and int(r[1]) == node:
                by_index.setdefault(int(r[2], 16), []).append(r)
        out = []

        def sec(name, kv):
            out.append(f"[{name}]")
            out.extend(f"{k}={v}" for k, v in kv)
            out.append("")

        rx = len([i for i in by_index if 0x1400 <= i < 0x1600])
        tx = len([i for i in by_index if 0x1800 <= i < 0x1A00])
        sec("FileInfo", [("FileName", info["file"]), ("FileVersion", "1"), ("FileRevision", "0"), ("EDSVersion", "4.0"),
                         ("Description", info["desc"]), ("CreatedBy", "ilc-servo")])
        sec("DeviceInfo", [("VendorName", "ilc-servo (simulated device)"), ("VendorNumber", "0x00000000"),
                           ("ProductName", info["product"]), ("ProductNumber", f"0x{info['number']:08X}"),
                           ("RevisionNumber", "0x00010000"), ("OrderCode", ""), ("BaudRate_10", "0"),
                           ("BaudRate_20", "0"), ("BaudRate_50", "0"), ("BaudRate_125", "1"), ("BaudRate_250", "1"),
                           ("BaudRate_500", "1"), ("BaudRate_800", "0"), ("BaudRate_1000", "1"),
                           ("SimpleBootUpMaster", "0"), ("SimpleBootUpSlave", "1"),
                           ("Granularity", "8" if dev == "drive" else "0"),  # byte-wise remapping, or none
                           ("DynamicChannelsSupported", "0"), ("GroupMessaging", "0"), ("NrOfRXPDO", str(rx)),
                           ("NrOfTXPDO", str(tx)), ("LSS_Supported", "0")])
        sec("DummyUsage", [(f"Dummy000{i}", "0") for i in range(1, 8)])
        sec("Comments", [("Lines", str(len(info["comments"])))] +
            [(f"Line{i + 1}", c) for i, c in enumerate(info["comments"])])
        mandatory = [i for i in by_index if i in (0x1000, 0x1001, 0x1018)]
        optional = [i for i in by_index if i not in mandatory and not 0x2000 <= i < 0x6000]
        manufacturer = [i for i in by_index if 0x2000 <= i < 0x6000]
        for title, lst in (("MandatoryObjects", mandatory), ("OptionalObjects", optional),
                           ("ManufacturerObjects", manufacturer)):
            sec(title, [("SupportedObjects", str(len(lst)))] + [(str(k + 1), f"0x{i:04X}") for k, i in enumerate(lst)])

        def value_text(index, sub, r):
            if (dev, index, sub) in NODEID:
                off = NODEID[(dev, index, sub)]
                if int(r[10]) != node + off:
                    raise SystemExit(f"{dev} 0x{index:04X}:{sub}: {r[10]} is not $NODEID+0x{off:X}")
                return "$NODEID" if off == 0 else f"$NODEID+0x{off:X}"
            if int(r[4], 16) == 0x0009:
                return r[10]
            v = int(r[10])
            if (index in HEX and sub != 0) or index in (0x1000, 0x1005, 0x6502):
                return f"0x{v & 0xFFFFFFFF:08X}"
            return str(v)

        def var(index, sub, r):
            dtype, access = int(r[4], 16), r[5]
            kv = [("ParameterName", r[11]), ("ObjectType", "0x7"), ("DataType", f"0x{dtype:04X}"),
                  ("AccessType", access)]
            if access in ("rw", "wo") and dtype != 0x0009:
                lo, hi = int(r[8]), int(r[9])
                kv += [("LowLimit", str(lo)), ("HighLimit", str(hi) if hi < 0x10000 or dtype in (2, 3, 4) else f"0x{hi:08X}")]
            return kv + [("DefaultValue", value_text(index, sub, r)), ("PDOMapping", r[6])]

        for index, subs in by_index.items():
            if len(subs) == 1 and int(subs[0][3]) == 0 and index not in PARENT:
                sec(f"{index:04X}", var(index, 0, subs[0]))
                continue
            name, object_type = PARENT[index]
            sec(f"{index:04X}", [("ParameterName", name), ("ObjectType", f"0x{object_type:X}"),
                                 ("SubNumber", str(len(subs)))])
            for r in subs:
                sec(f"{index:04X}sub{int(r[3]):X}", var(index, int(r[3]), r))
        with open(f"{argv[2]}/{info['file']}", "w", encoding="ascii") as f:
            f.write("\n".join(out).rstrip("\n") + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
