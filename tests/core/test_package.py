"""The package's shape: stages import only the stages before them, private names stay in their
module, later stages use the study through its package's names, no public function takes more
than 8 parameters, every package is installed, and drawing never goes through pyplot."""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import os
import pkgutil
import subprocess
import sys
import tomllib
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "zonetraj"
# The pipeline's order: a module may import from its own stage and the ones before it.
STAGES = ("errors", "_core", "model", "zones", "planning", "laws", "replay", "study", "cells", "batch", "layout",
          "cli")


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = path.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def stage_of(module: str) -> str:
    return module.split(".")[1]


def imported_modules(path: Path, root: Path = ROOT) -> list[tuple[int, str, list[str]]]:
    """(line, module, imported names) of every import in ``path``, wherever it stands (module
    level, functions, TYPE_CHECKING blocks); relative imports resolved."""
    found = []
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name, []) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            found.append((node.lineno, base, [alias.name for alias in node.names]))
    return found


def backward_imports(path: Path, root: Path = ROOT) -> list[str]:
    """Imports of the zonetraj module ``path`` from a later stage than its own."""
    own = STAGES.index(stage_of(module_name(path, root)))
    return [f"line {line}: {module}" for line, module, _ in imported_modules(path, root)
            if module.startswith("zonetraj.") and STAGES.index(stage_of(module)) > own]


def private_imports(path: Path, root: Path = ROOT, package_code: bool = True) -> list[str]:
    """Imports of ``path`` that take a private name from another module: an underscore name
    defined in a module, or (for package code) a private module outside its own package —
    zonetraj._core is shared by every stage; scripts may benchmark private modules."""
    def is_module(name: str) -> bool:
        relative = root / Path(*name.split("."))
        return relative.with_suffix(".py").is_file() or (relative / "__init__.py").is_file()

    own_package = module_name(path, root).rpartition(".")[0] if package_code else None
    wrong = []
    for line, module, names in imported_modules(path, root):
        if not module.startswith("zonetraj"):
            continue
        wrong += [f"line {line}: {name} from {module}" for name in names
                  if name.startswith("_") and not is_module(f"{module}.{name}")]
        if not package_code:
            continue
        for target in [module] + [f"{module}.{name}" for name in names if is_module(f"{module}.{name}")]:
            parts = target.split(".")
            wrong += [f"line {line}: private module {target}" for depth, part in enumerate(parts)
                      if part.startswith("_") and part != "_core" and ".".join(parts[:depth]) != own_package]
    return wrong


SOURCES = sorted(p for p in PACKAGE.rglob("*.py") if p != PACKAGE / "__init__.py")
SCRIPTS = sorted([*(ROOT / "scripts").rglob("*.py"), *(ROOT / "docs").glob("*.py")])


def test_the_stage_list_covers_the_package():
    assert {stage_of(module_name(p)) for p in SOURCES} == set(STAGES)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_a_stage_imports_only_the_stages_before_it(path):
    """zonetraj/__init__.py, the curated API, is the one module that names every stage."""
    assert not backward_imports(path)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_names_are_imported_across_modules(path):
    assert not private_imports(path)


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_scripts_use_no_private_names(path):
    assert not private_imports(path, package_code=False)


def test_the_import_checks_catch_what_they_forbid(tmp_path):
    """A planning module that imports the study, a private function and another stage's private
    module is caught three times over; its own package's private module is fine."""
    for module in ("zones/_newton.py", "planning/_spline.py", "planning/probe.py"):
        (tmp_path / "zonetraj" / module).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "zonetraj" / module).touch()
    probe = tmp_path / "zonetraj" / "planning" / "probe.py"
    probe.write_text("from zonetraj.study.comparison import compare_modes\n"
                     "from zonetraj.model.dynamics import _snap\n"
                     "from zonetraj.zones._newton import classify\n"
                     "from zonetraj.planning._spline import basis\n")
    assert backward_imports(probe, tmp_path) == ["line 1: zonetraj.study.comparison"]
    assert private_imports(probe, tmp_path) == ["line 2: _snap from zonetraj.model.dynamics",
                                                "line 3: private module zonetraj.zones._newton"]


def test_batch_and_the_cli_use_the_study_through_its_package():
    """zonetraj.study's __all__ is what later stages may use: none imports one of its modules."""
    later = sorted(p for stage in ("batch", "cli") for p in (PACKAGE / stage).rglob("*.py"))
    assert later
    assert not [f"{path.relative_to(ROOT)} line {line}: {module}" for path in later
                for line, module, _ in imported_modules(path) if module.startswith("zonetraj.study.")]


@pytest.mark.parametrize("init", [PACKAGE / "__init__.py", PACKAGE / "study" / "__init__.py"],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_the_type_checkers_names_are_the_lazy_exports(init):
    """A lazily exported name is Any to a type checker but for its import under TYPE_CHECKING:
    that block imports every name of __all__, each the object the package gives."""
    block = next(node for node in ast.parse(init.read_text()).body
                 if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING")
    typed = [(node.module, alias.name) for node in block.body if isinstance(node, ast.ImportFrom)
             for alias in node.names]
    package = importlib.import_module(module_name(init))
    assert sorted(name for _, name in typed) == sorted(package.__all__)
    assert all(getattr(importlib.import_module(module), name) is getattr(package, name) for module, name in typed)


# Parameters one public function may take (self and cls not counted): more, and the settings that
# travel together belong in an options object (zonetraj.study.StudyOptions, SolverOptions, …).
MAX_PARAMETERS = 8
# Every subpackage of zonetraj, found on disk: a new one is checked without being listed here.
CHECKED_PACKAGES = tuple(sorted(m.name for m in pkgutil.iter_modules([str(PACKAGE)], "zonetraj.") if m.ispkg))
# Known offenders, to be emptied as each is fixed (the test fails on an entry that no longer offends).
ALLOWED_LONG = {
}


def public_modules(package: str) -> list[ModuleType]:
    """``package`` and its modules, but private ones (a part starting with _) and __main__."""
    root = importlib.import_module(package)
    names = [m.name for m in pkgutil.walk_packages(root.__path__, package + ".")]
    return [root, *(importlib.import_module(name) for name in names
                    if not any(part.startswith("_") for part in name.split(".")[1:]))]


def public_functions(module: ModuleType) -> Iterator[tuple[str, object]]:
    """(qualified name, function) of every public function and method ``module`` defines,
    explicit ``__init__`` methods included; a dataclass's generated ``__init__`` is its fields,
    a record, not a function's parameters."""
    for name, value in vars(module).items():
        if name.startswith("_") or getattr(value, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(value):
            yield f"{module.__name__}.{name}", value
        elif inspect.isclass(value):
            generated = dataclasses.is_dataclass(value) and value.__dataclass_params__.init
            for attribute, member in vars(value).items():
                if (attribute.startswith("_") and attribute != "__init__") or (attribute == "__init__" and generated):
                    continue
                function = member.__func__ if isinstance(member, (classmethod, staticmethod)) else member
                if inspect.isfunction(function):
                    yield f"{module.__name__}.{name}.{attribute}", function


def parameter_count(function) -> int:
    names = list(inspect.signature(function).parameters)
    return len(names) - (names[:1] in (["self"], ["cls"]))


def long_signatures(package: str) -> dict[str, int]:
    """Qualified name → parameter count of every public function of ``package`` over MAX_PARAMETERS."""
    return {name: count for module in public_modules(package) for name, function in public_functions(module)
            if (count := parameter_count(function)) > MAX_PARAMETERS}


def test_the_signature_check_covers_every_stage():
    """Every stage's package (all but the errors module) is among the checked packages."""
    assert {stage_of(package) for package in CHECKED_PACKAGES} == set(STAGES) - {"errors"}


@pytest.mark.parametrize("package", CHECKED_PACKAGES)
def test_no_public_function_takes_more_than_8_parameters(package):
    found = long_signatures(package)
    assert not {name: count for name, count in found.items() if name not in ALLOWED_LONG}
    assert not [name for name in ALLOWED_LONG if name.startswith(package + ".") and name not in found]


def test_the_signature_check_counts_what_it_should(tmp_path, monkeypatch):
    """A probe package: a 9-parameter function and method are caught; 8 and self, a classmethod's
    cls, a dataclass's fields, private functions and private modules are not."""
    probe = tmp_path / "probe_signatures"
    probe.mkdir()
    (probe / "__init__.py").write_text("")
    (probe / "_hidden.py").write_text("def wide(a, b, c, d, e, f, g, h, i): pass\n")
    (probe / "shapes.py").write_text("""
import dataclasses

def wide(a, b, c, d, e, f, g, h, i): pass
def eight(a, b, c, d, e, f, g, *, h): pass
def _private(a, b, c, d, e, f, g, h, i): pass

class Thing:
    def method(self, a, b, c, d, e, f, g, h): pass
    def wider(self, a, b, c, d, e, f, g, h, i): pass
    @classmethod
    def make(cls, a, b, c, d, e, f, g, h): pass

@dataclasses.dataclass
class Record:
    a: int; b: int; c: int; d: int; e: int; f: int; g: int; h: int; i: int
""")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert long_signatures("probe_signatures") == {"probe_signatures.shapes.wide": 9,
                                                   "probe_signatures.shapes.Thing.wider": 9}


def test_every_package_is_installed():
    """pyproject.toml lists the packages (models/ as zonetraj.models with its MJCF files, and its
    example studies and cells as zonetraj.models.studies and zonetraj.models.cells)."""
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    found = {module_name(init) for init in PACKAGE.rglob("__init__.py")}
    assert set(setuptools["packages"]) == found | {"zonetraj.models", "zonetraj.models.studies",
                                                   "zonetraj.models.cells"}
    assert setuptools["package-dir"] == {"zonetraj.models": "models", "zonetraj.models.studies": "models/studies",
                                         "zonetraj.models.cells": "models/cells"}
    assert setuptools["package-data"] == {"zonetraj.models": ["*.xml", "*.toml"],
                                          "zonetraj.models.studies": ["*.toml"], "zonetraj.models.cells": ["*.toml"]}


def test_the_public_api_resolves_and_import_stays_light():
    """Every name of zonetraj.__all__ and of each stage's __all__ exists; ``import zonetraj``
    imports no stage until a name is used; zonetraj.__all__ and zonetraj.study.__all__, written
    out, name exactly their lazy exports (ruff holds them to the TYPE_CHECKING imports)."""
    code = """
import sys, importlib
import zonetraj
lazy = sorted(set(dir(zonetraj)) - set(vars(zonetraj))) == sorted(zonetraj.__all__)
import zonetraj.study as study
lazy = lazy and sorted(set(dir(study)) - set(vars(study))) == sorted(study.__all__)
light = not any(m.startswith(("zonetraj.model", "zonetraj.laws", "casadi", "toppra")) for m in sys.modules)
for name in zonetraj.__all__:
    getattr(zonetraj, name)
for stage in ("model", "zones", "planning", "laws", "replay", "study", "batch"):
    module = importlib.import_module("zonetraj." + stage)
    for name in module.__all__:
        getattr(module, name)
print(lazy, light, sorted(set(zonetraj.__all__) - set(dir(zonetraj))))
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["True", "True", "[]"], done.stderr


@pytest.mark.parametrize("argv", [
    ["plan", "rpr3", "--start", "100,0,0", "--goal", "0,0,0", "--duration", "2", "--out", "OUT"],
    ["run", "--start", "100,0,0", "--goal", "0,0,0", "--out", "OUT"],
    ["check", "rpr3", "OUT/missing.csv"],
    ["replay", "rpr3", "OUT/missing.csv"],
])
def test_an_input_error_is_refused_before_the_heavy_stages_load(tmp_path, argv):
    """A bad argument is refused with MuJoCo and CasADi loaded (the arm is read) but not toppra,
    SciPy's interpolation or matplotlib, which made every error wait another second."""
    argv = [str(tmp_path) if a == "OUT" else a.replace("OUT", str(tmp_path)) for a in argv]
    code = f"""
import sys
from zonetraj.cli import main
status = main({argv!r})
heavy = sorted(m for m in ("toppra", "ruckig", "scipy.interpolate", "matplotlib") if m in sys.modules)
print(status, heavy)
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split(maxsplit=1) == ["2", "[]\n"], done.stdout + done.stderr
    assert done.stderr.startswith("zonetraj: error: ") and done.stderr.count("\n") == 1, done.stderr


def test_figures_leave_pyplot_alone(tmp_path):
    """pyplot's global figure registry is not thread-safe, and a backend chosen by a library would
    override the user's: zonetraj never imports pyplot (toppra does, without choosing a backend),
    and drawing and saving a figure leaves the user's backend and pyplot's registry as they were."""
    assert not [p for p in SOURCES for _, module, names in imported_modules(p)
                if module == "matplotlib.pyplot" or (module == "matplotlib" and "pyplot" in names)]
    code = """
import sys, pkgutil, importlib
import matplotlib
matplotlib.use("svg")  # the user's choice
import zonetraj
for module in pkgutil.walk_packages(zonetraj.__path__, "zonetraj."):
    if not module.name.endswith("__main__"):
        importlib.import_module(module.name)
import numpy as np
from zonetraj._core.files import save_png
from zonetraj.laws import MotionLaw
from zonetraj.laws.plots import law_figure
from zonetraj.model import load_robot
robot = load_robot("rpr3")
t = np.linspace(0, 1, 11)[:, None]
q, qd, qdd = 0.1 + t * [1, 0.1, 0.2], np.tile([1, 0.1, 0.2], (11, 1)), np.zeros((11, 3))
law = MotionLaw.from_samples(robot, (t[:, 0], q, qd, qdd), method="test")
written = save_png(law_figure(law, robot), sys.argv[1]).stat().st_size > 10_000
import matplotlib.pyplot as plt
print(written, matplotlib.get_backend(), plt.get_fignums())
"""
    done = subprocess.run([sys.executable, "-c", code, str(tmp_path / "law.png")], capture_output=True, text=True,
                          env={**os.environ, "MPLBACKEND": ""})
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["True", "svg", "[]"]
