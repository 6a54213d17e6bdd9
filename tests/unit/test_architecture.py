"""The Python package's import layers, as docs/architecture.md writes them: each module
imports only modules of a lower layer, at the top of its file. Parsed from the source, so
an import hidden in a function body, an `if TYPE_CHECKING:` block or a try counts too."""
import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "flumesph"
ARCHITECTURE = ROOT / "docs" / "architecture.md"
# Optional heavy libraries may be imported where they are used (architecture.md).
DEFERRABLE = {"matplotlib", "xarray", "pandas", "scipy", "distributed", "tqdm"}


def documented_layers() -> dict[str, int]:
    layers = {}
    for line in ARCHITECTURE.read_text(encoding="utf-8").splitlines():
        m = re.match(r"\|\s*(\d+)\s*\|([^|]*)\|", line)
        if m:
            for name in re.findall(r"`([\w]+)`", m.group(2)):
                layers[name] = int(m.group(1))
    return layers


def internal_imports(tree: ast.Module, module: str) -> list[tuple[str, ast.stmt]]:
    """(imported module of the package, the import statement), wherever it stands."""
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                out.append((node.module.split(".")[0], node))
            else:
                out.extend((a.name, node) for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").split(".")[0] == "flumesph":
            parts = node.module.split(".")
            out.extend([(parts[1], node)] if len(parts) > 1 else [(a.name, node) for a in node.names])
        elif isinstance(node, ast.Import):
            out.extend((a.name.split(".")[1], node) for a in node.names if a.name.startswith("flumesph."))
    return out


def modules() -> dict[str, ast.Module]:
    return {p.stem: ast.parse(p.read_text(encoding="utf-8"), filename=str(p)) for p in sorted(PACKAGE.glob("*.py"))}


def import_graph() -> dict[str, set[str]]:
    return {name: {m for m, _ in internal_imports(tree, name)} for name, tree in modules().items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One circle of the graph as [a, b, ..., a], or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state and (c := visit(m)):
                return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (c := visit(n)):
            return c
    return None


def test_every_module_has_a_layer():
    layers = documented_layers()
    missing = sorted(set(modules()) - set(layers))
    stale = sorted(set(layers) - set(modules()) - {"_core"})
    assert not missing, f"modules not placed in docs/architecture.md's layer table: {missing}"
    assert not stale, f"docs/architecture.md names modules that do not exist: {stale}"


def test_each_module_imports_only_lower_layers():
    layers = documented_layers()
    wrong = [f"{name} (layer {layers[name]}) imports {m} (layer {layers.get(m)})"
             for name, deps in import_graph().items() for m in sorted(deps)
             if name in layers and (m not in layers or layers[m] >= layers[name])]
    assert not wrong, "imports against the layers of docs/architecture.md:\n" + "\n".join(wrong)


def test_no_import_circle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_imports_stand_at_the_top():
    hidden = []
    for name, tree in modules().items():
        top = {id(n) for n in tree.body}
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Import, ast.ImportFrom)) or id(node) in top:
                continue
            heads = [a.name.split(".")[0] for a in node.names] if isinstance(node, ast.Import) else [(node.module or "").split(".")[0]]
            if getattr(node, "level", 0) > 0 or any(h not in DEFERRABLE for h in heads):
                hidden.append(f"{name}.py:{node.lineno}: {ast.unparse(node)}")
    assert not hidden, "imports inside a function, class or block (only " + ", ".join(sorted(DEFERRABLE)) + " may be):\n" + "\n".join(hidden)


@pytest.mark.parametrize("graph, circle", [
    ({"a": {"b"}, "b": {"c"}, "c": set()}, None),
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}}, ["a", "b", "c", "a"]),
    ({"a": {"a"}}, ["a", "a"]),
])
def test_the_circle_finder_finds_circles(graph, circle):
    assert find_cycle(graph) == circle


def test_an_import_in_a_function_is_seen():
    tree = ast.parse("def f():\n    from .report import save\n")
    assert [m for m, _ in internal_imports(tree, "measured")] == ["report"]


TOOLS = ROOT / "tools"


def test_tools_use_only_public_names():
    """tools/ reaches the package only through public names: every `from flumesph... import
    NAME` exists and has no leading underscore, and no tool touches a private attribute."""
    import importlib

    wrong = []
    for path in sorted(TOOLS.glob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "flumesph":
                module = importlib.import_module(node.module)
                for a in node.names:
                    if a.name.startswith("_") or not hasattr(module, a.name) and not _is_submodule(node.module, a.name):
                        wrong.append(f"{path.name}:{node.lineno}: from {node.module} import {a.name}")
            elif isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                wrong.append(f"{path.name}:{node.lineno}: .{node.attr}")
    assert not wrong, "tools/ uses private or missing names:\n" + "\n".join(wrong)


def _is_submodule(package: str, name: str) -> bool:
    return (PACKAGE / f"{name}.py").exists() and package == "flumesph"


def test_every_tool_has_a_line_in_its_readme():
    readme = (TOOLS / "README.md").read_text(encoding="utf-8")
    missing = [p.name for p in sorted(TOOLS.iterdir()) if p.name != "README.md" and f"`{p.name}`" not in readme]
    assert not missing, f"tools/README.md does not say what these answer: {missing}"
