"""The pipeline's imports run one way (docs: pnc/__init__.py, pnc/pipeline.py).

Every `import` of a pnc module, at the top of a file or inside a function,
is an edge.  The graph must have no cycle, and each sub-package may import
only the packages below it: a phase never reaches back up the pipeline.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

PNC = Path(__file__).resolve().parent.parent / "pnc"

#: foundation modules every phase may use
BASE = {"pnc.errors", "pnc.resources", "pnc.output", "pnc.version", "pnc.memory", "pnc.classcache"}

#: package -> the packages it may import (besides itself and BASE)
ALLOWED = {
    "pnc.model": set(),
    "pnc.runtime": set(),  # the runtimes import nothing of pnc: the generated code includes them verbatim
    "pnc.frontend": {"pnc.model"},
    "pnc.analysis": {"pnc.model"},
    "pnc.ir": {"pnc.model"},
    "pnc.simulation": {"pnc.model", "pnc.ir"},
    "pnc.backends": {"pnc.model", "pnc.ir", "pnc.frontend"},
    "pnc.reports": {"pnc.model", "pnc.analysis", "pnc.ir", "pnc.simulation"},
    "pnc.pipeline": {"pnc.model", "pnc.frontend", "pnc.analysis", "pnc.ir", "pnc.simulation", "pnc.backends"},
    "pnc.cli": {"pnc", "pnc.model", "pnc.frontend", "pnc.analysis", "pnc.ir", "pnc.simulation", "pnc.backends",
                "pnc.reports", "pnc.pipeline"},
    "pnc": {"pnc.analysis", "pnc.pipeline"},
}


def module_name(path: Path) -> str:
    parts = path.relative_to(PNC.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> nx.DiGraph:
    modules = {module_name(p): p for p in PNC.rglob("*.py")}
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets = []
            if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("pnc"):
                targets = [f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in modules else node.module
                           for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names if a.name.startswith("pnc")]
            graph.add_edges_from((name, t) for t in targets if t != name)
    return graph


def package_of(module: str) -> str:
    if module == "pnc.__main__":  # `python -m pnc` is the command line
        return "pnc.cli"
    if module in BASE or module in ("pnc", "pnc.pipeline"):
        return module
    return ".".join(module.split(".")[:2])


def test_every_module_belongs_to_a_layer():
    assert {package_of(m) for m in import_graph()} <= set(ALLOWED) | BASE


def test_no_import_cycle():
    cycles = list(nx.simple_cycles(import_graph()))
    assert cycles == []


def test_each_phase_imports_only_the_phases_below_it():
    graph = import_graph()
    wrong = sorted(f"{a} imports {b}" for a, b in graph.edges
                   if package_of(b) not in BASE | {package_of(a)} | ALLOWED.get(package_of(a), set()))
    assert wrong == []


def test_import_pnc_loads_no_phase():
    """`import pnc` (and so `pnc --version`) must not pay for numpy or lark."""
    import subprocess
    import sys

    code = "import sys, pnc, pnc.cli; print(sorted(m for m in sys.modules if m.startswith(('numpy', 'lark', 'pnc.'))))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['pnc.cli', 'pnc.errors', 'pnc.version']"
