#!/usr/bin/env python3
"""Static worst-case stack bound of a firmware image, from GCC's call-graph output.

The firmware sources are compiled with -fstack-usage -fcallgraph-info=su, which writes one .ci
file per object: every function the object defines with its exact frame size, and every call
it makes. This script joins them into one call graph and returns, for each root function, the
largest sum of frame sizes along any call path (the stack that path needs).

A call to a symbol that the .ci files know under another name at the same address (GCC emits
a constructor once and makes its C1 symbol an alias of the C2 one) uses that name's entry.
Functions without a .ci entry come from libraries (newlib, libgcc). Their frames are read
from the linked image's disassembly: push/stmdb/vpush register counts plus "sub sp" immediates,
and their own bl/b.w calls (a blx through a register is an indirect call). Indirect calls
(function pointers: the static constructors, the print sink; virtual calls: the CAN bus
interface) go to the functions named by the first --indirect-map CALLER=>TARGETS whose CALLER
expression matches the calling function, else to those named by --indirect (regular
expressions on symbol or readable names). An indirect call with no such target, recursion, or
a frame GCC marks dynamic (unbounded) makes the bound unknown and the script fails.

Not counted: exception entry frames (32 bytes, 104 with FP context) of interrupts, which this
firmware does not enable.

Usage:
  stack_report.py --elf ilc_firmware_paper.elf --ci-dir CMakeFiles/ilc_firmware_paper.dir \
      --root main --root 'IlcAlgorithm<.*>::step' \
      --indirect '_GLOBAL__sub_I_|print_line' \
      --indirect-map 'canopen::Master::=>CoSimulation<.*>::Bus::'
Prints one line per root: "stack <root>: <bytes> bytes: f1 (n1) > f2 (n2) > ...".
With --json, prints a JSON object {root: {"bytes": n, "path": [[name, frame], ...]}} instead.
"""

import argparse
import json
import pathlib
import re
import subprocess
import sys

NODE_RE = re.compile(r'node:\s*\{\s*title:\s*"([^"]*)"\s*label:\s*"([^"]*)"')
EDGE_RE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]*)"\s*targetname:\s*"([^"]*)"')
FRAME_RE = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')
INDIRECT = "__indirect_call"


class StackError(Exception):
    pass


def symbol_of(title):
    # Defined functions are titled "<source file>:<symbol>", declarations just "<symbol>".
    return title.rsplit(":", 1)[-1] if ":" in title and not title.startswith("_Z") else title


class CallGraph:
    def __init__(self):
        self.frame = {}    # symbol -> frame bytes (from .ci)
        self.label = {}    # symbol -> human-readable name
        self.calls = {}    # symbol -> set of callee symbols

    def add_ci(self, path):
        text = path.read_text(errors="replace")
        for title, label in NODE_RE.findall(text):
            sym = symbol_of(title)
            name = label.split("\\n", 1)[0]
            if sym.startswith("_GLOBAL__"):  # GCC labels static-initialiser functions oddly
                name = sym
            self.label.setdefault(sym, name)
            match = FRAME_RE.search(label)
            if match:
                size, kind = int(match.group(1)), match.group(2)
                if kind == "dynamic":
                    raise StackError(f"{name}: dynamic (unbounded) stack frame")
                self.frame[sym] = max(size, self.frame.get(sym, 0))
        for src, dst in EDGE_RE.findall(text):
            self.calls.setdefault(symbol_of(src), set()).add(symbol_of(dst))


class Disassembly:
    """Frames and calls of library functions, read from objdump -d of the linked image."""

    FUNC_RE = re.compile(r'^([0-9a-f]+) <([^>]+)>:$')
    CALL_RE = re.compile(r'\s(?:bl|blx|b\.w|b)\s+[0-9a-f]+ <([^>+]+)>')
    REGISTER_CALL_RE = re.compile(r'^blx\s+r\d+')

    def __init__(self, elf, objdump):
        out = subprocess.run([objdump, "-d", "--no-show-raw-insn", str(elf)], check=True,
                             capture_output=True, text=True).stdout
        self.frame = {}
        self.calls = {}
        self.aliases = {}  # symbol -> every symbol at the same address (C1/C2 constructors, ...)
        current = None
        for line in out.splitlines():
            m = self.FUNC_RE.match(line)
            if m:
                current = m.group(2)
                self.frame[current] = 0
                self.calls[current] = set()
                continue
            if current is None or ":" not in line:
                continue
            insn = line.split(":", 1)[1].strip()
            self.frame[current] += self._stack_bytes(insn)
            c = self.CALL_RE.search(" " + insn)
            if c and c.group(1) != current:
                self.calls[current].add(c.group(1))
            elif self.REGISTER_CALL_RE.match(insn):
                self.calls[current].add(INDIRECT)
        # objdump names each address once; libgcc's aliases (__aeabi_dadd = __adddf3) come
        # from the symbol table. Thumb function addresses may carry bit 0.
        start = {}
        for line in out.splitlines():
            m = self.FUNC_RE.match(line)
            if m:
                start[int(m.group(1), 16)] = m.group(2)
        table = subprocess.run([objdump, "-t", str(elf)], check=True, capture_output=True, text=True).stdout
        at = {}
        for line in table.splitlines():
            fields = line.split()
            if len(fields) >= 6 and fields[-4 if len(fields) >= 6 else 0] and " F " in line:
                address = int(fields[0], 16) & ~1
                name = fields[-1]
                at.setdefault(address, set()).add(name)
                primary = start.get(address)
                if primary is not None and name not in self.frame:
                    self.frame[name] = self.frame[primary]
                    self.calls[name] = self.calls[primary]
        for names in at.values():
            for name in names:
                self.aliases[name] = sorted(names)

    @staticmethod
    def _register_count(reglist):
        count = 0
        for item in reglist.split(","):
            item = item.strip()
            if "-" in item:
                lo, hi = item.split("-")
                count += int(hi[1:]) - int(lo[1:]) + 1
            elif item:
                count += 1
        return count

    def _stack_bytes(self, insn):
        m = re.match(r'(push(?:\.w)?|stmdb(?:\.w)?\s+sp!,)\s*\{([^}]*)\}', insn)
        if m:
            return 4 * self._register_count(m.group(2))
        m = re.match(r'vpush\s*\{([^}]*)\}', insn)
        if m:
            regs = m.group(1)
            return (8 if regs.strip().startswith("d") else 4) * self._register_count(regs)
        m = re.match(r'(?:sub|subw|sub\.w)\s+sp,\s*(?:sp,\s*)?#(\d+)', insn)
        if m:
            return int(m.group(1))
        m = re.match(r'str(?:\.w)?\s+\w+,\s*\[sp,\s*#-(\d+)\]!', insn)
        if m:
            return int(m.group(1))
        return 0


def worst_path(graph, disasm, indirect_for, root):
    memo = {}

    def visit(sym, active):
        if sym not in graph.frame:
            # A call through one name of a function that the .ci files know by another (GCC
            # emits a constructor once and aliases its C1 symbol to the C2 one): use the .ci
            # entry, whose readable label the indirect-call map matches.
            sym = next((a for a in disasm.aliases.get(sym, ()) if a in graph.frame), sym)
        if sym in memo:
            return memo[sym]
        if sym in active:
            raise StackError(f"recursion through {graph.label.get(sym, sym)}")
        if sym in graph.frame:
            frame = graph.frame[sym]
            callees = graph.calls.get(sym, set())
        elif sym in disasm.frame:
            frame = disasm.frame[sym]
            callees = disasm.calls[sym]
        else:
            raise StackError(f"no frame information for {sym} (not in any .ci file nor in the image)")
        best_bytes, best_path = 0, []
        for callee in sorted(callees):
            if callee == INDIRECT:
                targets = indirect_for(sym)
                if not targets:
                    raise StackError(f"indirect call in {graph.label.get(sym, sym)} with no possible target")
                for t in targets:
                    callee_bytes, callee_path = visit(t, active | {sym})
                    if callee_bytes > best_bytes:
                        best_bytes, best_path = callee_bytes, callee_path
                continue
            callee_bytes, callee_path = visit(callee, active | {sym})
            if callee_bytes > best_bytes:
                best_bytes, best_path = callee_bytes, callee_path
        result = (frame + best_bytes, [(graph.label.get(sym, sym), frame)] + best_path)
        memo[sym] = result
        return result

    return visit(root, frozenset())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--elf", required=True, type=pathlib.Path)
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--ci-dir", action="append", required=True, type=pathlib.Path)
    ap.add_argument("--root", action="append", required=True,
                    help="regular expression matched against symbol and readable names; every match is a root")
    ap.add_argument("--indirect", default="", help="regular expression: possible targets of indirect calls")
    ap.add_argument("--indirect-map", action="append", default=[], metavar="CALLER=>TARGETS",
                    help="indirect calls made by functions matching CALLER go to functions matching TARGETS "
                         "(regular expressions; the first matching entry wins; repeatable)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    graph = CallGraph()
    ci_files = [p for d in args.ci_dir for p in sorted(d.rglob("*.ci"))]
    if not ci_files:
        print(f"stack_report: no .ci files under {', '.join(map(str, args.ci_dir))} "
              "(compile with -fcallgraph-info=su)", file=sys.stderr)
        return 2
    try:
        for p in ci_files:
            graph.add_ci(p)
        disasm = Disassembly(args.elf, args.objdump)
        linked = set(disasm.frame)
        candidates = sorted(s for s in set(graph.frame) | linked if s in linked or s in graph.frame)

        def named(pattern):
            return [s for s in candidates if pattern.search(s) or pattern.search(graph.label.get(s, ""))]

        default_targets = named(re.compile(args.indirect)) if args.indirect else []
        mapping = []
        for entry in args.indirect_map:
            caller, sep, targets = entry.partition("=>")
            if not sep:
                raise StackError(f"--indirect-map '{entry}': expected CALLER=>TARGETS")
            mapping.append((re.compile(caller), named(re.compile(targets))))

        def indirect_for(sym):
            label = graph.label.get(sym, sym)
            for caller, targets in mapping:
                if caller.search(sym) or caller.search(label):
                    return targets
            return default_targets
        report = {}
        for root_re in args.root:
            pattern = re.compile(root_re)
            roots = sorted(s for s in graph.frame
                           if (pattern.search(s) or pattern.search(graph.label.get(s, ""))) and s in linked)
            if not roots:
                raise StackError(f"root '{root_re}' matches no function linked into {args.elf.name}")
            for sym in roots:
                report[graph.label.get(sym, sym)] = worst_path(graph, disasm, indirect_for, sym)
    except StackError as err:
        print(f"stack_report: {err}", file=sys.stderr)
        return 1

    if args.json:
        print(json.dumps({name: {"bytes": b, "path": path} for name, (b, path) in report.items()}, indent=1))
    else:
        for name, (b, path) in report.items():
            chain = " > ".join(f"{n} ({f})" for n, f in path)
            print(f"stack {name}: {b} bytes: {chain}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
