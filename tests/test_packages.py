"""The toolkit's layering: no import cycle between its modules (at any depth, lazy imports
included), the packages in the declared layers, each package importable alone, and importing
one changes no process-wide setting (threads, denormal flushing: set by the commands where the
work runs, `runio.process`)."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: each package may import only the packages of lower layers (docs/design.md's file map)
LAYERS = {"runio": 0, "tpm": 0, "robots": 1, "dnf": 1, "mtrnn": 2, "joint": 2, "selector": 3,
          "apps": 4}


def graph() -> dict[str, set[str]]:
    mods = {}
    for pkg in LAYERS:
        for f in (ROOT / pkg).rglob("*.py"):
            name = ".".join(f.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
            mods[name] = f
    out = {}
    for name, f in mods.items():
        deps = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                deps |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                deps |= {node.module} | {f"{node.module}.{a.name}" for a in node.names}
        out[name] = {d for d in deps if d in mods and d != name}
    return out


def test_no_module_imports_itself_through_others():
    g, state, cycles = graph(), {}, []

    def visit(u, path):
        state[u] = "open"
        for v in sorted(g[u]):
            if state.get(v) == "open":
                cycles.append(" -> ".join(path[path.index(v):] + [v]))
            elif v not in state:
                visit(v, path + [v])
        state[u] = "done"

    for m in sorted(g):
        if m not in state:
            visit(m, [m])
    assert cycles == []
    assert len(g) > 60                       # the walk saw the modules


def test_packages_import_only_lower_layers():
    wrong = sorted(f"{m} imports {d}" for m, ds in graph().items() for d in ds
                   if LAYERS[d.split(".")[0]] >= LAYERS[m.split(".")[0]]
                   and d.split(".")[0] != m.split(".")[0])
    assert wrong == []


PROBE = ("import torch; t = torch.get_num_threads(); "
         "import importlib, sys; importlib.import_module(sys.argv[1]); "
         "x = torch.tensor([1e-30]) * torch.tensor([1e-10]); "
         "print(float(x[0]) > 0, torch.get_num_threads() == t)")


@pytest.mark.parametrize("pkg", [*LAYERS, "mtrnn.backends", "apps.partner", "apps.train"])
def test_each_package_imports_alone_and_changes_no_process_setting(pkg):
    r = subprocess.run([sys.executable, "-c", PROBE, pkg], capture_output=True, text=True,
                       cwd=ROOT, timeout=120)
    assert r.returncode == 0, r.stderr
    # a denormal product survives (nothing flushed it), the thread count is unchanged
    assert r.stdout.split() == ["True", "True"], r.stdout
