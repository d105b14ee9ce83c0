"""V6, outside the three papers: TSS-1R's tether break (1996-02-25), a rigid cut at the Shuttle end.

The satellite hung 19,695 m above the Shuttle when the tether broke near the top of the deployer boom; it flew off
with the whole deployed tether trailing below it. ``v6_tss1r_cut`` cuts the rigid model's upper sub-span at its
root (``at = 0``): the satellite and the tether leave as one rigid rod, from the Shuttle's flown 291 x 299 km orbit
at its apogee. The same cut at the orbit's other phases and from a circular orbit show what the assumed phase does.
``v6_tss1r_release`` releases the satellite alone from a circular orbit, the single-body rule the issue quotes. The
inputs and their sources are in the scenario files and docs/validation.md.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tether_ros.bags import topics
from tether_ros.core.physics.orbits import EARTH_RADIUS_M
from tether_ros.validation import figures
from tether_ros.validation.checks import Absolute, CaseResult, Check, FigureFile, Relative
from tether_ros.validation.data import RunData, RunSet
from tether_ros.validation.definition import CaseDefinition
from tether_ros.validation.markdown import markdown_table
from tether_ros.validation.runs import RunSpec, scenario_spec

CUT, RELEASE = "v6_tss1r_cut", "v6_tss1r_release"
SOURCE = "TSS-1R, STS-75 (1996): Stone et al., Geophys. Res. Lett. 25 (1998); the TBS satellite encyclopedia"
KM = 1000.0
FLOWN_SATELLITE_KM = (316.0, 413.0)
"""Perigee and apogee altitudes of the satellite's orbit after the break (TBS satellite encyclopedia, TSS 1R)."""
FLOWN_SHUTTLE_KM = (291.0, 299.0)
"""The Shuttle's after the break (the same); the cut's system starts on it (the scenario says why)."""
SINGLE_BODY_KM = (315.0, 435.0)
"""A rigid release of the satellite alone from a circular orbit, as issue 27 quotes it ("about")."""
CIRCULAR_ALTITUDE_KM = 295.0
"""The issue's Shuttle "near 295 km" on a circular orbit: the release's start, and the cut's for comparison."""
SEPARATION_MILES_PER_ORBIT = 420.0
"""NASA STS-75 Mission Control Status Report 8 (1996-02-25): "separating from Columbia at a rate of 420 miles each
90 minute orbit" (statute miles): shown beside ours, not checked (a status report's round figure)."""
STATUTE_MILE_M = 1609.344
SATELLITE_MASS_KG = 518.0
TETHER_DENSITY_KG_PER_M = 8.2e-3
"""Assumed (docs/validation.md): the scenario's material density times its cross-section."""
DEPLOYED_M = 19_695.0
QUOTED = Absolute(2.0)
"""km: the flown apsides are quoted to the km and the issue's "about"; 2 km is that rounding on both sides."""
MASS = Relative(1e-9)
"""The released mass against satellite + deployed length x density: the exact line integral, rounding only."""
PHASES_DEG = (0.0, 90.0, 270.0)
"""The Shuttle's true anomaly at the break in the comparison runs (the case's own is 180, its apogee)."""
CIRCULAR_CUT = f"{CUT}_circular"


def _phase_key(degrees: float) -> str:
    return f"{CUT}_at_{degrees:03.0f}deg"


def at_phase(spec: RunSpec, degrees: float) -> RunSpec:
    """The cut with the Shuttle at true anomaly ``degrees`` on the same orbit at the break."""
    scenario = spec.scenario
    orbit = scenario.initial_state.com_orbit
    assert orbit is not None  # v6_tss1r_cut gives its start as the centre of mass's orbit
    key = _phase_key(degrees)
    start = scenario.initial_state.model_copy(
        update={"com_orbit": orbit.model_copy(update={"true_anomaly": math.radians(degrees)})}
    )
    return RunSpec(key, scenario.model_copy(update={"name": key, "initial_state": start}))


def from_circular(spec: RunSpec) -> RunSpec:
    """The cut from a circular orbit at :data:`CIRCULAR_ALTITUDE_KM` (the issue's)."""
    scenario = spec.scenario
    orbit = scenario.initial_state.com_orbit
    assert orbit is not None
    radius = EARTH_RADIUS_M + CIRCULAR_ALTITUDE_KM * KM
    circular = orbit.model_copy(update={"perigee_radius": radius, "apogee_radius": radius, "true_anomaly": 0.0})
    start = scenario.initial_state.model_copy(update={"com_orbit": circular})
    return RunSpec(CIRCULAR_CUT, scenario.model_copy(update={"name": CIRCULAR_CUT, "initial_state": start}))


def v6_specs(directory: Path) -> tuple[RunSpec, ...]:
    cut = scenario_spec(directory, CUT)
    variants = tuple(at_phase(cut, degrees) for degrees in PHASES_DEG)
    return (cut, scenario_spec(directory, RELEASE), *variants, from_circular(cut))


def _altitudes_km(perigee_radius: float, apogee_radius: float) -> tuple[float, float]:
    return (perigee_radius - EARTH_RADIUS_M) / KM, (apogee_radius - EARTH_RADIUS_M) / KM


def released_orbit(run: RunData) -> tuple[float, float, float] | None:
    """(perigee km, apogee km, mass kg) of the released body, from its first /tether/released row."""
    if not run.has(topics.RELEASED):
        return None
    table = run.table(topics.RELEASED)
    perigee, apogee = table.column("orbit.perigee_radius")[0], table.column("orbit.apogee_radius")[0]
    return (*_altitudes_km(float(perigee), float(apogee)), float(table.column("mass")[0]))


def separation_per_orbit_miles(run: RunData) -> float | None:
    """Statute miles the released body falls behind the facility over one of the facility's orbits after the cut:
    the angle its longer period loses, ``2 pi (1 - T_facility / T_body)``, along the facility's semi-major axis."""
    if not run.has(topics.RELEASED) or not run.has(topics.ORBIT):
        return None
    body = float(run.table(topics.RELEASED).column("orbit.semi_major_axis")[0])
    rows = run.orbit("facility")
    if len(rows.time_s) == 0:
        return None
    facility = float(rows.column("semi_major_axis")[-1])
    period_ratio = (facility / body) ** 1.5
    return 2.0 * math.pi * (1.0 - period_ratio) * facility / STATUTE_MILE_M


def shuttle_orbit(run: RunData) -> tuple[float, float] | None:
    """(perigee km, apogee km) of the facility's orbit after the event, from /tether/orbit's last row."""
    if not run.has(topics.ORBIT):
        return None
    rows = run.orbit("facility")
    if len(rows.time_s) == 0:
        return None
    return _altitudes_km(float(rows.column("perigee_radius")[-1]), float(rows.column("apogee_radius")[-1]))


def _mean(pair: tuple[float, float] | tuple[float, float, float] | None) -> float | None:
    return None if pair is None else 0.5 * (pair[0] + pair[1])


def _at(values: tuple[float, ...] | None, index: int) -> float | None:
    return None if values is None else values[index]


def evaluate_v6(runs: RunSet, out: Path) -> CaseResult:
    cut, alone = released_orbit(runs[CUT]), released_orbit(runs[RELEASE])
    shuttle = shuttle_orbit(runs[CUT])
    checks = [
        Check("released mass (kg)", f"satellite {SATELLITE_MASS_KG:g} kg + {DEPLOYED_M:,.0f} m × 8.2 g/m",
              SATELLITE_MASS_KG + DEPLOYED_M * TETHER_DENSITY_KG_PER_M, _at(cut, 2), MASS, value_format=".4f"),
        Check("satellite + tether: perigee (km)", f"316, flown ({SOURCE})", FLOWN_SATELLITE_KM[0], _at(cut, 0),
              QUOTED, value_format=".1f"),
        Check("satellite + tether: apogee (km)", f"413, flown ({SOURCE})", FLOWN_SATELLITE_KM[1], _at(cut, 1),
              QUOTED, value_format=".1f"),
        Check("satellite + tether: mean altitude (km)", f"(316 + 413) / 2, flown ({SOURCE})",
              _mean(FLOWN_SATELLITE_KM), _mean(cut), QUOTED, value_format=".1f"),
        Check("Shuttle after: perigee (km)", f"291, flown ({SOURCE})", FLOWN_SHUTTLE_KM[0], _at(shuttle, 0),
              QUOTED, value_format=".1f"),
        Check("Shuttle after: apogee (km)", f"299, flown ({SOURCE})", FLOWN_SHUTTLE_KM[1], _at(shuttle, 1),
              QUOTED, value_format=".1f"),
        Check("satellite alone: perigee (km)", "about 315, a rigid single-body release from 295 km circular "
              "(issue 27)", SINGLE_BODY_KM[0], _at(alone, 0), QUOTED, value_format=".1f"),
        Check("satellite alone: apogee (km)", "about 435, a rigid single-body release from 295 km circular "
              "(issue 27)", SINGLE_BODY_KM[1], _at(alone, 1), QUOTED, value_format=".1f"),
    ]  # fmt: skip

    def cells(values: tuple[float, ...] | None) -> list[str]:
        return ["-", "-"] if values is None else [f"{values[0]:.1f}", f"{values[1]:.1f}"]

    def within(values: tuple[float, ...] | None) -> str:
        if values is None:
            return "-"
        close = all(abs(values[i] - FLOWN_SATELLITE_KM[i]) <= QUOTED.bound for i in (0, 1))
        return "yes" if close else "no"

    circular = released_orbit(runs[CIRCULAR_CUT])
    rows = [
        ["satellite + tether (flown)", *cells(FLOWN_SATELLITE_KM), "", "the tracked satellite"],
        ["satellite + tether (ours: the cut at the Shuttle's apogee)", *cells(cut), within(cut),
         "the rod's centre of mass; the case"],
    ]  # fmt: skip
    for degrees in PHASES_DEG:
        orbit = released_orbit(runs[_phase_key(degrees)])
        rows.append([f"the same cut at the Shuttle's true anomaly {degrees:.0f} deg", *cells(orbit), within(orbit),
                     "perigee" if degrees == 0.0 else ""])  # fmt: skip
    rows += [
        [f"the same cut from {CIRCULAR_ALTITUDE_KM:.0f} km circular", *cells(circular), within(circular), ""],
        [f"satellite alone (ours: release from {CIRCULAR_ALTITUDE_KM:.0f} km circular)", *cells(alone), "",
         "the tether left on the Shuttle"],
        ["satellite alone (issue 27)", *cells(SINGLE_BODY_KM), "", "about"],
        ["Shuttle (flown)", *cells(FLOWN_SHUTTLE_KM), "", ""],
        ["Shuttle (ours, after the cut)", *cells(shuttle), "", "started on the flown orbit with the satellite"],
    ]  # fmt: skip
    separation = separation_per_orbit_miles(runs[CUT])
    separation_text = "-" if separation is None else f"{separation:.0f}"
    notes = (
        "The cut's system starts on the Shuttle's flown 291 x 299 km orbit (the Shuttle is 99.4 % of the mass) at "
        "its apogee, the tether hanging along the local vertical and turning with it, the satellite 19,695 m above "
        "the Shuttle; the cut (or release) is at t = 0. Altitudes are radii less the equatorial radius, 6,378.137 "
        "km. The cut carries the tether's 161.5 kg with the satellite: the rod's centre is 17.4 km above the "
        "Shuttle instead of 19.7 km, which lowers the apogee by about 17 km against the single-body release, as "
        "flown.",
        "Why the phase: to first order the released body's orbit is the Shuttle's plus the cut's own relative orbit "
        "(Hill's equations: a body let go d above, at the orbit's rate, rises to 7 d above half an orbit later). The "
        "cut gives 3 d = 52 km of apsis spread (its eccentricity times the semi-major axis), the Shuttle's orbit 4 "
        "km; the flown satellite's is 48.5 km. Only a break near the Shuttle's apogee subtracts the two, so the "
        "flown apsides themselves point to it; the break's phase is in none of the sources searched (its time, "
        "7:30 p.m. CST, is in NASA's STS-75 Mission Control Status Report 8), so it is assumed, and the table shows "
        "the same cut at the other phases and from a circular orbit, which miss by 4 to 8 km. The semi-major axis "
        "does not depend on the phase.",
        f"Shown, not checked: ours falls behind the Shuttle by {separation_text} statute miles an orbit (the "
        "periods' difference over the Shuttle's semi-major axis); Mission Control's status report gave \"420 miles "
        'each 90 minute orbit" a few hours after the break.',
        "Assumed (docs/validation.md): the break's phase, the tether's 8.2 kg/km, the orbiter's 110,874 kg, a 12 m "
        "stub of tether below the Shuttle (the rigid model's second sub-span), the tether straight and rigid (it "
        "hung gravity-gradient stabilised, bowed by the current it carried), no drag and no electrodynamic force; "
        "the flown elements are the tracked satellite's, fitted after the break.",
    )
    table = markdown_table(["body", "perigee (km)", "apogee (km)", "flown within ± 2 km", "note"], rows)
    return CaseResult(
        "V6", "TSS-1R: the tether cut at the Shuttle (1996-02-25)",
        f"{CUT}.yaml and {RELEASE}.yaml: a 518 kg satellite 19,695 m above a 110,874 kg Shuttle on a uniform 8.2 "
        "kg/km tether, cut at the root of the upper sub-span at the apogee of the Shuttle's flown 291 x 299 km "
        "orbit (and, to compare, at three other phases and from 295 km circular); the satellite alone released "
        "from 295 km circular; half an orbit.",
        tuple(checks), (_figure(runs, out),), notes, (table,), outside=SOURCE,
    )  # fmt: skip


def _figure(runs: RunSet, out: Path) -> FigureFile:
    figure, (paths,) = figures.panels(1, 1, "V6: TSS-1R, the satellite after the break")
    for name, label in ((CUT, "satellite + tether (rigid cut at the Shuttle's apogee)"),
                        (_phase_key(0.0), "the same cut at the Shuttle's perigee"),
                        (RELEASE, "satellite alone (release, circular)")):  # fmt: skip
        run = runs[name]
        if run.has(topics.RELEASED):
            table = run.table(topics.RELEASED)
            altitude = (np.hypot(table.column("position.x"), table.column("position.y")) - EARTH_RADIUS_M) / KM
            paths.plot(table.time_s, altitude, label=label, linewidth=figures.LINE_WIDTH)
    for level, label in ((FLOWN_SATELLITE_KM[0], "flown perigee"), (FLOWN_SATELLITE_KM[1], "flown apogee")):
        paths.axhline(level, label=label, **figures.REFERENCE_STYLE)
    figures.label(paths, "the released body's centre over half an orbit", "time after the break (s)", "altitude (km)")
    figures.legend(paths)
    return figures.save(figure, out, "v6_tss1r", "V6: TSS-1R's satellite after the break, the rigid cut (satellite "
                        "and tether) and the single-body release, against the flown apsides.")  # fmt: skip


CASES = (CaseDefinition("V6", v6_specs, evaluate_v6),)
