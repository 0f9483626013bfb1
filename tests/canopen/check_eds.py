#!/usr/bin/env python3
"""The EDS files of hal/eds/ against the C++ object dictionaries, both ways.

Usage: check_eds.py "DUMP_DICTIONARY" EDS...

DUMP_DICTIONARY is the command line of the tests/canopen/dump_dictionary
program (in a cross build its emulator first, split at spaces): it prints every
entry of the drive's and the camera's table with the value the node holds after
its reset (for two drive node ids). Each EDS (CiA 306) is read with configparser
and must describe exactly those entries: the same (index, sub-index) set, and
for each the data type, access type, PDO mapping, parameter name, default
value ($NODEID evaluated for every node id dumped) and, for writable integers,
the low and high limits. Also its own structure: the object lists match the
sections, records and arrays have their SubNumber of sub-sections, [DeviceInfo]
agrees with the identity object 0x1018 and the PDO counts. Then it damages a
copy of each file in memory in several ways and checks that each is caught, so
the comparison itself is known to work. Python standard library only.
"""
import configparser
import copy
import shlex
import subprocess
import sys

OBJECT_VAR, OBJECT_ARRAY, OBJECT_RECORD = 0x7, 0x8, 0x9
MANDATORY = {0x1000, 0x1001, 0x1018}


def load_dump(program):
    """{device: {node: {(index, sub): entry}}} from the dump program."""
    out = subprocess.run(shlex.split(program), check=True, capture_output=True, text=True).stdout
    devices = {}
    for line in out.splitlines():
        dev, node, index, sub, dtype, access, pdo, size, lo, hi, value, name = line.split("\t")
        e = dict(dtype=int(dtype, 16), access=access, pdo=int(pdo), size=int(size), min=int(lo), max=int(hi),
                 value=value, name=name)
        devices.setdefault(dev, {}).setdefault(int(node), {})[(int(index, 16), int(sub))] = e
    return devices


def read_eds(path):
    p = configparser.ConfigParser(interpolation=None, strict=True)
    p.optionxform = str  # keys are case-sensitive in our comparison (CiA 306 spells them this way)
    with open(path, encoding="ascii") as f:
        p.read_file(f)
    return p


def number(text, node):
    text = text.strip()
    if text.startswith("$NODEID"):
        rest = text[len("$NODEID"):].strip()
        return node + (int(rest.lstrip("+").strip(), 0) if rest else 0)
    return int(text, 0)


def eds_entries(eds):
    """{(index, sub): section} for every variable (a VAR object or a sub-index of a record/array)."""
    out = {}
    for name in eds.sections():
        head = name.split("sub")[0]
        if len(head) != 4 or any(c not in "0123456789ABCDEFabcdef" for c in head):
            continue
        index = int(head, 16)
        if "sub" in name:
            out[(index, int(name.split("sub")[1], 16))] = eds[name]
        elif int(eds[name]["ObjectType"], 0) == OBJECT_VAR:
            out[(index, 0)] = eds[name]
    return out


def structure_problems(eds, where):
    problems = []
    sections = set(eds.sections())
    objects = {int(s, 16) for s in sections if len(s) == 4 and all(c in "0123456789ABCDEFabcdef" for c in s)}
    listed = []
    for lst in ("MandatoryObjects", "OptionalObjects", "ManufacturerObjects"):
        if lst not in eds:
            problems.append(f"{where}: no [{lst}]")
            continue
        n = int(eds[lst]["SupportedObjects"], 0)
        entries = [int(eds[lst][str(i)], 0) for i in range(1, n + 1) if str(i) in eds[lst]]
        if len(entries) != n or len(eds[lst]) != n + 1:
            problems.append(f"{where}: [{lst}] SupportedObjects={n} but {len(eds[lst]) - 1} entries")
        for i in entries:
            if lst == "MandatoryObjects" and i not in MANDATORY:
                problems.append(f"{where}: 0x{i:04X} is not a mandatory object")
            if lst == "ManufacturerObjects" and not 0x2000 <= i < 0x6000:
                problems.append(f"{where}: 0x{i:04X} is not in the manufacturer range")
            if lst == "OptionalObjects" and (i in MANDATORY or 0x2000 <= i < 0x6000):
                problems.append(f"{where}: 0x{i:04X} is listed as optional")
        listed += entries
    if sorted(listed) != sorted(objects) or len(set(listed)) != len(listed):
        problems.append(f"{where}: the object lists {sorted(map(hex, listed))} and the object sections "
                        f"{sorted(map(hex, objects))} differ")
    for index in objects:
        sec = eds[f"{index:04X}"]
        ot = int(sec.get("ObjectType", "0x7"), 0)
        subs = [s for s in sections if s.upper().startswith(f"{index:04X}SUB")]
        if ot == OBJECT_VAR:
            if subs or "SubNumber" in sec:
                problems.append(f"{where}: [{index:04X}] is a VAR with sub-indices")
        elif ot in (OBJECT_ARRAY, OBJECT_RECORD):
            if int(sec.get("SubNumber", "-1"), 0) != len(subs):
                problems.append(f"{where}: [{index:04X}] SubNumber={sec.get('SubNumber')} but {len(subs)} sub-sections")
            if f"{index:04X}sub0" not in sections:
                problems.append(f"{where}: [{index:04X}] has no sub-index 0")
        else:
            problems.append(f"{where}: [{index:04X}] ObjectType {ot:#x} is none of VAR, ARRAY, RECORD")
    return problems


def compare(eds, nodes, where):
    """Problems between one EDS and one device's dump ({node: {(index, sub): entry}})."""
    problems = structure_problems(eds, where)
    ours = eds_entries(eds)
    for node, table in nodes.items():
        for key in sorted(set(table) - set(ours)):
            problems.append(f"{where}: 0x{key[0]:04X}:{key[1]} is in the C++ dictionary, not in the EDS")
        for key in sorted(set(ours) - set(table)):
            problems.append(f"{where}: 0x{key[0]:04X}:{key[1]} is in the EDS, not in the C++ dictionary")
        for key in sorted(set(ours) & set(table)):
            sec, e = ours[key], table[key]
            at = f"{where}: 0x{key[0]:04X}:{key[1]} (node {node})"
            try:
                if int(sec["DataType"], 0) != e["dtype"]:
                    problems.append(f"{at}: DataType {sec['DataType']} != 0x{e['dtype']:04X}")
                if sec["AccessType"] != e["access"]:
                    problems.append(f"{at}: AccessType {sec['AccessType']} != {e['access']}")
                if int(sec.get("PDOMapping", "0"), 0) != e["pdo"]:
                    problems.append(f"{at}: PDOMapping {sec.get('PDOMapping')} != {e['pdo']}")
                if sec["ParameterName"] != e["name"]:
                    problems.append(f"{at}: ParameterName '{sec['ParameterName']}' != '{e['name']}'")
                if e["dtype"] == 0x0009:
                    if sec["DefaultValue"] != e["value"]:
                        problems.append(f"{at}: DefaultValue '{sec['DefaultValue']}' != '{e['value']}'")
                else:
                    if number(sec["DefaultValue"], node) != int(e["value"]):
                        problems.append(f"{at}: DefaultValue {sec['DefaultValue']} != {e['value']}")
                    if e["access"] in ("rw", "wo"):
                        for k, want in (("LowLimit", e["min"]), ("HighLimit", e["max"])):
                            if k not in sec or number(sec[k], node) != want:
                                problems.append(f"{at}: {k} {sec.get(k)} != {want}")
            except (KeyError, ValueError) as x:
                problems.append(f"{at}: {x!r}")
    info = eds["DeviceInfo"] if "DeviceInfo" in eds else {}
    table = next(iter(nodes.values()))
    for key, sub in (("VendorNumber", 1), ("ProductNumber", 2), ("RevisionNumber", 3)):
        if key not in info or int(info[key], 0) != int(table[(0x1018, sub)]["value"]):
            problems.append(f"{where}: [DeviceInfo] {key} {info.get(key)} != 0x1018:{sub}")
    for key, lo in (("NrOfRXPDO", 0x1400), ("NrOfTXPDO", 0x1800)):
        count = len({i for (i, s) in table if lo <= i < lo + 0x200})
        if key not in info or int(info[key], 0) != count:
            problems.append(f"{where}: [DeviceInfo] {key} {info.get(key)} != {count}")
    return problems


def damaged(eds):
    """Copies of `eds` with one mistake each, and what the mistake is."""
    out = []
    entries = sorted(eds_entries(eds))
    first_rw = next(k for k in entries if eds_entries(eds)[k]["AccessType"] == "rw")
    name_of = {k: (f"{k[0]:04X}" if f"{k[0]:04X}sub{k[1]:X}" not in eds else f"{k[0]:04X}sub{k[1]:X}") for k in entries}
    for what, k, field, value in (("a data type", entries[1], "DataType", "0x0004"),
                                  ("an access type", entries[1], "AccessType", "wo"),
                                  ("a default value", first_rw, "DefaultValue", "12345"),
                                  ("a limit", first_rw, "HighLimit", "7"),
                                  ("a name", entries[0], "ParameterName", "Something else"),
                                  ("a PDO mapping", entries[0], "PDOMapping", "1")):
        d = copy.deepcopy(eds)
        d[name_of[k]][field] = value
        out.append((what, d))
    d = copy.deepcopy(eds)
    last = entries[-1]
    d.remove_section(name_of[last])
    out.append(("a missing entry", d))
    d = copy.deepcopy(eds)
    d["2FFF"] = {"ParameterName": "Extra", "ObjectType": "0x7", "DataType": "0x0005", "AccessType": "ro",
                 "DefaultValue": "0", "PDOMapping": "0"}
    out.append(("an extra object", d))
    return out


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    dump = load_dump(argv[1])
    failures = 0
    for path in argv[2:]:
        eds = read_eds(path)
        product = eds["DeviceInfo"]["ProductName"]
        device = "drive" if "drive" in product else "camera"
        problems = compare(eds, dump[device], path)
        for p in problems:
            print("FAIL:", p)
        failures += len(problems)
        for what, d in damaged(eds):
            if not compare(d, dump[device], path):
                print(f"FAIL: {path}: {what} is not detected by the comparison")
                failures += 1
        n = len(eds_entries(eds))
        print(f"{path}: {n} entries match the C++ dictionary of the {device} ({len(dump[device])} node ids)")
    print("EDS check:", "FAILED" if failures else "every file matches")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
