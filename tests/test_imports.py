"""The library's import graph: layered as declared, acyclic, no private names across modules.

Each layer is a sub-package of ``lra_lib``, lowest first; a module may
import only from its own layer or below:

1. ``core``: the energy-tracked system and the shared numerics;
2. ``elements``: the elements, networks, their parameters and files;
3. ``analysis``: simulation, ledger, steady state, modes, metrics, events,
   clicks, perception, the closed forms, the actuators, the ERM;
4. ``studies``: evaluators, sweeps, grids, files, sensitivity, plots, the
   explorer, the benchmark;
5. the book (``lra_lib.book``) and the command (``lra_lib.cli``), which
   nothing below imports, and neither the other.
"""
import ast
import importlib
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "lra_lib"

ORDER = ["core", "elements", "analysis", "studies", "book", "cli"]
#: Deprecated aliases of moved modules (files at the top): each only re-exports its new home.
ALIASES = {"study": "book", "answers": "book"}
#: The files at the top of the package that belong to no layer.
TOP = ("__init__", "__main__")


def _module(path: Path) -> str:
    """A file's module path below ``lra_lib``: ``"elements.network"``, ``"cli"``."""
    rel = path.relative_to(PACKAGE).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts = parts[:-1]
    return ".".join(parts)


def _unit(path: Path) -> str:
    """The layer (sub-package) a file belongs to, or its name at the top of the package."""
    return _module(path).split(".")[0]


def _files():
    return sorted(p for p in PACKAGE.rglob("*.py"))


def _imports(path: Path, source: str | None = None):
    """(imported module of lra_lib, names) for every import of a file, top level or not.

    The module is dotted below ``lra_lib`` (``"elements.network"``); for
    ``from ..analysis import metrics`` it is ``"analysis"`` with the names.
    """
    tree = ast.parse(path.read_text() if source is None else source)
    package = ["lra_lib", *path.relative_to(PACKAGE).parts[:-1]]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level:
            base = package[: len(package) - (node.level - 1)]
            target = base + (node.module.split(".") if node.module else [])
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("lra_lib"):
            target = node.module.split(".")
        elif isinstance(node, ast.Import):
            out += [(".".join(a.name.split(".")[1:]), ()) for a in node.names
                    if a.name.startswith("lra_lib.")]
            continue
        else:
            continue
        if len(target) == 1:                       # from . import a, b (lra_lib's own)
            out += [(alias.name, ()) for alias in node.names]
        else:
            out.append((".".join(target[1:]), tuple(a.name for a in node.names)))
    return out


def _layer(unit):
    unit = unit.split(".")[0]
    unit = ALIASES.get(unit, unit)
    return unit if unit in ORDER else None


def test_every_module_has_a_layer():
    units = {_unit(p) for p in _files()} - set(TOP)
    unplaced = sorted(u for u in units if _layer(u) is None)
    assert not unplaced, f"modules with no declared layer: {unplaced}"


def test_the_top_of_the_package_holds_only_the_layers():
    # the layers are visible in the tree: nothing at the top but the package's own
    # files and the deprecated aliases
    top = sorted(p.stem for p in PACKAGE.glob("*.py"))
    assert set(top) <= set(TOP) | set(ALIASES), top
    assert {p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__"} \
        == set(ORDER)


def test_every_layer_says_what_it_may_import():
    for layer in ORDER:
        doc = ast.get_docstring(ast.parse((PACKAGE / layer / "__init__.py").read_text()))
        assert doc and ("import" in doc), layer


def _violations(path, source=None):
    """Each import of a file against the layers, as a sentence."""
    unit = _unit(path)
    if unit in TOP or unit in ALIASES:
        return []
    layer = _layer(unit)
    out = []
    for dep, _ in _imports(path, source):
        there = _layer(dep)
        if there is None:
            out.append(f"{path.name} imports {dep}, which has no layer")
        elif ORDER.index(there) > ORDER.index(layer) or {layer, there} == {"book", "cli"}:
            out.append(f"{path.relative_to(PACKAGE)} ({layer}) imports {dep} ({there})")
    return out


@pytest.mark.parametrize("path", _files(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_follow_the_layers(path):
    assert not _violations(path)


@pytest.mark.slow
def test_nothing_below_imports_the_book_or_the_command():
    offenders = [str(p.relative_to(PACKAGE)) for p in _files()
                 if _layer(_unit(p)) in ("elements", "analysis", "studies")
                 and any(d in ("book", "cli", "study", "answers") for d, _ in _imports(p))]
    assert not offenders


@pytest.mark.slow
def test_the_import_graph_has_no_cycle():
    # graphlib's own topological sort finds any cycle, between layers and between modules
    import graphlib

    for level in (_unit, _module):
        graph = {}
        for p in _files():
            unit = level(p)
            if unit not in TOP:
                graph.setdefault(unit, set()).update(
                    d if level is _module else d.split(".")[0] for d, _ in _imports(p)
                    if d.split(".")[0] not in TOP)
        for unit in graph:
            graph[unit].discard(unit)
        graphlib.TopologicalSorter(graph).prepare()      # raises CycleError on a cycle


@pytest.mark.parametrize("path", _files(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_private_names_across_modules(path):
    module = _module(path)
    for dep, names in _imports(path):
        if dep == module:
            continue
        private = [n for n in names if n.startswith("_") and n != "__all__"]
        assert not private, f"{path.name} imports {private} from {dep}"


def test_a_layer_violation_would_be_found():
    # the check on made-up sources: the elements importing a study, the core an element,
    # the book the command
    assert _violations(PACKAGE / "elements" / "parameters.py", "from ..studies.sweep import sweep\n")
    assert _violations(PACKAGE / "core" / "system.py", "from ..elements import network\n")
    assert _violations(PACKAGE / "book" / "study.py", "from ..cli import main\n")
    assert not _violations(PACKAGE / "studies" / "sweep.py",
                           "from ..analysis.ledger import energy_ledger\n")


@pytest.mark.slow
def test_the_command_starts_without_heavy_imports():
    # lra --help builds every parser: it must not import xarray, Dask or matplotlib
    code = ("import sys\nfrom lra_lib.cli import build_parser\nbuild_parser()\n"
            "print(','.join(m for m in ('xarray', 'dask', 'matplotlib', 'distributed', "
            "'SALib', 'control') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == ""


def test_the_parser_lists_agree_with_the_library():
    from lra_lib import actuators, drives, evaluators, haptics, ledger, perception, sensitivity
    from lra_lib import sweep as sweep_module
    from lra_lib import waveforms
    from lra_lib.cli import burst, click, common, sensitivity as cli_sensitivity, simulate, sweep

    assert common.ACTUATOR_NAMES == tuple(actuators.ACTUATORS)
    assert simulate.WAVEFORMS == tuple(drives.DRIVES)
    assert simulate.METHODS == tuple(ledger.METHODS)
    assert burst.KINDS == tuple(haptics.EVENT_KINDS)
    assert burst.CONDITIONS == tuple(perception.CONDITIONS)
    assert sweep.METHODS == tuple(evaluators.METHODS)
    assert sweep.EXPERIMENTS == tuple(sweep_module.EXPERIMENTS)
    assert cli_sensitivity.CASES == tuple(sensitivity.CASES)
    assert click.WAVEFORMS == tuple(waveforms.WAVEFORMS)


def test_deprecated_aliases_still_work():
    with pytest.warns(DeprecationWarning):
        study = importlib.reload(importlib.import_module("lra_lib.study"))
    from lra_lib.book.study import study_parameters
    assert study.study_parameters is study_parameters


@pytest.mark.parametrize("old", ["networks", "sweep", "system", "metrics"])
def test_a_moved_module_keeps_its_old_path_with_a_warning(old):
    import lra_lib

    new = importlib.import_module(f"lra_lib.{lra_lib.MOVED[old]}")
    sys.modules.pop(f"lra_lib.{old}", None)
    with pytest.warns(DeprecationWarning, match=f"lra_lib.{old} is deprecated"):
        module = importlib.import_module(f"lra_lib.{old}")
    assert module is new
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert getattr(lra_lib, old) is new        # the documented name: no warning


def test_every_moved_module_is_where_the_layout_says():
    import lra_lib

    for old, new in lra_lib.MOVED.items():
        assert (PACKAGE / (new.replace(".", "/") + ".py")).is_file(), old
    assert not any((PACKAGE / f"{old}.py").exists() for old in lra_lib.MOVED)
