"""The add-on's import graph, read from its source (ast): every import, also inside functions,
resolved to the add-on module it names. Used by test_layering.py; takes a source root so a test
can check it on a planted violation."""

import ast
from dataclasses import dataclass
from pathlib import Path

BLENDER_MODULES = ("bpy", "mathutils", "bpy_extras", "gpu", "gpu_extras", "addon_utils", "bl_ui", "bl_math")


@dataclass
class Import:
    module: str  # the importing module, e.g. "addon.features.inertia.operators"
    target: str  # what it imports: an add-on module ("addon.core.inertia") or an outside one ("bpy")
    names: tuple  # the names taken from it (from-imports), else ()
    line: int


def module_name(root: Path, path: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules(root: Path) -> dict:
    """{module name: path} of every .py file under root (the add-on package folder)."""
    return {module_name(root, p): p for p in sorted(root.rglob("*.py"))}


def _resolve(module: str, is_package: bool, level: int, name: str | None) -> str:
    base = module.split(".") if is_package else module.split(".")[:-1]
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def imports(root: Path) -> list:
    """Every import statement of every module under root."""
    found = modules(root)
    out = []
    for mod, path in found.items():
        is_package = path.name == "__init__.py"
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                out += [Import(mod, a.name, (), node.lineno) for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                names = tuple(a.name for a in node.names)
                if node.level == 0:
                    out.append(Import(mod, node.module, names, node.lineno))
                    continue
                target = _resolve(mod, is_package, node.level, node.module)
                # `from . import x` imports the submodule x when there is one
                subs = [n for n in names if f"{target}.{n}" in found]
                for n in subs:
                    out.append(Import(mod, f"{target}.{n}", (), node.lineno))
                rest = tuple(n for n in names if n not in subs)
                if rest or not subs:
                    out.append(Import(mod, target, rest, node.lineno))
    return out


def cycles(root: Path) -> list:
    """Import cycles among the add-on's modules (each as a list of module names), from every import,
    including those inside functions (a cycle kept alive by a late import is still one)."""
    found = modules(root)
    graph = {m: set() for m in found}
    for imp in imports(root):
        if imp.target in found and imp.target != imp.module:
            graph[imp.module].add(imp.target)
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def layer_of(module: str) -> str:
    """'core', 'blender', 'ui', 'cli', 'features.<name>', or 'top' (the package and its registration)."""
    parts = module.split(".")
    if len(parts) < 2:
        return "top"
    if parts[1] == "features":
        return f"features.{parts[2]}" if len(parts) > 2 else "features"
    return parts[1] if parts[1] in ("core", "blender", "ui", "cli") else "top"


def violations(root: Path) -> list:
    """Messages for every import that breaks the layering rules (docs/development.md):
    core imports neither Blender nor another layer; blender/ and ui/ import no feature or the cli;
    a feature imports no other feature; no module takes a _private name from another."""
    pkg = root.name
    out = []
    for imp in imports(root):
        src = layer_of(imp.module)
        inside = imp.target == pkg or imp.target.startswith(pkg + ".")
        dst = layer_of(imp.target) if inside else None
        where = f"{imp.module}:{imp.line} imports {imp.target}"
        if src == "core":
            if not inside and imp.target.split(".")[0] in BLENDER_MODULES:
                out.append(f"{where}: core/ must not import Blender")
            if inside and dst != "core":
                out.append(f"{where}: core/ imports only core/")
        if src in ("blender", "ui") and inside and (dst.startswith("features") or dst == "cli"):
            out.append(f"{where}: {src}/ must not import a feature or the cli")
        if src == "ui" and inside and dst == "blender":
            out.append(f"{where}: ui/ takes Blender's UI objects, not the boundary")
        if src.startswith("features.") and inside and dst.startswith("features.") and dst != src:
            out.append(f"{where}: a feature must not import another feature")
        if inside and imp.target != imp.module:
            private = [n for n in imp.names if n.startswith("_") and not n.startswith("__")]
            if private:
                out.append(f"{where}: takes private name(s) {', '.join(private)} from another module")
    return out


def array_moves_outside_boundary(root: Path) -> list:
    """'module:line' of foreach_get / foreach_set calls outside blender/ (the boundary moves Blender
    data into arrays and back; nothing else does)."""
    out = []
    for mod, path in modules(root).items():
        if layer_of(mod) == "blender":
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Attribute) and node.attr in ("foreach_get", "foreach_set"):
                out.append(f"{mod}:{node.lineno} calls {node.attr}")
    return out


def long_modules(root: Path, limit: int = 400) -> list:
    """Modules over `limit` lines whose docstring does not say why they are one piece ('One piece')."""
    out = []
    for mod, path in modules(root).items():
        text = path.read_text()
        if text.count("\n") > limit:
            doc = ast.get_docstring(ast.parse(text)) or ""
            if "one piece" not in doc.lower():
                out.append(f"{mod}: {text.count(chr(10))} lines and no reason at its top")
    return out
