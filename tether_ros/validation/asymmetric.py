"""S6: payload loss at end 2 and the axial reset, on the circular and the elliptical orbit (001, 002).

Two cases. ``S6``: the closed-loop axial drive of physics.md section 5 brings the facility back to the
centre of mass; the report gives its reset time against the mass lost, as 002 Fig. 6(f) does.
``S6c``: 002's own correction, a constant axial force of 6250 N from the loss on, which does not return
``z`` (physics.md section 10); run so that anyone can see the runaway.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from tether_ros.core.run.loop import RunStatus
from tether_ros.core.scenario.schema import Scenario
from tether_ros.validation import figures
from tether_ros.validation import published as pub
from tether_ros.validation.checks import AtMost, CaseResult, Check
from tether_ros.validation.data import RunData, RunSet, initial_events
from tether_ros.validation.definition import CaseDefinition
from tether_ros.validation.runs import RunSpec, constant_axial_force, scenario_spec
from tether_ros.validation.signals import fitted_acceleration, settling_time

ORBITS = ("circular", "elliptic")
LOSS_PERCENTS = (10, 25, 50, 75, 90, 95)
CONSTANT_FORCE_LOSSES = (10, 90)
"""The losses 002 shows in full (Figs. 5, 6, 8, 9)."""
KM_PER_M = 1e-3


def loss_key(orbit: str, percent: int) -> str:
    return f"s6_loss_{orbit}_{percent}"


def constant_force_key(orbit: str, percent: int) -> str:
    return f"{loss_key(orbit, percent)}_constant_force"


def reset_specs(directory: Path) -> tuple[RunSpec, ...]:
    return tuple(scenario_spec(directory, loss_key(orbit, percent)) for orbit in ORBITS for percent in LOSS_PERCENTS)


def constant_force_specs(directory: Path) -> tuple[RunSpec, ...]:
    return tuple(
        constant_axial_force(scenario_spec(directory, loss_key(orbit, percent)), pub.CONSTANT_AXIAL_FORCE_N,
                             pub.CONSTANT_FORCE_Z_MAX_M)
        for orbit in ORBITS for percent in CONSTANT_FORCE_LOSSES
    )  # fmt: skip


def lost_mass(scenario: Scenario) -> float:
    """kg that leave end 2 at the loss event."""
    event = scenario.events[0]
    if event.mass is not None:
        return event.mass
    return scenario.ends.end2.payload_mass * (event.fraction or 0.0)


def masses_after_loss(scenario: Scenario) -> tuple[float, float]:
    """kg, (total, carried by the tether) after the loss, from the scenario's data (uniform tether)."""
    tether = scenario.tether
    tether_mass = tether.material_density * (tether.cross_section_area or 0.0) * 2.0 * tether.half_length
    ends = scenario.ends
    end_masses = sum(end.equipment_mass + end.payload_mass for end in (ends.end1, ends.end2))
    carried = tether_mass + end_masses - lost_mass(scenario)
    return scenario.facility.mass + carried, carried


def com_jump(scenario: Scenario) -> float:
    """m, the centre of mass's jump from the facility: ``Δm l / M_total`` (the tether was symmetric)."""
    total, _ = masses_after_loss(scenario)
    return lost_mass(scenario) * scenario.tether.half_length / total


def reset_time(run: RunData) -> float | None:
    """s, from the loss to the instant after which |d| stays within the controller's tolerance to the end."""
    if run.record.status is not RunStatus.COMPLETED:
        return None
    return settling_time(run.time_s, run.series("com_offset"), run.scenario.controller.axial_reset.tolerance)


def _reset_checks(run: RunData, orbit: str, percent: int) -> list[Check]:
    scenario = run.scenario
    limit = scenario.actuators.force_max
    tolerance = scenario.controller.axial_reset.tolerance
    return [
        Check(f"{orbit} {percent} %: COM offset after the loss (m)", pub.COM_JUMP_STATEMENT, com_jump(scenario),
              initial_events(scenario).com_offset, pub.FORMULA, value_format=",.4f"),
        Check(f"{orbit} {percent} %: reset time, |d| ≤ {tolerance:g} m held to the end (s)", "closed loop "
              "(physics.md §10)", None, reset_time(run), AtMost(scenario.duration), value_format=",.0f"),
        Check(f"{orbit} {percent} %: max |F_z| (N)", f"|F_z| ≤ F_max = {limit:g} N (validation.md S6)", None,
              float(np.max(np.abs(run.series("axial_force")))), AtMost(limit), value_format=",.1f"),
    ]  # fmt: skip


def _controller_limits(scenario: Scenario) -> str:
    actuators, gains = scenario.actuators, scenario.controller.axial_reset
    return (
        f"F_max = {actuators.force_max:g} N, end stops z_max = ±{actuators.z_max or float('inf'):,.0f} m, "
        f"natural frequency ω_n = {gains.natural_frequency:g} rad/s, damping ratio ζ = {gains.damping_ratio:g}, "
        f"reset tolerance |d| ≤ {gains.tolerance:g} m, control step {scenario.control_step:g} s"
    )


def _reset_table(runs: RunSet) -> tuple[str, ...]:
    published = {(entry.orbit, entry.loss_percent): entry for entry in pub.PUBLISHED_RESETS}
    lines = ["| mass lost (% of payload 2) | Δm (kg) | COM jump d (m) | facility moves to z (m) | reset time, "
             "circular (s) | reset time, elliptical (s) | 002, constant 6250 N: circular / elliptical (s) |",
             "| --- | --- | --- | --- | --- | --- | --- |"]  # fmt: skip
    for percent in LOSS_PERCENTS:
        circular, elliptic = runs[loss_key("circular", percent)], runs[loss_key("elliptic", percent)]
        times = [reset_time(run) for run in (circular, elliptic)]
        cells = [f"{time:,.0f}" if time is not None else "not reached" for time in times]
        quoted = [published.get((orbit, percent)) for orbit in ORBITS]
        paper = " / ".join(f"≈ {entry.reset_time_s:,.0f}" if entry else "-" for entry in quoted)
        z_final = float(circular.series("z")[-1])
        lines.append(f"| {percent} | {lost_mass(circular.scenario):,.0f} | {com_jump(circular.scenario):,.1f} | "
                     f"{z_final:,.1f} | {cells[0]} | {cells[1]} | {paper} |")  # fmt: skip
    return tuple(lines)


def _loss_figure(runs: RunSet, orbit: str, title: str, panels: list[tuple[str, str, str]]) -> Figure:
    figure, cells = figures.panels(len(panels), 2, title)
    captions = figures.lettered([caption for caption, _, _ in panels])
    for axes, caption, (_, field, ylabel) in zip(cells, captions, panels, strict=True):
        for percent in LOSS_PERCENTS:
            run = runs[loss_key(orbit, percent)]
            figures.curve(axes, run.time_s, run.series(field), f"{percent} %")
        figures.label(axes, caption, "time (s)", ylabel)
    figures.legend(cells[0])
    return figure


def _reset_time_figure(runs: RunSet) -> Figure:
    figure, cells = figures.panels(1, 1, "Mass lost against reset time (002 Fig. 6(f))", figures.SINGLE_PANEL_SIZE_IN)
    axes = cells[0]
    for orbit, marker in zip(ORBITS, ("o", "^"), strict=True):
        points = [(reset_time(runs[loss_key(orbit, p)]), p) for p in LOSS_PERCENTS]
        measured = [(time, percent) for time, percent in points if time is not None]
        if measured:
            axes.plot(*zip(*measured, strict=True), marker=marker, label=f"this model, closed loop, {orbit}")
        quoted = [(entry.reset_time_s, entry.loss_percent) for entry in pub.PUBLISHED_RESETS if entry.orbit == orbit]
        axes.plot(*zip(*quoted, strict=True), marker=marker, color="black", markerfacecolor="none", linestyle=":",
                  label=f"002, constant 6250 N, {orbit}")  # fmt: skip
    axes.set_xscale("log")
    figures.label(axes, "payload percentage mass loss against reset time", "reset time (s)", "mass lost (%)")
    figures.legend(axes)
    return figure


def evaluate_reset(runs: RunSet, out: Path) -> CaseResult:
    checks = [check for orbit in ORBITS for percent in LOSS_PERCENTS
              for check in _reset_checks(runs[loss_key(orbit, percent)], orbit, percent)]  # fmt: skip
    scenario = runs[loss_key("circular", 10)].scenario
    saved = (
        figures.save(_loss_figure(runs, "circular", "S6 circular orbit: loss at end 2, closed-loop reset "
                                  "(002 Figs. 5, 6)", [
            ("Kinetic energy", "kinetic_energy", "T (J)"), ("Tether spin rate", "psi_dot", "ψ̇ (rad/s)"),
            ("Axial displacement of the facility", "z", "z (m)"), ("Potential energy", "potential_energy", "U (J)"),
            ("Total energy", "total_energy", "E (J)"), ("COM offset from the facility", "com_offset", "d (m)"),
        ]), out, "s6_circular", "S6 on the circular orbit, every loss, in the form of 002 Figs. 5 and 6 "
                               "(panel (f) added: the COM offset the controller removes)."),
        figures.save(_loss_figure(runs, "elliptic", "S6 elliptical orbit: loss at end 2, closed-loop reset "
                                  "(002 Figs. 8, 9)", [
            ("Tether spin rate", "psi_dot", "ψ̇ (rad/s)"), ("Kinetic energy", "kinetic_energy", "T (J)"),
            ("Potential energy", "potential_energy", "U (J)"), ("Total energy", "total_energy", "E (J)"),
            ("True anomaly", "theta", "θ (rad)"), ("Axial displacement", "z", "z (m)"),
            ("Axial velocity", "z_dot", "ż (m/s)"), ("Orbit radius", "r", "R (m)"),
        ]), out, "s6_elliptic", "S6 on the elliptical orbit, every loss, in the form of 002 Figs. 8 and 9."),
        figures.save(_reset_time_figure(runs), out, "s6_reset_time",
                     "Reset time against mass lost, both orbits, as 002 Fig. 6(f) (log time axis: the closed "
                     "loop resets in minutes, 002's open loop in hours)."),
    )  # fmt: skip
    notes = (
        f"Controller `axial_reset` (tether_ros/core/run/feedback.py): the facility and the rest of the body form a "
        f"pair along the tether whose separation x obeys μ_r (ẍ − φ̇² x) = F_z; the law cancels the centrifugal "
        f"term and places a double pole, F_z = μ_r (−φ̇² x − 2 ζ ω_n ż − ω_n² x), saturated. Limits and gains of "
        f"every S6 run: {_controller_limits(scenario)}. The motor keeps its 25 MN m throughout.",
        "The reset time grows with the mass lost (the facility has further to go: z moves to Δm l / m_b, and for "
        "25 % and more the drive saturates at F_max) and is the same on both orbits to the second: the reset "
        "takes about 3 % of an orbit, too short for the orbit to matter. 002 Fig. 6(f) shows the circular "
        "curve falling and the elliptical one rising with the loss; those are the constant-force runs, which "
        "cannot be reproduced (S6c).",
    )
    return CaseResult(
        "S6", "Payload loss and closed-loop axial reset (001, 002)",
        "As S3 (circular) and S5 (elliptical) with the axial drive on; at t = 0 end 2 loses 10, 25, 50, 75, 90 "
        f"or 95 % of its payload; closed-loop reset, {scenario.duration:,.0f} s.",
        tuple(checks), saved, notes, (_reset_table(runs),),
    )  # fmt: skip


def evaluate_constant_force(runs: RunSet, out: Path) -> CaseResult:
    checks: list[Check] = []
    figure, cells = figures.panels(2, 2, "S6c: 002's constant axial force of 6250 N (002 Figs. 5(c), 6(c), 8(f), 9(f))")
    published = {(entry.orbit, entry.loss_percent): entry for entry in pub.PUBLISHED_RESETS}
    stops: list[str] = []
    for axes, orbit in zip(cells, ORBITS, strict=True):
        for percent in CONSTANT_FORCE_LOSSES:
            run = runs[constant_force_key(orbit, percent)]
            entry = published[(orbit, percent)]
            z, t = run.series("z"), run.time_s
            peak = float(np.max(np.abs(z)))
            _, carried = masses_after_loss(run.scenario)
            facility = run.scenario.facility.mass
            reduced_mass = facility * carried / (facility + carried)
            moving = t > 0.0
            stops.append(f"{orbit} {percent} % after {t[-1]:,.0f} s")
            checks += [
                Check(f"{orbit} {percent} %: z at the end over its peak", f"back to 0 after a peak of "
                      f"≈ {entry.peak_excursion_m * KM_PER_M:g} km, in ≈ {entry.reset_time_s:,.0f} s "
                      f"({entry.source})", 0.0, abs(float(z[-1])) / peak if peak else None, pub.RETURN_TO_ZERO,
                      departure=pub.CONSTANT_FORCE_DEPARTURE, value_format=".3f"),
                Check(f"{orbit} {percent} %: axial acceleration until the stop (m/s²)", "F_z / μ_r, μ_r = M_m m_b "
                      "/ (M_m + m_b) (bead on a rod)", pub.CONSTANT_AXIAL_FORCE_N / reduced_mass,
                      fitted_acceleration(t[moving], z[moving]), pub.STEADY_ACCELERATION, value_format=".3f"),
            ]  # fmt: skip
            (line,) = axes.plot(t, z * KM_PER_M, linewidth=figures.LINE_WIDTH, label=f"{percent} % lost: this model")
            axes.axhline(
                entry.peak_excursion_m * KM_PER_M,
                color=line.get_color(),
                linestyle="--",
                linewidth=0.9,
                label=f"{percent} % lost: 002's peak, back to 0 by {entry.reset_time_s:,.0f} s",
            )
        axes.axhline(run.scenario.tether.half_length * KM_PER_M, color="red", linewidth=0.8, label="l (tether end)")
        figures.label(axes, f"{orbit} orbit: z until the end stop", "time (s)", "z (km)")
        figures.legend(axes)
    notes = (
        "002 holds the facility on a prescribed circular orbit and drives z with a constant 6250 N. An exact "
        "Lagrangian of that geometry has no term that returns z: the force accelerates the facility along the "
        "tether at F_z / μ_r (μ_r the reduced mass of facility and carried body; F_z / M_total ≈ 0.5 m/s² if, as "
        "in 002, the whole body is moved past a fixed point), and the centrifugal term φ̇² x only adds to it. "
        f"Here every run reaches the end stop at z = {pub.CONSTANT_FORCE_Z_MAX_M:,.0f} m ({', '.join(stops)}) and the "
        "simulator stops there. The published excursions of 66 km (10 %) and 58 km (elliptical, 10 %) are "
        "moreover longer than the 50 km sub-span, so they cannot be positions of the facility on this tether.",
        "Reproduce: `./tether sim scenarios/s6_loss_circular_10.yaml --headless -o /tmp/s6c` after setting "
        "`controller: {modes: [constant], axial_force: 6250.0}` (no `on_event`) and `actuators.z_max: 49000`; "
        "the report builds the same variant in memory (`tether_ros.validation.runs.constant_axial_force`).",
    )
    return CaseResult(
        "S6c", "002's constant axial force (not reproducible)",
        "S6's 10 % and 90 % losses with a constant F_z = 6250 N from t = 0 and no feedback, end stops at "
        f"±{pub.CONSTANT_FORCE_Z_MAX_M:,.0f} m.",
        tuple(checks), (figures.save(figure, out, "s6_constant_force", "z under 002's constant axial force, "
                                     "against the published peaks (dashes) and the tether's end (red)."),),
        notes,
    )  # fmt: skip


CASES = (
    CaseDefinition("S6", reset_specs, evaluate_reset),
    CaseDefinition("S6c", constant_force_specs, evaluate_constant_force),
)
