"""The package's layers import one way: each subpackage imports only those below it,
and the model, the storage and the measurements import no LAMMPS and no MPI."""

import ast
from pathlib import Path

import granacoustics

PACKAGE = Path(granacoustics.__file__).parent
# what each part of the package may import of the others
ALLOWED = {
    "errors": set(),
    "_lazy": set(),
    "model": {"errors"},
    "engine": {"errors", "model", "_lazy"},
    "storage": {"errors", "model"},
    "measure": {"errors", "model"},
    "runs": {"errors", "model", "engine", "storage", "measure"},
    "view": {"errors", "model", "storage", "measure"},
    "paper": {"errors", "model", "engine", "storage", "measure", "runs"},
    "cli": {"errors", "model", "engine", "storage", "measure", "runs", "paper", "view"},
    "__init__": {"_lazy"},
}
WITHOUT_LAMMPS = ("model", "storage", "measure", "view")


def imports(path):
    """(parts of the package, other top-level modules) that a module imports."""
    part = path.relative_to(PACKAGE).parts[0].removesuffix(".py")
    inside, outside = set(), set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.ImportFrom):
            # relative: resolve against the module's own place in the package
            place = path.relative_to(PACKAGE).parts
            base = place[:-1][: max(0, len(place) - node.level)]
            target = [*base, *(node.module.split(".") if node.module else [])]
            inside.add(target[0] if target else part)
            continue
        else:
            continue
        for name in names:
            top, _, rest = name.partition(".")
            if top == "granacoustics":
                inside.add(rest.split(".")[0] if rest else "__init__")
            else:
                outside.add(top)
    inside.discard(part)
    return part, inside, outside


def test_every_part_imports_only_the_layers_below_it():
    modules = sorted(PACKAGE.rglob("*.py"))
    assert len(modules) > 30
    for path in modules:
        part, inside, _ = imports(path)
        assert inside <= ALLOWED[part], f"{path.relative_to(PACKAGE)} imports {sorted(inside - ALLOWED[part])}"


def test_model_storage_and_measurements_need_no_lammps():
    for part in WITHOUT_LAMMPS:
        for path in (PACKAGE / part).rglob("*.py"):
            _, _, outside = imports(path)
            assert not outside & {"lammps", "mpi4py"}, path


def test_the_public_api_resolves():
    for name in granacoustics.__all__:
        assert getattr(granacoustics, name) is not None, name
