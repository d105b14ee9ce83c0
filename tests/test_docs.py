"""The README and the pages of docs/: every link reaches a file (and a heading), every path and code name a page
quotes exists, the front page stays short, and the reference pages name every node, every topic and every verb
of the code."""

from __future__ import annotations

import builtins
import importlib
import importlib.util
import os
import pkgutil
import re
import tomllib
from functools import cache
from pathlib import Path
from types import ModuleType

import pytest

import tether_ros
from tether_ros import topics
from tether_ros.cli.main import VERB_MODULES

ROOT = Path(__file__).resolve().parents[1]
PAGES = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))
FRONT_PAGE_MAX_LINES = 150  # a newcomer reads it in five minutes; the reference lives in docs/
LINK = re.compile(r"\]\(([^)\s]+)\)")
CODE_SPAN = re.compile(r"`([^`\s]+)`")
DOTTED_NAME = re.compile(r"([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+)(?:\(.*\))?")
PATH_BASES = (ROOT, ROOT / "tether_ros", ROOT / "tether_ros" / "core", ROOT / "tests")
"""Where a page's path is read from: the repository's root, or short, from the package, the core or the tests."""
NOT_IN_THE_TREE = ("build", "install", "log", ".venv", ".git", "__pycache__")
FILE_SUFFIXES = {"py", "md", "msg", "yaml", "json", "txt", "toml", "cfg", "xml", "bash", "mcap", "parquet", "png"}
GENERATED_PATHS = {
    "bags/demo/": "make demo's bag",
    "bags/demo_plots/": "make demo's plots",
    "bags/CASE_ID/": "a sweep's kept bag",
    "tether_ros/core/lumped/compiled/__pycache__/": "numba's cache",
}
"""Paths the pages name that are not in the source tree (what a run writes), with why."""
PLACEHOLDER = re.compile(r"<\w+>")
"""A part of a path that stands for any name (``tether_ros/core/<model>/spec.py``): one must exist."""
NOT_CODE_NAMES = {
    "tether_ros.scenario": "a bag's custom_data key",
    "tether_ros.scenario_name": "a bag's custom_data key",
    "diagnostics.every": "a node's ROS parameter",
    "rigid_twin.shift": "a sweep file's key",
}
"""Dotted names the pages quote that look like code and are not, with why."""
CLASS_NAME = re.compile(r"(?=.*[a-z])[A-Z][A-Za-z0-9]{3,}")
"""A code span that names a class (``MotionState``, ``TetherShape``), not a constant (``MODELS``) nor a symbol
of a formula (``Mt``)."""
OTHER_PROJECTS_NAMES = {
    "AnyReader": "rosbags",
    "AsyncParameterClient": "rclpy",
    "CVode": "SUNDIALS",
    "Generator": "numpy.random",
    "LocalCluster": "dask.distributed",
    "OdeSolver": "scipy.integrate",
    "Makefile": "a file",
}
"""Class names the pages quote from the libraries the project uses, with whose."""
DEFINITION = re.compile(r"^\s*(?:class|def)\s+(\w+)|^\s*(\w+)\s*(?::[^=\n]+)?=", re.MULTILINE)
NODES = ("dynamics_node", "controller_node", "capture_event_node", "recorder", "player", "foxglove_bridge")


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.DOTALL)
    return {_slug(line.lstrip("#")) for line in text.splitlines() if line.startswith("#")}


def _links(page: Path) -> list[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.DOTALL)
    return [target for target in LINK.findall(text) if not target.startswith(("http://", "https://", "mailto:"))]


@pytest.mark.parametrize("page", PAGES, ids=lambda page: page.name)
def test_every_relative_link_of_a_page_reaches_a_file_and_its_heading(page: Path) -> None:
    broken = []
    for target in _links(page):
        path_part, _, anchor = target.partition("#")
        destination = (page.parent / path_part).resolve() if path_part else page
        if not destination.exists():
            broken.append(f"{target}: no such file")
        elif anchor and destination.suffix == ".md" and anchor not in _anchors(destination):
            broken.append(f"{target}: no heading '{anchor}' in {destination.name}")
    assert broken == []


def test_the_front_page_is_short_and_links_the_reference_pages() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= FRONT_PAGE_MAX_LINES
    for page in ("running", "nodes", "scenarios", "sweeps", "validation", "physics", "extending", "architecture"):
        assert f"(docs/{page}.md)" in readme, page
    for command in ("make demo", "make test", "demo_flexible.yaml", "make sweep-demo"):
        assert command in readme, command


def test_the_nodes_page_names_every_node_and_every_topic() -> None:
    text = (ROOT / "docs" / "nodes.md").read_text(encoding="utf-8")
    assert [node for node in NODES if f"`{node}`" not in text] == []
    assert [topic.name for topic in topics.ALL_TOPICS if f"`{topic.name}`" not in text] == []


def test_every_verb_of_the_command_line_is_documented() -> None:
    text = "\n".join(page.read_text(encoding="utf-8") for page in PAGES)
    verbs = [module.__name__.rsplit(".", 1)[-1] for module in VERB_MODULES]
    assert [verb for verb in verbs if f"tether {verb}" not in text] == []


def test_every_shipped_scenario_family_is_listed_in_the_scenarios_page() -> None:
    text = (ROOT / "docs" / "scenarios.md").read_text(encoding="utf-8")
    stems = sorted(path.stem for path in (ROOT / "scenarios").glob("*.yaml"))
    families = {stem.split("_", 1)[0] for stem in stems}
    assert sorted(family for family in families if f"`{family}_" not in text and f"`{family}.yaml`" not in text) == []


@cache
def _tree_files() -> frozenset[str]:
    """The names of the source tree's files (not what a build or the venv put beside it)."""
    names = set()
    for _, directories, files in os.walk(ROOT):
        directories[:] = [name for name in directories if name not in NOT_IN_THE_TREE]
        names.update(files)
    return frozenset(names)


@cache
def _defined_names() -> frozenset[str]:
    """Every name the source tree defines (a class, a function, an assignment) and every message type."""
    names = {path.stem for path in (ROOT / "msg_defs").rglob("*.msg")} | set(dir(builtins))
    for part in ("tether_ros", "tests", "benchmarks", "scripts"):
        for path in (ROOT / part).rglob("*.py"):
            for match in DEFINITION.finditer(path.read_text(encoding="utf-8")):
                names.add(match.group(1) or match.group(2))
    return frozenset(names)


def unknown_class(span: str) -> bool:
    """A class name a page quotes (alone, or before its attribute: ``StateLayout.pack``) that nothing of the tree
    defines (a class renamed or removed)."""
    name = re.split(r"[.(\[]", span, maxsplit=1)[0]  # a class's attribute, call or item names the class
    return bool(CLASS_NAME.fullmatch(name)) and name not in _defined_names() and name not in OTHER_PROJECTS_NAMES


@cache
def _modules_by_name() -> dict[str, list[str]]:
    """Every module of the package by its last name (``plant``: the run's, the rigid and the lumped one)."""
    modules: dict[str, list[str]] = {}
    for info in pkgutil.walk_packages(tether_ros.__path__, "tether_ros."):
        modules.setdefault(info.name.rsplit(".", 1)[-1], []).append(info.name)
    return modules


@cache
def _scenario_sections() -> frozenset[str]:
    from tether_ros.core.scenario.schema import Scenario

    return frozenset(Scenario.model_fields)


def _submodule(package: ModuleType, name: str) -> bool:
    return importlib.util.find_spec(f"{package.__name__}.{name}") is not None


def _resolves(module: str, names: list[str]) -> bool:
    """Whether ``module.names...`` is a module, an attribute or a dataclass or pydantic field, by import."""
    try:
        target: object = importlib.import_module(module)
    except ImportError:
        return False
    for name in names:
        fields = getattr(target, "__dataclass_fields__", None) or getattr(target, "model_fields", None) or {}
        if hasattr(target, name):
            target = getattr(target, name)
        elif isinstance(target, ModuleType) and hasattr(target, "__path__") and _submodule(target, name):
            target = importlib.import_module(f"{target.__name__}.{name}")
        else:
            # A dataclass or pydantic field without a class-level default resolves; what it holds is a value's.
            return name in fields
    return True


def stale_path(path: str) -> bool:
    """A path a page quotes that is not in the tree: one whose first part is a directory of a base (the root,
    ``tether_ros/``, ``tether_ros/core/``, ``tests/``) must exist there (a glob or a placeholder must match);
    a bare ``.py`` or ``.msg`` file name must be a file of the tree."""
    if path in GENERATED_PATHS:
        return False
    if "/" not in path:
        return bool(re.fullmatch(r"\w+\.(py|msg)", path)) and path not in _tree_files()
    if path.startswith(("/", "~", "$")) or "://" in path:
        return False  # a topic, a home or a variable, an address
    pattern = PLACEHOLDER.sub("*", path).rstrip("/")
    bases = [base for base in PATH_BASES if (base / path.split("/", 1)[0]).is_dir()]
    return bool(bases) and not any(any(base.glob(pattern)) for base in bases)


def stale_name(name: str) -> bool:
    """A ``module.attribute`` a page quotes that does not resolve by import: a full name (``tether_ros.``,
    ``tests.``), or one that starts with the last name of a module of the package (``registry.MODELS``,
    ``scenario.sections.CORE_KEYS``); a scenario key (``tether.model``) and a name of no module of ours (a
    class's attribute, ``np.where``) are left alone."""
    match = DOTTED_NAME.fullmatch(name)
    if match is None or name in NOT_CODE_NAMES:
        return False
    parts = match.group(1).split(".")
    if FILE_SUFFIXES & set(parts[1:]):
        return False  # a file name
    if parts[0] in ("tether_ros", "tests"):
        return not _resolves(parts[0], parts[1:])
    if parts[0] in _scenario_sections() or parts[0] not in _modules_by_name():
        return False
    return not any(_resolves(module, parts[1:]) for module in _modules_by_name()[parts[0]])


def _code_spans(page: Path) -> list[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.DOTALL)
    return CODE_SPAN.findall(text)


@pytest.mark.parametrize("page", PAGES, ids=lambda page: page.name)
def test_every_path_and_code_name_a_page_quotes_exists(page: Path) -> None:
    spans = _code_spans(page)
    assert [span for span in spans if stale_path(span)] == []
    assert [span for span in spans if stale_name(span)] == []
    assert [span for span in spans if unknown_class(span)] == []


FENCED_IMPORT = re.compile(r"^\s*from ((?:tether_ros|tests)[\w.]*) import ([\w, ]+)", re.MULTILINE)
MODULE_RUN = re.compile(r"python -m ((?:tether_ros|tests)[\w.]*)")


def _fenced(page: Path) -> str:
    return "\n".join(re.findall(r"```.*?```", page.read_text(encoding="utf-8"), flags=re.DOTALL))


@pytest.mark.parametrize("page", PAGES, ids=lambda page: page.name)
def test_every_import_and_module_run_in_a_page_s_examples_resolves(page: Path) -> None:
    examples = _fenced(page)
    imported = [
        f"{module}.{name.strip()}"
        for module, names in FENCED_IMPORT.findall(examples)
        for name in names.split(",")
        if name.strip()
    ]
    assert [name for name in imported if stale_name(name)] == []
    assert [module for module in MODULE_RUN.findall(page.read_text(encoding="utf-8")) if stale_name(module)] == []


@pytest.mark.parametrize(
    "span",
    [
        "core/scenario_sections.py",
        "bags/summary.py",
        "live_view.py",
        "core/plant.py",
        "core/integrator.py",
        "tether_ros/bags/synthetic.py",
        "tests/core/lumped/test_invariants.py",
        "tether_ros/core/<model>/registry.py",
        "rigid.STATE_FIELDS",
        "scenario.Coordinates",
        "registry.MODEL",
        "TetherModel",
        "LumpedPlantState",
        "TetherModel.earth",
        "tether_ros.core.run.feedback.unstable_gain",
    ],
)
def test_a_path_or_a_name_that_moved_is_stale(span: str) -> None:
    assert stale_path(span) or stale_name(span) or unknown_class(span)


@pytest.mark.parametrize(
    "span",
    [
        "core/run/plant.py",
        "tether_ros/core/rigid/",
        "run/loop.py",
        "tests/support/",
        "benchmarks/bench_*.py",
        "outputs.py",
        "tether_ros/core/<model>/spec.py",
        "msg_defs/msg/<Message>.msg",
        "registry.MODELS",
        "registry.registered(PENDULUM)",
        "scenario.sections.CORE_KEYS",
        "convert.state_fields",
        "plant.Capability",
        "tether_ros.core.run.feedback.unstable_gains",
        "tests.support.damage",
        "tether.model",
        "np.where",
        "/tether/state",
        "Configuration.model",
        "MotionState",
        "TetherShape",
        "Facility.core()",
        "Mt",
    ],
)
def test_a_path_or_a_name_of_the_tree_is_not_stale(span: str) -> None:
    assert not stale_path(span)
    assert not stale_name(span)
    assert not unknown_class(span)


def test_the_extending_page_names_every_import_contract() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    text = (ROOT / "docs" / "extending.md").read_text(encoding="utf-8")
    section = text.split("## Layers, and how they are enforced\n", 1)[1]
    contracts = [contract["id"] for contract in config["tool"]["importlinter"]["contracts"]]
    assert [contract for contract in contracts if f"`{contract}`" not in section] == []
