"""Worst-case stack depth of the controller, from the compiler's own call graph.

    python firmware/stack_usage.py controller.ci ROOT [ROOT...]

`arm-none-eabi-gcc -fcallgraph-info=su` writes, next to the object, a VCG
graph: one node per function with its frame size ("24 bytes (static)") and
one edge per call.  Because the controller has no recursion the graph from
each root is acyclic, and the deepest stack is the heaviest path through it.
Any cycle is reported as an error (it would be recursion), and so is a frame
whose size is not static (a variable-length array or alloca).

Calls the graph cannot size are listed, not counted: libgcc helpers such as
`__aeabi_ldivmod` (a few words) and `__indirect_call`, the caller's own
trace and completion callbacks, whose stack the caller knows.  Compile with
-fno-ipa-icf: identical functions folded into one lose their node, and a
call to a function without a node is an error here, not a silent zero.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import dataclass
from pathlib import Path

NODE = re.compile(r'^node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
INDIRECT = "indirect calls (the caller's trace and completion callbacks)"
FRAME = re.compile(r"\\n(\d+) bytes \((\w+(?:,\w+)*)\)$")


class StackError(Exception):
    pass


@dataclass(frozen=True)
class CallGraph:
    frames: dict[str, int | None]   # node title -> frame bytes (None: not known)
    calls: dict[str, tuple[str, ...]]
    names: dict[str, str]            # node title -> function name


@dataclass(frozen=True)
class Depth:
    root: str
    bytes: int
    path: tuple[str, ...]
    not_counted: tuple[str, ...]


def read_call_graph(text: str) -> CallGraph:
    frames, names, calls = {}, {}, {}
    for line in text.splitlines():
        if node := NODE.match(line):
            title, label = node.groups()
            names[title] = INDIRECT if title == "__indirect_call" else label.split("\\n", 1)[0]
            frame = FRAME.search(label)
            if frame and frame.group(2) != "static":
                raise StackError(f"{names[title]}: frame size is {frame.group(2)}, not static")
            frames[title] = int(frame.group(1)) if frame else None
        elif edge := EDGE.match(line):
            source, target = edge.groups()
            calls.setdefault(source, [])
            if target not in calls[source]:
                calls[source].append(target)
    return CallGraph(frames, {k: tuple(v) for k, v in calls.items()}, names)


def deepest(graph: CallGraph, root: str) -> Depth:
    """The heaviest call path from `root` (a function name or a node title)."""
    start = next((t for t, name in graph.names.items() if name == root or t == root), None)
    if start is None:
        raise StackError(f"no function {root!r} in the call graph")
    best: dict[str, tuple[int, tuple[str, ...]]] = {}
    unsized: set[str] = set()

    # Iterative DFS, so a deep graph cannot overflow Python's own stack.
    stack, on_path = [(start, iter(graph.calls.get(start, ())))], {start}
    while stack:
        title, pending = stack[-1]
        callee = next(pending, None)
        if callee is None:
            stack.pop()
            on_path.discard(title)
            below = max((best[c] for c in graph.calls.get(title, ()) if c in best),
                        default=(0, ()), key=lambda item: item[0])
            best[title] = ((graph.frames.get(title) or 0) + below[0], (graph.names.get(title, title),) + below[1])
            if graph.frames.get(title) is None:
                unsized.add(graph.names.get(title, title))
        elif callee not in graph.frames:
            raise StackError(f"{graph.names.get(title, title)} calls {callee}, which has no node in the "
                             f"call graph (compile with -fno-ipa-icf, so folded functions keep theirs)")
        elif callee in on_path:
            raise StackError(f"recursion: {graph.names.get(callee, callee)} calls itself through "
                             f"{' -> '.join(graph.names.get(t, t) for t, _ in stack)}")
        elif callee not in best:
            stack.append((callee, iter(graph.calls.get(callee, ()))))
            on_path.add(callee)
    total, path = best[start]
    return Depth(root, total, path, tuple(sorted(unsized)))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("callgraph", type=Path, help="the .ci file written by -fcallgraph-info=su")
    parser.add_argument("roots", nargs="+", help="entry points, e.g. humanoid_run_until")
    args = parser.parse_args(argv)
    try:
        graph = read_call_graph(args.callgraph.read_text(encoding="utf-8"))
        for root in args.roots:
            depth = deepest(graph, root)
            print(f"{depth.root}: worst-case stack {depth.bytes} bytes, no recursion; "
                  f"deepest path {' -> '.join(depth.path)}")
            if depth.not_counted:
                print(f"    not counted: {', '.join(depth.not_counted)}")
    except StackError as problem:
        print(f"stack_usage: error: {problem}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
