"""The package's shape: imports flow one way, layer by layer, and only the registry names a method.

Read from the source with ast (nothing is imported or run), so these hold for
code paths no other test reaches. The layers, lowest first, are the folders of
docs/architecture.md.
"""

from __future__ import annotations

import ast

from helpers import REPO

from pyrender_app.shading import methods as M

PACKAGE = REPO / "pyrender_app"

# lowest first: a module may import its own layer and the ones below it, never one above
LAYERS = (
    ("errors", "constants", "machine", "atomic", "pipes", "interleave"),   # the root's foundations
    ("scene",),                                             # scene file -> validated Scene
    ("shading",),                                           # the registry, options, float64 twin
    ("gl", "scanline"),                                     # the two engines (neither imports the other)
    ("measure",),                                           # the scan-line engine's lab: counter, timer, mix, drift
    ("engine", "offscreen"),                                # the one engine interface; the API's renderer
    ("analysis",),                                          # metrics, compare, bench, stress
    ("output",),                                            # pictures, pages, plots
    ("viewer", "claims", "testing", "batch"),               # the window, the claims, the golden plugin, many renders
    ("commands", "cli", "__main__", "__init__"),            # the package face and the command line
)


def _modules() -> dict:
    """dotted module name (relative to the package) -> parsed source."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).with_suffix("")
        parts = [p for p in rel.parts if p != "__init__"]
        out[".".join(parts) or "__init__"] = ast.parse(path.read_text(), str(path))
    return out


def _is_package(name, modules) -> bool:
    return (PACKAGE / name.replace(".", "/") / "__init__.py").is_file()


def _imports(name: str, tree, modules) -> set:
    """Package modules `name` imports, at any depth (lazy imports inside functions count)."""
    package = name.split(".") if _is_package(name, modules) else name.split(".")[:-1]
    if name == "__init__":
        package = []
    found = set()
    for node in ast.walk(tree):
        # absolute imports of the package (`import pyrender_app`, `from pyrender_app.x import y`) count too
        if isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == PACKAGE.name:
                    found.add(".".join(parts[1:]) or "__init__")
        if isinstance(node, ast.ImportFrom) and not node.level and node.module \
                and node.module.split(".")[0] == PACKAGE.name:
            target = ".".join(node.module.split(".")[1:])
            for alias in node.names:
                full = f"{target}.{alias.name}" if target else alias.name
                found.add(full if full in modules else target or "__init__")
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[: len(package) - node.level + 1] if node.level > 1 else package
            target = ".".join(base + ([node.module] if node.module else []))
            for alias in node.names:
                full = f"{target}.{alias.name}" if target else alias.name
                found.add(full if full in modules else target)
    return {m for m in found if m in modules and m != name}


def _layer(name: str) -> int:
    top = name.split(".")[0]
    for i, tops in enumerate(LAYERS):
        if top in tops:
            return i
    raise AssertionError(f"pyrender_app/{name.replace('.', '/')}: in no layer of LAYERS")


def test_the_import_graph_has_no_cycles():
    modules = _modules()
    graph = {name: _imports(name, tree, modules) for name, tree in modules.items()}
    assert graph["gl.program"] >= {"shading.options", "scene.scene", "gl.shaders"}   # the walk sees real imports
    state = {}

    def visit(node, path):
        if state.get(node) == "done":
            return
        assert state.get(node) != "open", " -> ".join(path + [node])
        state[node] = "open"
        for nxt in sorted(graph[node]):
            visit(nxt, path + [node])
        state[node] = "done"

    for name in sorted(graph):
        visit(name, [])


def test_no_module_imports_a_layer_above_its_own():
    modules = _modules()
    for name, tree in modules.items():
        for other in _imports(name, tree, modules):
            assert _layer(other) <= _layer(name), f"{name} (layer {_layer(name)}) imports {other} ({_layer(other)})"


def test_the_engines_do_not_import_each_other_and_the_registry_imports_no_engine():
    modules = _modules()
    for name, tree in modules.items():
        top = name.split(".")[0]
        tops = {m.split(".")[0] for m in _imports(name, tree, modules)}
        if top in ("gl", "scanline"):
            assert not tops & ({"gl", "scanline"} - {top}), name
        if top in ("shading", "scene"):
            assert not tops & {"gl", "scanline", "offscreen"}, name


def test_the_engine_imports_nothing_of_its_lab():
    # the lab (measure/) counts and times the engine; the engine runs without it
    modules = _modules()
    assert any(n.startswith("measure.") for n in modules)             # the lab is there to be kept out
    for name, tree in modules.items():
        if name.split(".")[0] == "scanline":
            lab = {m for m in _imports(name, tree, modules) if m.split(".")[0] == "measure"}
            assert not lab, f"pyrender_app/{name.replace('.', '/')}.py imports the lab: {sorted(lab)}"


def test_only_the_command_line_imports_the_commands():
    modules = _modules()
    for name, tree in modules.items():
        if name.startswith("commands") or name in ("cli", "__main__"):
            continue
        imported = _imports(name, tree, modules)
        assert not any(m.startswith("commands") for m in imported), name
        assert "cli" not in imported, name


def test_no_module_outside_the_registry_names_a_method():
    names = set(M.ALL_NAMES)
    for name, tree in _modules().items():
        if name == "shading.methods":
            continue
        literals = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)}
        assert not literals & names, f"pyrender_app/{name.replace('.', '/')}.py names {sorted(literals & names)}"


def test_the_walk_follows_absolute_imports_of_the_package():
    tree = ast.parse("import pyrender_app\nfrom pyrender_app.scene import scene\nfrom pyrender_app.gl.renderer import Renderer\n")
    modules = _modules()
    assert _imports("scene.arguments", tree, modules) >= {"__init__", "scene.scene", "gl.renderer"}
