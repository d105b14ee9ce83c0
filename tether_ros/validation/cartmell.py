"""The symmetric Cartmell cases: S1 to S5 (papers 001 and 002) and the textbook cases S10 and S11.

The figures follow 002 Figs. 3, 4 and 7 (energies, spin rate, true anomaly, radius over time) and
001 Figs. 3 to 10 and 12 (the 24 h spin-up). The tables compare the papers' stated or plotted values.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from tether_ros.bags import topics
from tether_ros.validation import figures
from tether_ros.validation import published as pub
from tether_ros.validation.checks import CaseResult, Check
from tether_ros.validation.data import FloatArray, RunData, RunSet
from tether_ros.validation.definition import CaseDefinition
from tether_ros.validation.runs import RunSpec, scenario_spec
from tether_ros.validation.signals import mean_period, smallest_increment, swing

GJ_PER_J = 1e-9
KM_PER_M = 1e-3
MAXIMUM_FORMAT = ",.0f"


def _single(name: str) -> Callable[[Path], tuple[RunSpec, ...]]:
    def specs(directory: Path) -> tuple[RunSpec, ...]:
        return (scenario_spec(directory, name),)

    return specs


def _energy_checks(published: pub.Published, run: RunData, duration: str) -> list[Check]:
    """The energy gain over the run against the paper's, and against the motor's work (exact)."""
    energy = run.series("total_energy")
    gained = float(energy[-1] - energy[0])
    work = float(run.series("motor_work")[-1])
    return [
        Check(f"energy gain over {duration} (GJ)", published.reference, published.value * GJ_PER_J,
              gained * GJ_PER_J, published.tolerance,
              departure=published.departure, value_format=".3f"),
        Check("energy gain over the motor's work W_τ", "equal: no dissipation (002 §IV.A)", 1.0,
              gained / work if work else None, pub.FORMULA, value_format=".12f"),
    ]  # fmt: skip


def _monotonic_spin(run: RunData, source: str) -> Check:
    return Check("smallest step increment of ψ̇ (rad/s)", f"monotonic spin-up ({source})", None,
                 smallest_increment(run.series("psi_dot")[1:]), pub.MONOTONIC_SPIN, value_format=".2e")  # fmt: skip


def _duration(run: RunData) -> str:
    return f"{run.scenario.duration:,.0f} s"


def _energies_figure(run: RunData, title: str, extra: list[tuple[str, str, FloatArray]]) -> Figure:
    """Kinetic energy, the paper's other panels, potential and total energy, as 002 Figs. 3, 4 and 7."""
    series = [
        ("Kinetic energy", "T (J)", run.series("kinetic_energy")),
        *extra,
        ("Potential energy", "U (J)", run.series("potential_energy")),
        ("Total energy", "E = T + U (J)", run.series("total_energy")),
    ]
    return figures.time_grid(title, run.time_s, series)


def evaluate_s1(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s1_hanging"]
    kinetic, potential, total = (run.series(name) for name in ("kinetic_energy", "potential_energy", "total_energy"))
    checks = (
        Check("T_k at t = 0 (GJ)", pub.S1_KINETIC.reference, pub.S1_KINETIC.value * GJ_PER_J,
              float(kinetic[0]) * GJ_PER_J, pub.S1_KINETIC.tolerance, value_format=".2f"),
        Check("U_p at t = 0 (GJ)", pub.S1_POTENTIAL.reference, pub.S1_POTENTIAL.value * GJ_PER_J,
              float(potential[0]) * GJ_PER_J, pub.S1_POTENTIAL.tolerance, value_format=".2f"),
        Check("E at t = 0 (GJ)", pub.S1_TOTAL.reference, pub.S1_TOTAL.value * GJ_PER_J,
              float(total[0]) * GJ_PER_J, pub.S1_TOTAL.tolerance, value_format=".2f"),
        Check("max |E − E0| / |E0|", "constant (002 §IV.A)", None,
              float(np.max(np.abs(total - total[0])) / abs(total[0])), pub.ENERGY_BALANCE, value_format=".1e"),
        Check("max |ψ| (rad)", "aligned with the local vertical (002 §IV.A)", None,
              float(np.max(np.abs(run.series("psi")))), pub.S1_VERTICAL, value_format=".1e"),
    )  # fmt: skip
    figure = figures.time_grid("S1: hanging tether on a circular LEO (002 §IV.A)", run.time_s, [
        ("Kinetic energy", "T (J)", kinetic), ("Potential energy", "U (J)", potential),
        ("Total energy", "E (J)", total),
    ], columns=3)  # fmt: skip
    return CaseResult(
        "S1", "Hanging tether (002)",
        "Circular orbit, facility at 6870 km, symmetric tether, ψ(0) = 0, ψ̇(0) = 0, no torque, "
        f"{_duration(run)}.",
        checks,
        (figures.save(figure, out, "s1_energies", "S1 energies over time (002 §IV.A states them; no figure)."),),
    )  # fmt: skip


def evaluate_s2(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s2_librating"]
    kinetic, potential, total = (run.series(name) for name in ("kinetic_energy", "potential_energy", "total_energy"))
    checks = (
        Check("mean E (GJ)", pub.S2_TOTAL.reference, pub.S2_TOTAL.value * GJ_PER_J,
              float(np.mean(total)) * GJ_PER_J, pub.S2_TOTAL.tolerance, value_format=".2f"),
        Check("swing of U over swing of T", pub.S2_EXCHANGE.reference, pub.S2_EXCHANGE.value,
              swing(potential) / swing(kinetic), pub.S2_EXCHANGE.tolerance, value_format=".9f"),
        Check("max |E − E0| / |E0|", "a conservative model keeps it constant (validation.md S2)", None,
              float(np.max(np.abs(total - total[0])) / abs(total[0])), pub.ENERGY_BALANCE, value_format=".1e"),
    )  # fmt: skip
    figure = figures.time_grid("S2: librating tether, ψ(0) = −0.9 rad (002 Fig. 3)", run.time_s, [
        ("Kinetic energy", "T (J)", kinetic), ("Potential energy", "U (J)", potential),
        ("Total energy", "E (J)", total),
    ], columns=3)  # fmt: skip
    return CaseResult(
        "S2", "Librating tether (002)", f"As S1 with ψ(0) = −0.9 rad, {_duration(run)}.", checks,
        (figures.save(figure, out, "s2_energies", "S2 in the form of 002 Fig. 3(a-c)."),),
    )  # fmt: skip


def evaluate_s3(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s3_motorised_circular"]
    checks = (*_energy_checks(pub.S3_ENERGY_GAIN, run, _duration(run)),
              _monotonic_spin(run, "002 Fig. 4(c)"))  # fmt: skip
    figure = _energies_figure(run, "S3: motorised tether, τ = 25 MN m, circular LEO (002 Fig. 4)", [
        ("True anomaly", "θ (rad)", run.series("theta")),
        ("Tether spin rate", "ψ̇ (rad/s)", run.series("psi_dot")),
    ])  # fmt: skip
    return CaseResult(
        "S3", "Motorised tether, circular orbit (002)",
        f"As S1 with τ = 25 MN m (reaction lvlh, as 002), {_duration(run)}.",
        checks, (figures.save(figure, out, "s3_spin_up", "S3 in the form of 002 Fig. 4(a-e)."),),
        notes=("The paper's text cites 'Fig. 4(f)' for the total energy; Fig. 4 has panels (a) to (e) and (e) is "
               "the total energy.",),
    )  # fmt: skip


def papers_centripetal_load(run: RunData) -> FloatArray:
    """N, 001 Eq. (3): ``(M_p l + rho A l^2 / 2) psi'^2`` with end 1's mass."""
    tether = run.scenario.tether
    area = tether.cross_section_area or 0.0
    length = tether.half_length
    return np.asarray(
        (run.series("end1_mass") * length + tether.material_density * area * length**2 / 2.0)
        * run.series("psi_dot") ** 2,
        dtype=np.float64,
    )


def evaluate_s4(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s4_spinup_elliptic"]
    radius = run.series("r")
    load = papers_centripetal_load(run)
    exact_load = run.series("end1_root_load")
    checks = (
        Check("ψ̇ at the end (rad/s)", pub.S4_FINAL_PSI_DOT.reference, pub.S4_FINAL_PSI_DOT.value,
              float(run.series("psi_dot")[-1]), pub.S4_FINAL_PSI_DOT.tolerance, value_format=".4f"),
        Check("tip speed relative to the facility at the end (m/s)", pub.S4_TIP_SPEED.reference,
              pub.S4_TIP_SPEED.value, float(run.series("end1_relative_speed")[-1]), pub.S4_TIP_SPEED.tolerance,
              value_format=MAXIMUM_FORMAT),
        Check("smallest R (m)", pub.S4_R_MIN.reference, pub.S4_R_MIN.value, float(np.min(radius)),
              pub.S4_R_MIN.tolerance, value_format=MAXIMUM_FORMAT),
        Check("largest R (m)", pub.S4_R_MAX.reference, pub.S4_R_MAX.value, float(np.max(radius)),
              pub.S4_R_MAX.tolerance, value_format=MAXIMUM_FORMAT),
        Check("θ at the end (rad)", pub.S4_THETA.reference, pub.S4_THETA.value, float(run.series("theta")[-1]),
              pub.S4_THETA.tolerance, value_format=".1f"),
        Check("largest centripetal load, Eq. (3) (N)", pub.S4_LOAD.reference, pub.S4_LOAD.value,
              float(np.max(load)), pub.S4_LOAD.tolerance, value_format=MAXIMUM_FORMAT),
        Check("smallest ψ̇ after the start (rad/s)", "monotonic spin: ψ grows throughout (001 §2, Fig. 3)", None,
              float(np.min(run.series("psi_dot")[1:])) if len(run.time_s) > 1 else None, pub.MONOTONIC_SPIN,
              value_format=".2e"),
    )  # fmt: skip
    t = run.time_s
    figure, cells = figures.panels(9, 3, "S4: 24 h spin-up at τ = 5 MN m, e = 0.2 (001 Figs. 3-10, 12)")
    panels_data = [
        ("Fig. 3: angular displacement", "ψ (rad)", run.series("psi")),
        ("Fig. 4: angular rate", "ψ̇ (rad/s)", run.series("psi_dot")),
        ("Fig. 5: tip speed rel. to the facility", "V_tip (km/s)", run.series("end1_relative_speed") * KM_PER_M),
        ("Fig. 6: sub-span root stress", "σ (GPa)", run.series("end1_root_stress") * GJ_PER_J),
        ("Fig. 7: orbit radius", "R (km)", radius * KM_PER_M),
        ("Fig. 8: rate of change of R", "Ṙ (km/s)", run.series("r_dot") * KM_PER_M),
        ("Fig. 9: true anomaly", "θ (rad)", run.series("theta")),
        ("Fig. 10: rate of true anomaly", "θ̇ (rad/s)", run.series("theta_dot")),
    ]
    for axes, (caption, ylabel, values) in zip(cells, panels_data, strict=False):
        figures.curve(axes, t, values)
        figures.label(axes, caption, "time (s)", ylabel)
    figures.curve(cells[8], t, load, "Eq. (3)")
    figures.curve(cells[8], t, exact_load, "exact root load")
    figures.label(cells[8], "Fig. 12: sub-span centripetal load", "time (s)", "F (N)")
    figures.legend(cells[8])
    return CaseResult(
        "S4", "24 h spin-up on an elliptical orbit (001)",
        "R(0) = 6870 km, θ(0) = 97.1877 rad, θ̇(0) = 0.00121485 rad/s (e = 0.20004), ψ(0) = ψ̇(0) = 0, τ = 5 MN m "
        f"(lvlh), {_duration(run)}.",
        checks, (figures.save(figure, out, "s4_spin_up", "S4 in the form of 001 Figs. 3-10 and 12."),),
        notes=(f"The exact root load (Newton's law on the outboard part, physics.md §8) peaks at "
               f"{np.max(exact_load):,.0f} N; Eq. (3) leaves out the orbital part of the spin rate and the "
               "gravity gradient.",),
    )  # fmt: skip


def evaluate_s5(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s5_motorised_elliptic"]
    checks = tuple(_energy_checks(pub.S5_ENERGY_GAIN, run, _duration(run)))
    figure = _energies_figure(run, "S5: motorised tether, τ = 25 MN m, e = 0.2 (002 Fig. 7)", [
        ("Tether spin rate", "ψ̇ (rad/s)", run.series("psi_dot")),
        ("True anomaly", "θ (rad)", run.series("theta")),
        ("Orbit radius", "R (m)", run.series("r")),
    ])  # fmt: skip
    return CaseResult(
        "S5", "Motorised tether, elliptical orbit (002)", f"As S4 with τ = 25 MN m, {_duration(run)}.", checks,
        (figures.save(figure, out, "s5_spin_up", "S5 in the form of 002 Fig. 7(a-f)."),),
    )  # fmt: skip


def evaluate_s10(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s10_hanging_release"]
    length = run.scenario.tether.half_length
    released = run.table(topics.RELEASED) if run.has(topics.RELEASED) else None
    rise = perigee = None
    figure, cells = figures.panels(2, 2, "S10: payload released from the top of the hanging tether")
    if released is not None:
        radius = np.hypot(released.column("position.x"), released.column("position.y"))
        release_radius = float(radius[0])
        rise = (float(released.column("orbit.apogee_radius")[0]) - release_radius) / length
        perigee = float(released.column("orbit.perigee_radius")[0])
        figures.curve(cells[0], released.time_s, (radius - release_radius) * KM_PER_M, "released payload")
        cells[0].axhline(pub.S10_RISE_HALF_LENGTHS.value * length * KM_PER_M, label="6 l", **figures.REFERENCE_STYLE)
        figures.legend(cells[0])
    figures.label(cells[0], "(a) height above the release point", "time (s)", "r − r_release (km)")
    radius_tether = run.series("r")
    figures.curve(cells[1], run.time_s, (radius_tether - radius_tether[0]) * KM_PER_M)
    figures.label(cells[1], "(b) the facility after the release", "time (s)", "R − R(0) (km)")
    checks = (
        Check("apogee above the release point (l)", pub.S10_RISE_HALF_LENGTHS.reference,
              pub.S10_RISE_HALF_LENGTHS.value, rise, pub.S10_RISE_HALF_LENGTHS.tolerance, value_format=".4f"),
        Check("perigee of the released payload (m)", "the release point (it moves horizontally)",
              release_radius if released is not None else None, perigee, pub.FORMULA, value_format=",.3f"),
    )  # fmt: skip
    return CaseResult(
        "S10", "Release from the hanging tether (textbook)",
        f"S1, end 1's payload released at t = 0, {_duration(run)}.",
        checks, (figures.save(figure, out, "s10_release", "S10: the released payload rises to its apogee."),),
    )  # fmt: skip


def evaluate_s11(runs: RunSet, out: Path) -> CaseResult:
    run = runs["s11_small_libration"]
    psi = run.series("psi")
    orbital_rate = float(run.series("theta_dot")[0])
    expected = 2.0 * math.pi / (math.sqrt(3.0) * orbital_rate)
    checks = (
        Check("libration period (s)", "2π / (√3 n), n the orbital rate (physics.md §9.6)", expected,
              mean_period(run.time_s, psi), pub.S11_PERIOD, value_format=",.1f"),
        Check("libration amplitude (rad)", pub.S11_AMPLITUDE_RAD.reference, pub.S11_AMPLITUDE_RAD.value,
              float(np.max(np.abs(psi))), pub.S11_AMPLITUDE_RAD.tolerance, value_format=".6f"),
    )  # fmt: skip
    figure, cells = figures.panels(1, 1, "S11: small libration on the circular orbit", figures.SINGLE_PANEL_SIZE_IN)
    figures.curve(cells[0], run.time_s, psi, "ψ")
    for multiple in range(1, int(run.time_s[-1] // expected) + 1):
        cells[0].axvline(multiple * expected, **figures.REFERENCE_STYLE)
    figures.label(cells[0], "ψ(t); dashes at multiples of 2π / (√3 n)", "time (s)", "ψ (rad)")
    return CaseResult(
        "S11", "Small libration (textbook)", f"S1 with ψ(0) = 0.01 rad, {_duration(run)}.", checks,
        (figures.save(figure, out, "s11_libration", "S11: libration angle against the expected period."),),
    )  # fmt: skip


CASES = (
    CaseDefinition("S1", _single("s1_hanging"), evaluate_s1),
    CaseDefinition("S2", _single("s2_librating"), evaluate_s2),
    CaseDefinition("S3", _single("s3_motorised_circular"), evaluate_s3),
    CaseDefinition("S4", _single("s4_spinup_elliptic"), evaluate_s4),
    CaseDefinition("S5", _single("s5_motorised_elliptic"), evaluate_s5),
    CaseDefinition("S10", _single("s10_hanging_release"), evaluate_s10),
    CaseDefinition("S11", _single("s11_small_libration"), evaluate_s11),
)
