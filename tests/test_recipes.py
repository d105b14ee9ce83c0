"""docs/extending.md's recipes are complete: a new tether model, event kind, control law, message field and
topic run after editing only the files their recipe lists (issue 24: a tether model is a package plus one
registry line, an event kind touches at most 8 files, a control law at most 4).

Each test copies the package (``tether_ros/``, ``msg_defs/``) to a temporary directory, applies the recipe's
edits there programmatically, to the recipe's files alone, and runs a short headless scenario that uses the
new kind or law in a subprocess whose ``PYTHONPATH`` is the copy. An anchor that no longer matches fails the
test naming the file: the edits then need updating with the code they are anchored in. A recipe's files are
those it names from the repository's root (``tether_ros/...``, ``msg_defs/...``, ``docs/...``); the modules
that only read the tables it names by their short paths.

A copy rather than a count derived from the tables: the run proves the whole path (the schema, the build, the
run loop, the bag, the controller node's runtime parameters) takes the new row with no other edit. The tether
model's and the topic's recipes are held both ways: the files they list are exactly the files the copy gains or
edits (the model's: the files its items start with; the toy elastic line of tests/models moved into the package).
The message field's copy also runs the conformance suite's check of every state field (with the tests beside
it), which fails without the recipe's capability step.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from tether_ros import topics
from tether_ros.bags.reader import BagReader
from tether_ros.bags.tables import read_topic
from tether_ros.core import registry
from tether_ros.core.enumerations import EVENT_KINDS
from tether_ros.core.run.control import LAWS
from tether_ros.core.scenario.schema import read_yaml

ROOT = Path(__file__).resolve().parents[1]
EXTENDING = ROOT / "docs" / "extending.md"
MAX_EVENT_KIND_FILES = 8
MAX_CONTROL_LAW_FILES = 4
EVERY_FIELD_CHECK = "test_every_state_message_field_is_filled_but_those_of_capabilities_the_model_lacks"
RUN_TIMEOUT_S = 600
"""A run of a few steps, on a loaded machine."""
PATH = re.compile(r"`((?:tether_ros|msg_defs|docs)/[\w./<>]+\.(?:py|msg|md|txt))`")
ITEM_PATH = re.compile(r"^ *(?:\d+\.|-) `([\w./<>]+\.\w+)`", re.MULTILINE)
"""A file a recipe's item or sub-item starts with: a file the recipe touches (the others it names are read)."""
COPIED = ("tether_ros", "msg_defs")
"""What a recipe's copy holds: the package and its messages."""
TOY_MODEL = ROOT / "tests" / "models" / "elastic_line"
TOY_MODEL_NAME = "elastic_line"


def recipe_files(heading: str) -> set[str]:
    """The files a recipe of docs/extending.md names (its section up to the next heading)."""
    return set(PATH.findall(recipe_section(heading)))


def recipe_section(heading: str) -> str:
    text = EXTENDING.read_text(encoding="utf-8")
    return text.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]


def edit(copy: Path, path: str, anchor: str, insertion: str, *, before: bool = False) -> None:
    """Insert ``insertion`` after (or before) the one occurrence of ``anchor`` in the copy's ``path``."""
    file = copy / path
    text = file.read_text(encoding="utf-8")
    assert text.count(anchor) == 1, f"{path}: the anchor {anchor!r} occurs {text.count(anchor)} times, not once"
    replacement = insertion + anchor if before else anchor + insertion
    file.write_text(text.replace(anchor, replacement), encoding="utf-8")


def replace_once(copy: Path, path: str, old: str, new: str) -> None:
    """Replace the one occurrence of ``old`` in the copy's ``path`` by ``new``."""
    edit(copy, path, old, "")
    file = copy / path
    file.write_text(file.read_text(encoding="utf-8").replace(old, new), encoding="utf-8")


def package_copy(tmp_path: Path) -> Path:
    copy = tmp_path / "copy"
    for part in COPIED:
        shutil.copytree(ROOT / part, copy / part, ignore=shutil.ignore_patterns("__pycache__"))
    return copy


def run_in(copy: Path, *args: str) -> subprocess.CompletedProcess[str]:
    """``tether ARGS`` from the copy (its own modules first on the path)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(copy), os.environ.get("PYTHONPATH", "")])}
    code = "import sys; from tether_ros.cli.main import main; sys.exit(main())"
    return subprocess.run(
        [sys.executable, "-c", code, *args], cwd=copy, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT_S
    )


def python_in(copy: Path, code: str) -> str:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(copy), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, "-c", code], cwd=copy, env=env, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def scenario_file(tmp_path: Path, base: str, **changes: Any) -> Path:
    document = read_yaml((ROOT / "scenarios" / f"{base}.yaml").read_text(encoding="utf-8"))
    document.update(changes)
    path = tmp_path / f"{document['name']}.yaml"
    path.write_text(yaml.safe_dump(document), encoding="utf-8")
    return path


def changed_files(copy: Path) -> set[str]:
    """The copy's files that differ from the repository's, or that it has and the repository has not."""
    changed = set()
    for file in copy.rglob("*"):
        if file.is_file() and "__pycache__" not in file.parts:
            relative = file.relative_to(copy).as_posix()
            original = ROOT / relative
            if not original.is_file() or file.read_bytes() != original.read_bytes():
                changed.add(relative)
    return changed


def add_elastic_line_model(copy: Path) -> None:
    """The toy elastic line of the conformance suite as a shipped model: its package (its plant and its spec,
    imported from their new place) and its entry in the registry."""
    package = copy / "tether_ros" / "core" / TOY_MODEL_NAME
    package.mkdir()
    (package / "__init__.py").write_text('"""The elastic line: point masses on a massless elastic line."""\n')
    for module in ("plant.py", "spec.py"):
        text = (TOY_MODEL / module).read_text(encoding="utf-8")
        (package / module).write_text(text.replace("tests.models.elastic_line.", "tether_ros.core.elastic_line."))
    table = "tether_ros/core/registry.py"
    edit(
        copy,
        table,
        "from tether_ros.core.lumped.spec import LUMPED\n",
        "from tether_ros.core.elastic_line.spec import ELASTIC_LINE\n",
        before=True,
    )
    replace_once(copy, table, "for spec in (RIGID, LUMPED)}", "for spec in (RIGID, LUMPED, ELASTIC_LINE)}")


def test_a_tether_model_runs_after_adding_exactly_the_files_of_its_recipe(tmp_path: Path) -> None:
    section = recipe_section("Add a tether model")
    touched = {path.replace("<model>", TOY_MODEL_NAME) for path in ITEM_PATH.findall(section)}
    copied = {path for path in touched if path.startswith(COPIED)}
    copy = package_copy(tmp_path)
    add_elastic_line_model(copy)
    assert changed_files(copy) == copied
    # Outside the package: the suite's catalogue (its check of every registered model), the import contract
    # (the next test) and the keys table.
    assert touched - copied == {"tests/models/catalogue.py", "pyproject.toml", "docs/scenarios.md"}
    document = read_yaml((ROOT / "scenarios" / "s1_hanging.yaml").read_text(encoding="utf-8"))
    scenario = scenario_file(
        tmp_path, "s1_hanging", name="elastic", duration=50.0, tether={**document["tether"], "model": TOY_MODEL_NAME}
    )
    done = run_in(copy, "sim", str(scenario), "--headless", "-q", "-o", str(tmp_path / "bag"))
    assert done.returncode == 0, done.stderr
    assert set(BagReader(tmp_path / "bag").topics) == {
        topic.name for topic in topics.run_topics("rigid")
    }  # a model without topics of its own
    states = read_topic(tmp_path / "bag", topics.STATE.name)
    steps = round(50.0 / document["control_step"])
    assert list(states.column("step")) == list(range(steps + 1))


def test_every_model_of_the_registry_is_a_package_of_the_core_with_its_spec_and_its_contract() -> None:
    """What the recipe says a model is: ``tether_ros/core/<model>/`` with its entry in ``spec.py``, and in the
    ``tether-models`` contract of pyproject.toml, which keeps the models from importing each other."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    (contract,) = [each for each in config["tool"]["importlinter"]["contracts"] if each["id"] == "tether-models"]
    assert sorted(contract["modules"]) == sorted(f"tether_ros.core.{name}" for name in registry.MODELS)
    for name, spec in registry.MODELS.items():
        assert spec.build.__module__ == f"tether_ros.core.{name}.spec", name
        assert (ROOT / "tether_ros" / "core" / name / "plant.py").is_file(), name


def add_axial_power_field(copy: Path, *, capability: bool = True) -> None:
    """The ``TetherState`` field ``axial_power``, W the axial drive puts in (its force times ``z'``): the rigid
    model's value, and a field of the axial drive's capability (unless ``capability`` is False), which the other
    models lack and leave at 0."""
    edit(
        copy,
        "msg_defs/msg/TetherState.msg",
        "float64 end2_stretched_length",
        "float64 axial_power            # W, the axial force's power on the facility's slide\n",
        before=True,
    )
    edit(
        copy,
        "tether_ros/core/records/outputs.py",
        '    """Osculating elements of the facility (body "facility")."""\n',
        "    axial_power: float = 0.0\n",
    )
    edit(
        copy,
        "tether_ros/core/rigid/outputs.py",
        "        end2_stretched_length=state.z - config.end_coordinate(2),\n",
        "        axial_power=controls.axial_force * state.z_dot,\n",
    )
    if capability:
        edit(copy, "tether_ros/core/run/plant.py", '"axial_work", "axial_force"', ', "axial_power"')


def every_field_check(copy: Path) -> subprocess.CompletedProcess[str]:
    """The conformance suite's check that every model fills every state field but its capabilities' own, run
    on the copy (with the tests beside it, so that the copy's package is the one imported)."""
    shutil.copytree(ROOT / "tests", copy / "tests", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", copy / "pyproject.toml")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(copy), os.environ.get("PYTHONPATH", "")])}
    test = f"tests/models/test_conformance.py::{EVERY_FIELD_CHECK}"
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-n", "0", "-p", "no:cacheprovider", test],
        cwd=copy,
        env=env,
        capture_output=True,
        text=True,
        timeout=RUN_TIMEOUT_S,
        check=False,
    )


@pytest.mark.slow
@pytest.mark.timeout(2 * RUN_TIMEOUT_S)  # a run and a test session, each in a subprocess
def test_a_message_field_is_recorded_after_editing_only_the_files_of_its_recipe(tmp_path: Path) -> None:
    listed = {path.replace("<Message>", "TetherState") for path in recipe_files("Add a message field")}
    copy = package_copy(tmp_path)
    add_axial_power_field(copy)
    assert changed_files(copy) <= listed
    scenario = scenario_file(tmp_path, "s6_loss_circular_50", name="axial_power", duration=50.0)
    done = run_in(copy, "sim", str(scenario), "--headless", "-q", "-o", str(tmp_path / "bag"))
    assert done.returncode == 0, done.stderr
    states = read_topic(tmp_path / "bag", topics.STATE.name)
    power = states.column("axial_power")
    assert np.array_equal(power, states.column("axial_force") * states.column("z_dot"))
    assert (power != 0.0).any()  # the axial reset after the loss drives the facility
    checked = every_field_check(copy)
    assert checked.returncode == 0, checked.stdout


@pytest.mark.slow
@pytest.mark.timeout(RUN_TIMEOUT_S)
def test_a_message_field_of_one_model_without_its_capability_fails_the_conformance_suite(tmp_path: Path) -> None:
    copy = package_copy(tmp_path)
    add_axial_power_field(copy, capability=False)
    checked = every_field_check(copy)
    assert checked.returncode == 1
    assert "axial_power left at 0" in checked.stdout


ENERGY_MESSAGE = """# The tether's energies at a control boundary.

std_msgs/Header header         # stamp = simulation time; frame_id = "eci"
float64 kinetic_energy         # J
float64 potential_energy       # J
"""


def add_energy_topic(copy: Path) -> None:
    """The topic ``/tether/energy``, a new message ``TetherEnergy`` the dynamics node publishes every step."""
    edit(copy, "tether_ros/bags/topics.py", 'SHAPE = "/tether/shape"\n', 'ENERGY = "/tether/energy"\n', before=True)
    table = "tether_ros/topics.py"
    edit(
        copy,
        table,
        "\nALL_TOPICS = ",
        'ENERGY = Topic(names.ENERGY, "tether_msgs/msg/TetherEnergy", _STREAM)\n',
        before=True,
    )
    replace_once(copy, table, "MARKERS, SHAPE)\nDYNAMICS", "MARKERS, SHAPE, ENERGY)\nDYNAMICS")
    replace_once(copy, table, "MARKERS, SHAPE)\n", "MARKERS, SHAPE, ENERGY)\n")
    (copy / "msg_defs" / "msg" / "TetherEnergy.msg").write_text(ENERGY_MESSAGE, encoding="utf-8")
    edit(copy, "msg_defs/CMakeLists.txt", '  "msg/TetherCommand.msg"\n', '  "msg/TetherEnergy.msg"\n')
    edit(
        copy,
        "tether_ros/convert.py",
        "def shape_fields(",
        """def energy_fields(outputs: TetherOutputs, time_ns: int) -> Fields:
    return {
        "header": header_fields(time_ns),
        "kinetic_energy": outputs.kinetic_energy,
        "potential_energy": outputs.potential_energy,
    }


""",
        before=True,
    )
    edit(
        copy,
        "tether_ros/runner/outbox.py",
        "    messages.append((topics.STATE, convert.state_fields(outputs, run.step, time_ns, run.event_count)))\n",
        "    messages.append((topics.ENERGY, convert.energy_fields(outputs, time_ns)))\n",
    )
    node = "tether_ros/nodes/dynamics_node.py"
    edit(copy, node, "    TetherCommand,\n", "    TetherEnergy,\n")
    edit(copy, node, "            topics.SHAPE.name: TetherShape,\n", "            topics.ENERGY.name: TetherEnergy,\n")


def test_a_topic_is_published_and_recorded_after_editing_exactly_the_files_of_its_recipe(tmp_path: Path) -> None:
    listed = {path.replace("<Message>", "TetherEnergy") for path in recipe_files("Add a topic")}
    assert "docs/nodes.md" in listed  # tests/test_docs.py: the page names every topic of the table
    copy = package_copy(tmp_path)
    add_energy_topic(copy)
    assert changed_files(copy) == {path for path in listed if path.startswith(COPIED)}
    scenario = scenario_file(tmp_path, "s1_hanging", name="energies", duration=50.0)
    done = run_in(copy, "sim", str(scenario), "--headless", "-q", "-o", str(tmp_path / "bag"))
    assert done.returncode == 0, done.stderr
    energies = read_topic(tmp_path / "bag", "/tether/energy")
    states = read_topic(tmp_path / "bag", topics.STATE.name)
    assert list(energies.column("kinetic_energy")) == list(states.column("kinetic_energy"))
    assert list(energies.column("potential_energy")) == list(states.column("potential_energy"))
    assert len(states.column("step")) == round(50.0 / 5.0) + 1


def add_mark_event_kind(copy: Path) -> None:
    """The event kind ``mark``: no impulse, a report at its end. The rigid model applies it; the lumped
    model has no impulse for it, and refuses it."""
    # After the last kind, whichever it is: the kinds' table grows at its end.
    *_, last = EVENT_KINDS
    code = len(EVENT_KINDS)
    names = ", ".join(f'"{kind}"' for kind in EVENT_KINDS)
    replace_once(
        copy,
        "tether_ros/core/enumerations.py",
        f"EventKindName = Literal[{names}]",
        f'EventKindName = Literal[{names}, "mark"]',
    )
    request = "msg_defs/msg/PayloadEventRequest.msg"
    (constant,) = re.findall(
        rf"^uint8 KIND_{last.upper()}={code - 1}\b.*\n", (copy / request).read_text(), re.MULTILINE
    )
    edit(copy, request, constant, f"uint8 KIND_MARK={code}\n")
    specs = "tether_ros/core/physics/event_specs.py"
    edit(copy, specs, f"    {last.upper()} = {code - 1}\n", f"    MARK = {code}\n")
    edit(
        copy,
        specs,
        "_RELEASE_KEYS = ",
        '''@dataclass(frozen=True)
class Mark:
    """A mark at ``end``: nothing changes, the event is reported."""

    end: int
    kind: ClassVar[EventKind] = EventKind.MARK

    def __post_init__(self) -> None:
        _check_end(self.end)

    def body_after(self, body: EndBody) -> EndBody:
        return body


def _mark(keys: EventKeys, code: EventKind) -> Mark:
    return Mark(keys.end)


''',
        before=True,
    )
    (row,) = re.findall(rf'^    "{last}": EventKindSpec\(.*\n', (copy / specs).read_text(), re.MULTILINE)
    edit(copy, specs, row, '    "mark": EventKindSpec(EventKind.MARK, Mark, _mark, ()),\n')
    rigid = "tether_ros/core/rigid/events.py"
    edit(
        copy,
        rigid,
        "from tether_ros.core.physics.event_specs import Sever as Sever\n",
        "from tether_ros.core.physics.event_specs import Mark\n",
    )
    edit(
        copy,
        rigid,
        "RIGID_EVENTS: dict[",
        """def apply_marks(
    config: Configuration, state: MotionState, marks: Sequence[Mark], event_id: str = ""
) -> EventOutcome:
    ends = [mark.end for mark in marks]
    report = _report(event_id, EventKind.MARK, ends, (config, state), (config, state), 0.0)
    return EventOutcome(config, state, report)


""",
        before=True,
    )
    edit(copy, rigid, "    Sever: apply_severs,\n", "    Mark: apply_marks,\n")


def test_an_event_kind_runs_after_editing_only_the_files_of_its_recipe(tmp_path: Path) -> None:
    listed = recipe_files("Add an event kind")
    assert len(listed) <= MAX_EVENT_KIND_FILES, sorted(listed)
    assert [path for path in listed if not (ROOT / path).exists()] == []
    copy = package_copy(tmp_path)
    add_mark_event_kind(copy)
    assert changed_files(copy) <= listed
    mark = {"id": "here", "kind": "mark", "end": 1, "time": 20.0}
    rigid = scenario_file(tmp_path, "s1_hanging", name="marked", duration=50.0, events=[mark])
    done = run_in(copy, "sim", str(rigid), "--headless", "-q", "-o", str(tmp_path / "bag"))
    assert done.returncode == 0, done.stderr
    events = read_topic(tmp_path / "bag", topics.EVENTS.name)
    assert list(events.column("id")) == ["here"]
    assert list(events.column("kind")) == [len(EVENT_KINDS)]  # KIND_MARK
    assert list(events.column("mass_change")) == [0.0]
    lumped = scenario_file(tmp_path, "f6_capture_shock", name="marked_lumped", events=[mark])
    refused = run_in(copy, "sim", str(lumped), "--headless", "-q", "-o", str(tmp_path / "refused"))
    assert refused.returncode == 2
    refusal = "events[here].kind: the lumped model cannot apply a mark event (it applies capture, loss, release, sever)"
    assert refusal in refused.stderr
    assert not (tmp_path / "refused").exists()


def add_brake_control_law(copy: Path) -> None:
    """The law ``brake``: a torque against the spin, ``-rate I phi'``, with one gain ``controller.brake.rate``."""
    feedback = "tether_ros/core/run/feedback.py"
    edit(
        copy,
        feedback,
        "def unstable_gains(",
        "@dataclass(frozen=True)\nclass BrakeGains:\n    rate: float = 0.0\n\n\n"
        "def brake_torque(inputs: ControlInputs, gains: BrakeGains, limits: ActuatorLimits) -> float:\n"
        "    torque = -gains.rate * inputs.spin_inertia * inputs.spin_rate\n"
        "    return limit_torque(torque, limits, inputs.motor_rate)\n\n\n",
        before=True,
    )
    control = "tether_ros/core/run/control.py"
    edit(copy, control, "from tether_ros.core.run.feedback import (\n", "    BrakeGains,\n    brake_torque,\n")
    replace_once(
        copy,
        control,
        'ControllerMode = Literal["constant", "spin_rate", "axial_reset"]',
        'ControllerMode = Literal["constant", "spin_rate", "axial_reset", "brake"]',
    )
    edit(
        copy,
        control,
        "    axial_reset: AxialResetGains = field(default_factory=AxialResetGains)\n",
        "    brake: BrakeGains = field(default_factory=BrakeGains)\n",
    )
    edit(
        copy,
        control,
        '\n}\n"""Every control law',
        """
    "brake": ControlLaw(
        gains={
            "brake_rate": Gain(
                "1/s, brake mode's rate", "controller.brake.rate", lambda config: config.brake.rate,
                lambda config, value: replace(config, brake=BrakeGains(value)),
            )
        },
        configure=lambda section: {"brake": BrakeGains(section.brake.rate)},
        to_section=lambda config, section: section["brake"].update(rate=config.brake.rate),
        command=lambda controller, inputs, dt, torque, force: (
            brake_torque(inputs, controller.config.brake, controller.config.limits), force
        ),
    ),""",
        before=True,
    )
    sections = "tether_ros/core/scenario/sections.py"
    edit(
        copy,
        sections,
        "class Controller(Section):\n",
        "class BrakeGains(Section):\n"
        "    rate: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)] = 0.0\n\n\n",
        before=True,
    )
    edit(
        copy,
        sections,
        "    axial_reset: AxialResetGains = AxialResetGains()\n",
        "    brake: BrakeGains = BrakeGains()\n",
    )


def test_a_control_law_runs_after_editing_only_the_files_of_its_recipe(tmp_path: Path) -> None:
    listed = recipe_files("Add a control law")
    assert len(listed) <= MAX_CONTROL_LAW_FILES, sorted(listed)
    assert [path for path in listed if not (ROOT / path).exists()] == []
    copy = package_copy(tmp_path)
    add_brake_control_law(copy)
    assert changed_files(copy) <= listed
    controller = {"modes": ["brake"], "brake": {"rate": 1.0e-3}}
    scenario = scenario_file(tmp_path, "s3_motorised_circular", name="braked", duration=50.0, controller=controller)
    done = run_in(copy, "sim", str(scenario), "--headless", "-q", "-o", str(tmp_path / "bag"))
    assert done.returncode == 0, done.stderr
    commands = read_topic(tmp_path / "bag", topics.COMMAND.name)
    assert set(commands.column("mode")) == {"brake"}
    assert (commands.column("motor_torque") < 0.0).all()  # against the spin
    # The controller node's runtime parameters come from the table: the new gain, checked by the schema.
    tuning = python_in(
        copy,
        f"""
from tether_ros.core.run.build import build_run
from tether_ros.core.run.control import Controller
from tether_ros.core.scenario.schema import load_scenario
from tether_ros.nodes.controller_tuning import SETTERS, TuningRefusedError, tuned
scenario = load_scenario({str(scenario)!r})
controller = Controller(build_run(scenario).controller)
print(SETTERS["modes"].description)
print(SETTERS["brake_rate"].key, tuned(controller, [("brake_rate", 0.5)], scenario).config.brake.rate)
try:
    tuned(controller, [("brake_rate", 2.0)], scenario)
except TuningRefusedError as error:
    print(error)
""",
    )
    modes, taken, refused = tuning.splitlines()
    assert modes == "active controller modes (constant, spin_rate, axial_reset, brake)"
    assert taken == "controller.brake.rate 0.5"
    assert refused.startswith("brake_rate: controller.brake.rate: Input should be less than or equal to 1")


@pytest.mark.parametrize("law", LAWS)
def test_the_nodes_page_describes_every_law_and_its_runtime_parameters(law: str) -> None:
    text = (ROOT / "docs" / "nodes.md").read_text(encoding="utf-8")
    assert f"- `{law}`" in text
    assert [name for name in LAWS[law].gains if f"`{name}`" not in text] == []  # type: ignore[index]
