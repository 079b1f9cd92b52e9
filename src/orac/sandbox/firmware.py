"""Firmware images of the reference board: flash, RAM and worst-case stack per image.

``python -m orac.sandbox.firmware [BUILD_DIR]`` (``make firmware``) reads every
``bin/orac-<kind>-f405.elf`` (and the ``-qemu`` emulator images) of a
Cortex-M4F build and prints, per image: flash used (text + data), static RAM
(data + bss) and the worst-case stack depth, against the STM32F405RG's 976 KiB
of image flash (1 MiB less the vector sector and the two store sectors) and
128 KiB of SRAM, with the margin left.

Worst-case stack: every function's frame is GCC's ``-fstack-usage`` figure
(``*.su`` beside the objects) where there is one, else the prologue of its
disassembly (``push``/``vpush``/``sub sp``: newlib, libgcc, libm); the call
graph is the linked image's own (``bl``/``b.w`` targets in ``objdump -d``).
An indirect call (``blx rN``, function pointers) is charged the deepest of
the functions whose address the image holds as data (literal pools,
``.rodata``, ``.data``): conservative. The total is the deepest path from
``Reset_Handler`` plus the deepest interrupt handler (all interrupts run at
one priority, so they do not nest) plus the 104-byte exception frame of a
context with live FPU registers. A recursive cycle or a dynamic frame is
reported as such and makes the figure a lower bound.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from orac.protocol import kinds
from orac.repo import M4F_BUILD

FLASH_BYTES = 1024 * 1024 - 48 * 1024  # stm32f405.ld: the image region
RAM_BYTES = 128 * 1024
STACK_RESERVED = 16 * 1024  # stm32f405.ld _stack_size
EXCEPTION_FRAME = 104  # ARMv7-M extended frame (FPU context): 26 words
OBJDUMP = "arm-none-eabi-objdump"
SIZE = "arm-none-eabi-size"

_FUNC = re.compile(r"^([0-9a-f]{8}) <([^>]+)>:$")
_INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
_TARGET = re.compile(r"^([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")
_WORD = re.compile(r"^\.word\s+0x([0-9a-f]{8})")


@dataclass
class Function:
    name: str
    address: int
    frame: int = 0
    frame_source: str = "disassembly"
    calls: set[str] = field(default_factory=set)
    indirect: bool = False
    dynamic: bool = False


@dataclass
class StackReport:
    main_path: list[str]
    main_bytes: int
    interrupt_path: list[str]
    interrupt_bytes: int
    total: int
    recursion: list[str]
    dynamic: list[str]
    indirect_callers: list[str]
    indirect_targets: int


@dataclass
class ImageReport:
    name: str
    text: int
    data: int
    bss: int
    stack: StackReport

    @property
    def flash(self) -> int:
        return self.text + self.data

    @property
    def ram_static(self) -> int:
        return self.data + self.bss


def _registers(text: str) -> int:
    inside = text[text.find("{") + 1:text.find("}")]
    count = 0
    for part in inside.split(","):
        part = part.strip()
        if "-" in part:
            first, last = part.split("-")
            count += int(last.strip()[1:]) - int(first.strip()[1:]) + 1
        elif part:
            count += 1
    return count


def _frame_from_insn(mnemonic: str, operands: str) -> tuple[int, bool]:
    """Bytes this prologue instruction puts on the stack, and whether the amount is dynamic."""
    m = mnemonic.split(".")[0]
    if m == "push" or (m == "stmdb" and operands.startswith("sp!")):
        return 4 * _registers(operands), False
    if m == "vpush":
        size = 8 if "d" in operands[operands.find("{") + 1:operands.find("{") + 3] else 4
        return size * _registers(operands), False
    if m in ("sub", "subw") and operands.startswith("sp,"):
        imm = re.search(r"#(\d+)", operands)
        if imm:
            return int(imm.group(1)), False
        return 0, True
    return 0, False


def disassemble(elf: Path) -> dict[str, Function]:
    out = subprocess.run([OBJDUMP, "-d", "--no-show-raw-insn", str(elf)], check=True, capture_output=True,
                         text=True).stdout
    functions: dict[str, Function] = {}
    current: Function | None = None
    in_prologue = 0
    for line in out.splitlines():
        fm = _FUNC.match(line)
        if fm:
            current = Function(fm.group(2), int(fm.group(1), 16))
            functions[current.name] = current
            in_prologue = 12
            continue
        im = _INSN.match(line)
        if current is None or not im:
            continue
        mnemonic, operands = im.group(2), im.group(3)
        if in_prologue > 0:
            in_prologue -= 1
            bytes_, dynamic = _frame_from_insn(mnemonic, operands)
            current.frame += bytes_
            current.dynamic |= dynamic
        base = mnemonic.split(".")[0]
        tm = _TARGET.match(operands)
        if base in ("bl", "blx") and tm:
            current.calls.add(tm.group(2))
        elif base in ("b", "bw") and tm and tm.group(2) != current.name:
            current.calls.add(tm.group(2))  # tail call into another function
        elif base == "blx" or (base == "bx" and not operands.startswith("lr")):
            current.indirect = True
    return functions


def _stack_usage(build: Path) -> dict[str, int]:
    frames: dict[str, int] = {}
    for su in build.rglob("*.su"):
        for line in su.read_text().splitlines():
            parts = line.split("\t")
            if len(parts) < 3:
                continue
            name = parts[0].rsplit(":", 1)[-1]
            frames[name] = max(frames.get(name, 0), int(parts[1]))
    return frames


def _taken_addresses(elf: Path, functions: dict[str, Function]) -> set[str]:
    """Functions whose address the image holds as data (candidates of every indirect call)."""
    by_address = {f.address: f.name for f in functions.values()}
    words: set[int] = set()
    dis = subprocess.run([OBJDUMP, "-d", "--no-show-raw-insn", str(elf)], check=True, capture_output=True,
                         text=True).stdout
    for line in dis.splitlines():
        im = _INSN.match(line)
        if im:
            wm = _WORD.match(f"{im.group(2)} {im.group(3)}")
            if wm:
                words.add(int(wm.group(1), 16))
    # .text too: the board's linker script puts constant data there (tables of function pointers, e.g. an
    # app's class and descriptor, core/co_app.h), which the disassembly shows as bytes, not .word
    dump = subprocess.run([OBJDUMP, "-s", "-j", ".text", "-j", ".rodata", "-j", ".data", "-j", ".isr_vector", str(elf)],
                          capture_output=True, text=True).stdout
    for line in dump.splitlines():
        parts = line.split()
        if len(parts) >= 2 and re.fullmatch(r"[0-9a-f]{4,8}", parts[0]):
            for chunk in parts[1:5]:
                if re.fullmatch(r"[0-9a-f]{8}", chunk):
                    words.add(int.from_bytes(bytes.fromhex(chunk), "little"))
    return {by_address[w & ~1] for w in words if (w & 1) and (w & ~1) in by_address}


def analyse_stack(elf: Path, build: Path) -> StackReport:
    functions = disassemble(elf)
    frames = _stack_usage(build)
    for f in functions.values():
        if f.name in frames:
            f.frame = frames[f.name]
            f.frame_source = "su"
    taken = _taken_addresses(elf, functions)
    vectors = _vector_handlers(elf, functions)
    handlers = [h for h in vectors if h != "Reset_Handler"]
    taken_targets = sorted(taken - set(vectors))
    memo: dict[str, tuple[int, list[str]]] = {}
    recursion: set[str] = set()
    active: set[str] = set()

    def worst(name: str) -> tuple[int, list[str]]:
        if name in memo:
            return memo[name]
        f = functions.get(name)
        if f is None:
            return 0, [name]
        active.add(name)
        best, best_path = 0, []
        callees = {c: False for c in f.calls}
        if f.indirect:
            for target in taken_targets:
                callees.setdefault(target, True)
        for callee, indirect in sorted(callees.items()):
            if callee in active:
                if not indirect:
                    recursion.add(callee)  # a real cycle of direct calls
                continue  # a cycle only through the indirect over-approximation: not a path the code takes
            depth, path = worst(callee)
            if depth > best:
                best, best_path = depth, path
        active.discard(name)
        result = (f.frame + best, [name, *best_path])
        memo[name] = result
        return result

    main_bytes, main_path = worst("Reset_Handler")
    irq_bytes, irq_path = 0, []
    for h in handlers:
        depth, path = worst(h)
        if depth > irq_bytes:
            irq_bytes, irq_path = depth, path
    total = main_bytes + irq_bytes + EXCEPTION_FRAME
    return StackReport(main_path, main_bytes, irq_path, irq_bytes, total, sorted(recursion),
                       sorted(f.name for f in functions.values() if f.dynamic),
                       sorted(f.name for f in functions.values() if f.indirect), len(taken_targets))


def _vector_handlers(elf: Path, functions: dict[str, Function]) -> list[str]:
    by_address = {f.address: f.name for f in functions.values()}
    dump = subprocess.run([OBJDUMP, "-s", "-j", ".isr_vector", str(elf)], check=True, capture_output=True,
                          text=True).stdout
    words: list[int] = []
    for line in dump.splitlines():
        parts = line.split()
        if len(parts) >= 2 and re.fullmatch(r"[0-9a-f]{4,8}", parts[0]):
            words += [int.from_bytes(bytes.fromhex(c), "little") for c in parts[1:5] if re.fullmatch(r"[0-9a-f]{8}", c)]
    names = []
    for w in words[1:]:
        name = by_address.get(w & ~1)
        if name and name not in names:
            names.append(name)
    return names


def image_report(elf: Path, build: Path) -> ImageReport:
    out = subprocess.run([SIZE, str(elf)], check=True, capture_output=True, text=True).stdout.splitlines()[1]
    text, data, bss = (int(v) for v in out.split()[:3])
    return ImageReport(elf.name.removesuffix(".elf"), text, data, bss, analyse_stack(elf, build))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m orac.sandbox.firmware", description=__doc__.splitlines()[0])
    parser.add_argument("build", nargs="?", default=str(M4F_BUILD), help="Cortex-M4F build directory")
    parser.add_argument("--paths", action="store_true", help="print each image's deepest call paths")
    args = parser.parse_args(argv)
    build = Path(args.build)
    images = sorted((build / "bin").glob("orac-*-f405.elf")) + sorted((build / "bin").glob("orac-*-qemu.elf"))
    if not images:
        print(f"orac firmware: no images in {build / 'bin'}: run `make firmware`", file=sys.stderr)
        return 2
    print(f"STM32F405RG: image flash {FLASH_BYTES // 1024} KiB, SRAM {RAM_BYTES // 1024} KiB "
          f"(stack reserved {STACK_RESERVED // 1024} KiB); no heap (nothing calls malloc)")
    print(f"{'image':<22}{'flash B':>9}{'flash %':>9}{'RAM B':>8}{'stack B':>9}{'RAM+stack %':>13}"
          f"{'stack/reserve':>15}")
    worst_status = 0
    # every kind whose TOML says firmware = true (src/orac/protocol/kinds.py) has both images: a kind the
    # build left out is an error here, not a line missing from the table
    names = {elf.name for elf in images}
    missing = [f"orac-{kind}-{target}.elf" for kind in kinds.FIRMWARE for target in ("f405", "qemu")
               if f"orac-{kind}-{target}.elf" not in names]
    if missing:
        print(f"orac firmware: images missing from {build / 'bin'}: {', '.join(missing)}", file=sys.stderr)
        worst_status = 1
    for elf in images:
        r = image_report(elf, build)
        map_text = elf.with_suffix(".map").read_text() if elf.with_suffix(".map").exists() else ""
        heap = re.search(r"^\s*\.text\.(malloc|_malloc_r)\b", map_text, re.MULTILINE) is not None
        used = r.ram_static + r.stack.total
        flags = []
        if heap:
            flags.append("HEAP LINKED")
            worst_status = 1
        if r.stack.recursion:
            flags.append("recursion: " + ",".join(r.stack.recursion))
        if r.stack.dynamic:
            flags.append("dynamic frames: " + ",".join(r.stack.dynamic))
        if r.stack.total > STACK_RESERVED or r.flash > FLASH_BYTES or used > RAM_BYTES:
            flags.append("DOES NOT FIT")
            worst_status = 1
        print(f"{r.name:<22}{r.flash:>9}{100 * r.flash / FLASH_BYTES:>8.1f}%{r.ram_static:>8}{r.stack.total:>9}"
              f"{100 * used / RAM_BYTES:>12.1f}%{100 * r.stack.total / STACK_RESERVED:>14.0f}%"
              + ("  " + "; ".join(flags) if flags else ""))
        if args.paths:
            print(f"    main {r.stack.main_bytes} B: {' > '.join(r.stack.main_path)}")
            print(f"    interrupt {r.stack.interrupt_bytes} B: {' > '.join(r.stack.interrupt_path)}")
            print(f"    indirect calls charged the deepest of {r.stack.indirect_targets} address-taken functions, "
                  f"from {len(r.stack.indirect_callers)} callers")
    return worst_status


if __name__ == "__main__":
    sys.exit(main())
