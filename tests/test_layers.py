"""The package's import contract, on packages: each package of ``fjdsc`` sits in one layer and imports only
its own layer's packages (its own modules, or a sibling's) and those below; no controller's internals outside
``fjdsc/controllers/``; nothing imports the command line.

Every module is parsed (``ast``) and each ``import`` and ``from ... import`` (also under ``if TYPE_CHECKING``)
resolved to a module name; a module belongs to the package ``fjdsc.<name>`` it sits in (a top-level module is
its own package). Layers, lowest first:

0. infrastructure any layer may use: errors, validation, schema_types (the config vocabulary), files (atomic
   writes, run folders, safe YAML), _resources (bundled files), _extras (optional dependencies), native (C from
   CasADi);
1. model (rigid dynamics, regressor, base parameters);
2. plant (eqs. 1-2), reference (q_d, tau_ext), loop_effects (what lies between law and plant);
3. controllers; 4. simulation; 5. runs (metrics, run files, plots of one run);
6. config (a file into typed sections) and experiment (sections into objects, and the run);
7. applications: compare, analysis, study, viewer, report (the document model);
8. paper (the paper's section 4); 9. cli.

Within a layer two packages may import each other only where ``SIBLING_IMPORTS`` says so.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "fjdsc"

LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "validation", "schema_types", "files", "_resources", "_extras", "native"),
    ("model",),
    ("plant", "reference", "loop_effects"),
    ("controllers",),
    ("simulation",),
    ("runs",),
    ("config", "experiment"),
    ("compare", "analysis", "study", "viewer", "report"),
    ("paper",),
    ("cli",),
)
#: (importer, imported) packages of one layer allowed to depend on each other (one way).
SIBLING_IMPORTS = {("experiment", "config"), ("config", "schema_types"), ("files", "errors"),
                   ("validation", "errors"), ("schema_types", "errors"), ("schema_types", "validation"),
                   ("_resources", "errors"), ("_extras", "errors"), ("native", "errors"), ("schema_types", "files"),
                   ("plant", "validation"), ("loop_effects", "plant"), ("loop_effects", "reference"),
                   ("analysis", "compare"), ("report", "runs")}
#: What code outside fjdsc/controllers/ may import from it: the package's public names and the interface.
PUBLIC_CONTROLLER_MODULES = ("fjdsc.controllers", "fjdsc.controllers.base", "fjdsc.controllers.plugin",
                             "fjdsc.controllers.dsc.schedule", "fjdsc.controllers.dsc.section",
                             "fjdsc.controllers.dsc.build",
                             "fjdsc.controllers.dsc.tuning.suggest", "fjdsc.controllers.dsc.tuning.defaults")
PUBLIC_CONTROLLER_NAMES = {"AdaptiveDSC", "DSCGains", "ThetaHat", "Controller", "LawOutput", "Measurement",
                           "ReferenceSample", "StateBlock", "CONTROLLER_TYPES", "DEFAULT_TYPE", "controller_class"}


def module_name(path: Path) -> str:
    """``fjdsc/simulation/compiled/graph.py`` -> ``fjdsc.simulation.compiled.graph``; a package's ``__init__`` -> the
    package."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(source: str, module: str, is_package: bool) -> list[tuple[str, tuple[str, ...]]]:
    """(imported module, names imported from it) for every import statement of a module's source."""
    package = module if is_package else module.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(a.name, ()) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            found.append((name, tuple(a.name for a in node.names)))
    return [(name, names) for name, names in found if name == "fjdsc" or name.startswith("fjdsc.")]


def package_of(module: str) -> str | None:
    """The package ``fjdsc.<name>`` a module sits in, as ``<name>`` (None for the package root)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "fjdsc" else None


def layer_of(module: str) -> int | None:
    """The layer index of a module's package (None for the package root or a package in no layer)."""
    package = package_of(module)
    for index, packages in enumerate(LAYERS):
        if package in packages:
            return index
    return None


def violations(module: str, source: str, is_package: bool = False) -> list[str]:
    """What breaks the contract in one module's source (empty when nothing does)."""
    out = []
    own = layer_of(module)
    inside_controllers = module == "fjdsc.controllers" or module.startswith("fjdsc.controllers.")
    for name, names in imports(source, module, is_package):
        if name == "fjdsc.cli.main" or (name == "fjdsc" and "cli" in names):
            out.append(f"{module} imports the command line (fjdsc.cli.main)")
        if not inside_controllers and name.startswith("fjdsc.controllers"):
            if name not in PUBLIC_CONTROLLER_MODULES:
                out.append(f"{module} imports the controller internals {name}")
            elif name == "fjdsc.controllers" and set(names) - PUBLIC_CONTROLLER_NAMES - {"base"}:
                out.append(f"{module} imports {sorted(set(names) - PUBLIC_CONTROLLER_NAMES)} from fjdsc.controllers")
        target = layer_of(name)
        if name == "fjdsc" and names:  # `from fjdsc import x`: x is a module of the package or a public name
            target = max((layer_of(f"fjdsc.{n}") or 0) for n in names)
        if own is not None and target is not None and target > own:
            out.append(f"{module} (layer {own}) imports {name} (layer {target}): a back-arrow")
        mine, theirs = package_of(module), package_of(name)
        if (own is not None and target == own and mine != theirs and theirs is not None
                and (mine, theirs) not in SIBLING_IMPORTS):
            out.append(f"{module} imports {name}: a sibling package of layer {own} not in SIBLING_IMPORTS")
    return out


def package_modules() -> list[tuple[str, Path]]:
    """Every module of the package but its entry points, with its file."""
    return sorted((module_name(p), p) for p in PACKAGE.rglob("*.py"))


def test_every_module_has_a_layer():
    """Each module of fjdsc is placed in a layer (a new module must be placed before it can be checked)."""
    unplaced = [m for m, _ in package_modules() if m != "fjdsc" and layer_of(m) is None]
    assert len(package_modules()) > 100, "the check sees too few modules"
    assert not unplaced, f"modules in no layer of tests/test_layers.py: {unplaced}"


def test_no_module_breaks_the_layers_or_imports_controller_internals():
    """No module imports a layer above its own, fjdsc.cli.main, or (outside controllers/) a controller's own modules."""
    found = []
    for module, path in package_modules():
        found += violations(module, path.read_text(encoding="utf-8"), path.name == "__init__.py")
    assert not found, "\n".join(found)


def test_public_api_names_no_controller_internals():
    """The package root's lazy exports point at fjdsc.controllers (or its interface), not at a controller's modules."""
    source = (PACKAGE / "__init__.py").read_text(encoding="utf-8")
    targets = re.findall(r'"(fjdsc\.controllers[\w.]*)"', source)
    assert targets, "fjdsc/__init__.py names no controller module: the check sees nothing"
    assert set(targets) <= set(PUBLIC_CONTROLLER_MODULES), targets


@pytest.mark.parametrize("module, source, what", [
    ("fjdsc.paper.figures", "from ..controllers.dsc_law import dsc_law\n", "internals"),
    ("fjdsc.runs.files", "from fjdsc.controllers.dsc.controller import AdaptiveDSC\n", "internals"),
    ("fjdsc.experiment.build", "from fjdsc.controllers import gain_values\n", "from fjdsc.controllers"),
    ("fjdsc.model.rigid", "from ..plant import FlexibleJointPlant\n", "back-arrow"),
    ("fjdsc.controllers.base", "from ..simulation import simulate\n", "back-arrow"),
    ("fjdsc.paper.runs", "from .. import cli\n", "command line"),
    ("fjdsc.study.plan", "from fjdsc.viewer.scene import Scene\n", "sibling"),
    ("fjdsc.simulation", "from fjdsc.runs.metrics import Metrics\n", "back-arrow"),
    ("fjdsc.errors", "import fjdsc.model.rigid\n", "back-arrow"),
])
def test_the_check_catches_a_violation(module, source, what):
    """The checker flags a planted back-arrow, a controller internal and an import of the CLI."""
    found = violations(module, source)
    assert any(what in v for v in found), found


def test_the_check_passes_what_is_allowed():
    """Imports down the layers and of the controllers' public names are not flagged."""
    source = ("from .controllers import AdaptiveDSC, DSCGains\nfrom .controllers.base import StateBlock\n"
              "from .model.rigid import RigidModel\nfrom .errors import ConfigError\n")
    assert violations("fjdsc.experiment.build", source) == []


#: The most lines a module of fjdsc may have: small modules, one concept each.
MAX_MODULE_LINES = 400


def test_every_module_stays_small():
    """Every module of fjdsc has at most MAX_MODULE_LINES lines."""
    sizes = {module: len(path.read_text(encoding="utf-8").splitlines()) for module, path in package_modules()}
    assert len(sizes) > 100, "the check sees too few modules"
    assert not {m: n for m, n in sizes.items() if n > MAX_MODULE_LINES}
