"""The import-direction check of the Python package (`make lint` runs it).

Reads every module under ``src/orac`` with the standard library's ``ast`` (nothing is imported), and every
import in it: top-level, function-local, under ``if TYPE_CHECKING:``, and a module named by a string literal
given straight to a call (``importlib.import_module("orac.x")``, the command table's ``Command(..., "orac.x")``:
a lazy import is still an import). Two rules:

1. A layer imports only the layers below it (and itself). ``LAYERS`` below is the order, lowest first, written
   here once (README.md's layout section describes it); layers on one rank are siblings and never import each
   other: the gateway runs on a boat where there is no simulator and no shore, the shore on a coach's laptop
   with neither a gateway nor a simulator (DESIGN.md §1: they meet only through ``orac.protocol``).
2. No import circle between modules, whatever the layers (a circle hidden behind a function-local import is
   still a circle).
3. An import inside a function says why it is not at the top, in a comment on its line or right above it: only
   a heavy or optional dependency (matplotlib for a plot, psycopg, DuckDB, python-can where a tool runs without
   a bus) or the command table's lazy reach into every part is a reason.

``python3 tools/check_layers.py [SRC]`` prints each violation as ``file:line: importer imports imported: why``
and exits 1 if there is one. ``--graph`` prints every module's imports of the package instead.
"""

from __future__ import annotations

import argparse
import ast
import io
import sys
import tokenize
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

ROOT = "orac"

# The layers, lowest first. A rank is one layer or a set of siblings. A module belongs to the layer of its
# longest matching prefix; `orac` itself (the package's __init__) sits at the bottom and imports nothing.
#   repo         the checkout's paths
#   protocol     the shared vocabulary: what crosses the bus and the radio, the crew, the errors
#   gateway      the boat computer;  sim  the simulator;  shore  the coach's side;
#   sandbox      vcan, User-Mode Linux, QEMU, the node builds (siblings: none imports another)
#   instruments  per kind: sensor model, calibration fit, reference estimator, evaluation against truth (on the parts)
#   bench        the benchmarks and their synthetic traffic and stores
#   cli          the `orac` command: its table reaches every part (lazily: a role's install has only its own)
LAYERS: tuple[tuple[str, ...], ...] = (
    ("orac.repo",),
    ("orac.protocol",),
    ("orac.gateway", "orac.sim", "orac.shore", "orac.sandbox"),
    ("orac.instruments",),
    ("orac.bench",),
    ("orac.cli",),
)


@dataclass(frozen=True)
class Import:
    """One import statement's edge: ``importer`` (a module) imports ``imported`` (a module) at file:line."""

    file: Path
    line: int
    importer: str
    imported: str


@dataclass(frozen=True)
class Violation:
    file: Path
    line: int
    importer: str
    imported: str
    why: str

    def __str__(self) -> str:
        try:
            where = self.file.resolve().relative_to(Path.cwd())
        except ValueError:
            where = self.file
        return f"{where}:{self.line}: {self.importer} imports {self.imported}: {self.why}"


def module_name(src: Path, path: Path) -> tuple[str, bool]:
    """The dotted name of the module at ``path`` under ``src``, and whether it is a package's __init__."""
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        return ".".join(parts[:-1]), True
    return ".".join(parts), False


def find_modules(src: Path) -> dict[str, Path]:
    """Every module of the package under ``src`` by dotted name."""
    modules: dict[str, Path] = {}
    for path in sorted((src / ROOT).rglob("*.py")):
        name, _ = module_name(src, path)
        modules[name] = path
    return modules


def _resolve_relative(importer: str, is_package: bool, module: str | None, level: int) -> str:
    base = importer.split(".") if is_package else importer.split(".")[:-1]
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join([*base, module] if module else base)


def _imports_in(tree: ast.AST, importer: str, is_package: bool) -> Iterator[tuple[int, str, tuple[str, ...]]]:
    """(line, module, names) for each import in ``tree``; ``names`` are the ``from`` names (may be submodules)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name, ()
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                module = _resolve_relative(importer, is_package, node.module, node.level)
            else:
                module = node.module or ""
            yield node.lineno, module, tuple(alias.name for alias in node.names)
        elif isinstance(node, ast.Call):  # a module named by a string given to a call: import_module, Command
            for arg in (*node.args, *(k.value for k in node.keywords)):
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str) and _dotted(arg.value):
                    yield arg.lineno, arg.value, ("",)


def _dotted(text: str) -> bool:
    return text.startswith(ROOT + ".") and all(part.isidentifier() for part in text.split("."))


def collect(src: Path) -> tuple[dict[str, Path], list[Import]]:
    """The package's modules, and every import of one of them by another."""
    modules = find_modules(src)
    edges: list[Import] = []
    for importer, path in modules.items():
        is_package = path.name == "__init__.py"
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for line, module, names in _imports_in(tree, importer, is_package):
            if module != ROOT and not module.startswith(ROOT + "."):
                continue
            if names == ("",):  # a string naming a module: only one that exists counts
                if module not in modules:
                    continue
                names = ()
            targets = [f"{module}.{n}" for n in names if f"{module}.{n}" in modules]
            if len(targets) < len(names) or not names:
                # something taken from the module itself (or `import a.b`): the module, or its nearest package
                target = module
                while target and target not in modules:
                    target = target.rpartition(".")[0]
                if target:
                    targets.append(target)
            for target in targets:
                if target != importer:
                    edges.append(Import(path, line, importer, target))
    return modules, edges


def _comment_lines(text: str) -> tuple[set[int], set[int]]:
    """(lines holding a comment, lines holding only a comment)."""
    with_comment: set[int] = set()
    only_comment: set[int] = set()
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type == tokenize.COMMENT:
            with_comment.add(tok.start[0])
            if not tok.line[: tok.start[1]].strip():
                only_comment.add(tok.start[0])
    return with_comment, only_comment


def unexplained_local_imports(src: Path) -> list[Violation]:
    """Rule 3: every import in a function body without a comment on its lines or right above its block."""
    out: list[Violation] = []
    for importer, path in find_modules(src).items():
        text = path.read_text(encoding="utf-8")
        tree = ast.parse(text, filename=str(path))
        with_comment, only_comment = _comment_lines(text)
        local: list[ast.Import | ast.ImportFrom] = []
        for func in ast.walk(tree):
            if isinstance(func, (ast.FunctionDef, ast.AsyncFunctionDef)):
                local += [n for n in ast.walk(func) if isinstance(n, (ast.Import, ast.ImportFrom))]
        import_lines = {line for n in local for line in range(n.lineno, (n.end_lineno or n.lineno) + 1)}
        for node in sorted(set(local), key=lambda n: n.lineno):
            end = node.end_lineno or node.lineno
            if with_comment & set(range(node.lineno, end + 1)):
                continue
            above = node.lineno - 1
            while above in import_lines and not (with_comment & {above}):
                above -= 1
            if above in with_comment and (above in only_comment or above in import_lines):
                continue
            names = node.module if isinstance(node, ast.ImportFrom) else ", ".join(a.name for a in node.names)
            out.append(Violation(path, node.lineno, importer, str(names or "."),
                                 "an import inside a function says why it is not at the top (a comment on its "
                                 "line or above it: a heavy or optional dependency); else move it to the top"))
    return out


def layer_of(module: str, layers: Sequence[Sequence[str]] = LAYERS) -> tuple[int, str] | None:
    """(rank, layer) of ``module``: its longest matching layer prefix; None for the package root."""
    best: tuple[int, str] | None = None
    for rank, siblings in enumerate(layers):
        for layer in siblings:
            if (module == layer or module.startswith(layer + ".")) and (best is None or len(layer) > len(best[1])):
                best = (rank, layer)
    return best


def direction_violations(edges: Sequence[Import], layers: Sequence[Sequence[str]] = LAYERS) -> list[Violation]:
    out: list[Violation] = []
    for edge in edges:
        mine, theirs = layer_of(edge.importer, layers), layer_of(edge.imported, layers)
        if mine is None and edge.importer != ROOT:
            out.append(Violation(edge.file, edge.line, edge.importer, edge.imported,
                                 f"{edge.importer} is in no layer (tools/check_layers.py LAYERS)"))
            continue
        if theirs is None:
            if edge.imported != ROOT:
                out.append(Violation(edge.file, edge.line, edge.importer, edge.imported,
                                     f"{edge.imported} is in no layer (tools/check_layers.py LAYERS)"))
            continue
        if mine is None:  # the package root imports something: it must stay empty of layers
            out.append(Violation(edge.file, edge.line, edge.importer, edge.imported,
                                 f"the package root imports layer {theirs[1]}"))
            continue
        if mine[1] == theirs[1]:
            continue
        if theirs[0] == mine[0]:
            out.append(Violation(edge.file, edge.line, edge.importer, edge.imported,
                                 f"layers {mine[1]} and {theirs[1]} are siblings and never import each other"))
        elif theirs[0] > mine[0]:
            out.append(Violation(edge.file, edge.line, edge.importer, edge.imported,
                                 f"layer {mine[1]} is below layer {theirs[1]} (order: {order_text(layers)})"))
    return out


def order_text(layers: Sequence[Sequence[str]] = LAYERS) -> str:
    return " < ".join("{" + ", ".join(r) + "}" if len(r) > 1 else r[0] for r in layers)


def circles(edges: Sequence[Import]) -> list[list[Import]]:
    """Each import circle between modules once, as the edges that close it (Tarjan's strongly connected
    components, then one shortest circle through each component's first module)."""
    graph: dict[str, list[Import]] = {}
    for edge in edges:
        graph.setdefault(edge.importer, []).append(edge)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []
    counter = 0

    def strongconnect(start: str) -> None:  # iterative Tarjan
        nonlocal counter
        work: list[tuple[str, int]] = [(start, 0)]
        while work:
            node, i = work.pop()
            if i == 0:
                index[node] = low[node] = counter
                counter += 1
                stack.append(node)
                on_stack.add(node)
            out = graph.get(node, [])
            if i < len(out):
                work.append((node, i + 1))
                nxt = out[i].imported
                if nxt not in index:
                    work.append((nxt, 0))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            if low[node] == index[node]:
                comp: list[str] = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    comp.append(member)
                    if member == node:
                        break
                if len(comp) > 1:
                    components.append(sorted(comp))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])

    for node in sorted(graph):
        if node not in index:
            strongconnect(node)

    found: list[list[Import]] = []
    for comp in components:
        members = set(comp)
        start = comp[0]
        # breadth-first from start back to start inside the component
        prev: dict[str, Import] = {}
        frontier = [start]
        seen = {start}
        closing: Import | None = None
        while frontier and closing is None:
            nxt_frontier: list[str] = []
            for node in frontier:
                for edge in graph.get(node, []):
                    if edge.imported == start:
                        closing = edge
                        break
                    if edge.imported in members and edge.imported not in seen:
                        seen.add(edge.imported)
                        prev[edge.imported] = edge
                        nxt_frontier.append(edge.imported)
                if closing is not None:
                    break
            frontier = nxt_frontier
        assert closing is not None
        path = [closing]
        node = closing.importer
        while node != start:
            path.append(prev[node])
            node = prev[node].importer
        found.append(list(reversed(path)))
    return found


def check(src: Path, layers: Sequence[Sequence[str]] = LAYERS) -> list[Violation]:
    """Every violation of the two rules in the package under ``src``."""
    _, edges = collect(src)
    out = direction_violations(edges, layers)
    out += unexplained_local_imports(src)
    for circle in circles(edges):
        names = " -> ".join([circle[0].importer, *(e.imported for e in circle)])
        for edge in circle:
            out.append(Violation(edge.file, edge.line, edge.importer, edge.imported, f"import circle {names}"))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("src", nargs="?", type=Path, default=Path(__file__).resolve().parent.parent / "src")
    parser.add_argument("--graph", action="store_true", help="print every module's imports of the package")
    args = parser.parse_args(argv)
    if args.graph:
        _, edges = collect(args.src)
        for edge in sorted(edges, key=lambda e: (e.importer, e.imported, e.line)):
            print(f"{edge.importer} -> {edge.imported}  ({edge.file}:{edge.line})")
        return 0
    violations = check(args.src)
    for violation in violations:
        print(violation)
    if violations:
        print(f"{len(violations)} import violation(s); the layers, lowest first: {order_text()}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
