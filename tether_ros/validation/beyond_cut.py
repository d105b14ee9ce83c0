"""V7, outside the three papers: a hanging lumped tether cut at its root (issue 27), against the release rule.

V1's tether (L / R = 1e-3) in Dyneema on the lumped model (``v7_hanging_cut``) hangs along the local vertical,
turning rigidly at the orbit rate ``n``; its upper sub-span's root segment breaks at t = 0. The free chain (the
line beyond that segment's middle and end 1's body) leaves with the rigid rotation's velocity, so its centre of
mass, at ``R + h``, is the perigee of its orbit and V1's two-body closed form gives its apogee,
``R (1 + h / R)^4 / (2 - (1 + h / R)^3)`` (``R + 7 h`` to first order: the 7 L rule). ``h`` is taken twice: the
lumped chain's own (its point masses on the unstretched line: what separates the run from it is the gravity
gradient's stretch of the line, centimetres) and the rigid rod's of the same material (the line from the broken
segment's middle to the tip, and the end body: the lumping's first moment exceeds the rod's by ``m_seg L0 / 8``,
an O(1/N^2) of the rise).
"""

from __future__ import annotations

from pathlib import Path

from tether_ros.core.physics.orbits import EARTH_RADIUS_M
from tether_ros.validation.beyond_break import KM, released_orbit
from tether_ros.validation.beyond_release import exact_apsis
from tether_ros.validation.checks import Absolute, CaseResult, Check, Relative
from tether_ros.validation.data import RunSet
from tether_ros.validation.definition import CaseDefinition
from tether_ros.validation.markdown import markdown_table
from tether_ros.validation.runs import RunSpec, scenario_spec

CUT = "v7_hanging_cut"
ORBIT_RADIUS_M = 6_870_000.0
"""R: the facility's, at the centre of mass (equal ends)."""
HALF_LENGTH_M = 6870.0
SEGMENTS = 10
LINE_DENSITY_KG_PER_M = 970.0 * 62.83e-6
END_BODY_KG = 1000.0
STRETCH = Absolute(0.25)
"""m of the apogee: eight times the sub-span's stretch under the gravity gradient (2.6 cm, the run's summary),
the rule's slope being 7.05 here and the chain's centre moving by less than the whole stretch."""
MASS = Relative(1e-12)
"""The released mass against ``(N - 1/2) m_seg + M``: the same point masses summed, rounding only."""
RULE_SOURCE = "V1's two-body closed form (Cosmo & Lorenzini 1997's 7 L rule to first order)"


def v7_specs(directory: Path) -> tuple[RunSpec, ...]:
    return (scenario_spec(directory, CUT),)


def segment_mass() -> float:
    """kg, m_seg of the line."""
    return LINE_DENSITY_KG_PER_M * HALF_LENGTH_M / SEGMENTS


def chain_height() -> tuple[float, float]:
    """(m, kg) the free chain's centre above the facility and its mass, from its point masses on the unstretched
    line: nodes 1 to N - 1 carry a segment's mass each (node 1 half of the broken root segment's), the tip half a
    segment and the end body."""
    rest, mass = HALF_LENGTH_M / SEGMENTS, segment_mass()
    masses = [mass] * (SEGMENTS - 1) + [0.5 * mass + END_BODY_KG]
    total = sum(masses)
    return sum(m * (index + 1) * rest for index, m in enumerate(masses)) / total, total


def rod_height() -> float:
    """m, the centre of the rigid rod of the same material: the line from the broken segment's middle, L0 / 2, to
    the tip, and the end body there."""
    low, line = 0.5 * HALF_LENGTH_M / SEGMENTS, LINE_DENSITY_KG_PER_M
    mass = line * (HALF_LENGTH_M - low) + END_BODY_KG
    return (0.5 * line * (HALF_LENGTH_M**2 - low**2) + END_BODY_KG * HALF_LENGTH_M) / mass


def rise(height: float) -> float:
    """m, the apogee above R of a body released at ``R + height`` moving at ``(R + height) n``."""
    return exact_apsis(ORBIT_RADIUS_M, height) - ORBIT_RADIUS_M


def lumping_offset() -> float:
    """m of the apogee: the lumped chain's first moment over the rod's (``m_seg L0 / 8``) times the rule's slope."""
    height, mass = chain_height()
    slope = (rise(height + 1.0) - rise(height - 1.0)) / 2.0
    return slope * segment_mass() * (HALF_LENGTH_M / SEGMENTS) / 8.0 / mass


def evaluate_v7(runs: RunSet, out: Path) -> CaseResult:
    released = released_orbit(runs[CUT])
    ours = None if released is None else released[1] * KM + EARTH_RADIUS_M - ORBIT_RADIUS_M
    height, mass = chain_height()
    rod = rod_height()
    checks = [
        Check("released mass (kg)", "(N - 1/2) m_seg + M, the free chain's points", mass,
              None if released is None else released[2], MASS, value_format=".6f"),
        Check("upper piece: apogee above R (m)", f"{RULE_SOURCE}, h the chain's centre ({height:,.3f} m)",
              rise(height), ours, STRETCH, value_format=".3f"),
        Check("upper piece: apogee above R (m), the rod", f"{RULE_SOURCE}, h the rigid rod's centre ({rod:,.3f} m)",
              rise(rod), ours, Absolute(lumping_offset() + STRETCH.bound), value_format=".3f"),
    ]  # fmt: skip
    rows = [
        ["the free chain's centre (rule)", f"{height:,.3f}", f"{rise(height):,.3f}"],
        ["the rigid rod's centre (rule)", f"{rod:,.3f}", f"{rise(rod):,.3f}"],
        ["ours (the run's released body)", "-", "-" if ours is None else f"{ours:,.3f}"],
    ]
    notes = (
        "The chain's point masses put its centre m_seg L0 / 8 / M_chain = "
        f"{segment_mass() * HALF_LENGTH_M / SEGMENTS / 8.0 / mass:.3f} m above the rod's of the same material: "
        f"{lumping_offset():.2f} m of the apogee at N = {SEGMENTS}, falling as 1/N². The run's centre is a few "
        "centimetres higher still: the gravity gradient's stretch (0.026 m over the sub-span).",
    )
    table = markdown_table(["centre of mass", "h above R (m)", "apogee above R (m)"], rows)
    return CaseResult(
        "V7", "a hanging lumped tether cut at its root, against the release rule",
        f"{CUT}.yaml: V1's tether (L / R = 1e-3) in Dyneema on the lumped model, {SEGMENTS} segments a sub-span, "
        "hanging at the orbit rate; the upper sub-span's root segment breaks at t = 0.",
        tuple(checks), (), notes, (table,), outside=RULE_SOURCE,
    )  # fmt: skip


CASES = (CaseDefinition("V7", v7_specs, evaluate_v7),)
