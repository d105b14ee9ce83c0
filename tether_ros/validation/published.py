"""What the papers report for each validation case, with the source and the tolerance we hold ourselves to.

Papers (the sources of ``docs/validation.md``): 000 Sun, Liu, Qi, Yang, Chen, "Dynamics of motorized
exchange tether for payloads capture", Adv. Space Res. 59 (2017) 2374-2388; 001 Cartmell, Ganilova,
Lennon, Shuttleworth, "Motorised exchange space tethers: the dynamics of asymmetrical tethers", MATEC Web
Conf. 148, 01001 (2018); 002 Cartmell, Downie, "A numerical study of orbit correction for an asymmetrical
motorised momentum exchange tether". Values read off a figure are approximate, and their tolerances are those of
the reading; values that only bound a figure's axis range are compared within a factor. The core tests
(``tests/core/test_validation.py``, ``test_events.py``) assert the same published values with the same
tolerances; they keep their own copies (a change here must be made there too).
"""

from __future__ import annotations

from dataclasses import dataclass

from tether_ros.validation.checks import Above, Absolute, AtMost, Factor, Relative, Tolerance

GJ = 1e9


@dataclass(frozen=True)
class Published:
    value: float
    statement: str
    """As the paper puts it (or as its figure shows it)."""
    source: str
    """Paper, figure, equation or section."""
    tolerance: Tolerance
    departure: str = ""
    """Why this model does not reproduce the value, when it does not."""

    @property
    def reference(self) -> str:
        return f"{self.statement} ({self.source})"


FORMULA = Relative(1e-9)
"""A closed form evaluated exactly (the papers' equations, physics.md's): agreement to rounding."""

# Invariants (physics.md section 9), relative to |E(0)| and |H(0)|, over the whole run.
ENERGY_BALANCE = AtMost(1e-9)
MOMENTUM_BALANCE = AtMost(1e-9)

# S1, S2 (002 section IV.A, Fig. 3)
S1_KINETIC = Published(380 * GJ, "T_k ≈ 380 GJ", "002 §IV.A", Relative(0.01))
S1_POTENTIAL = Published(-760 * GJ, "U_p ≈ −760 GJ", "002 §IV.A", Relative(0.01))
S1_TOTAL = Published(-380 * GJ, "T_k + U_p ≈ −380 GJ, constant", "002 §IV.A", Relative(0.01))
S1_VERTICAL = AtMost(1e-3)
"""rad; "the tether simply aligns with the local gravity vector" (our bound: the papers' initial rate
sqrt(mu / R^3) differs from the hanging equilibrium's by 1e-5 relative, which leaves a libration of
~1e-4 rad)."""
S2_TOTAL = Published(-380 * GJ, "total oscillates about ≈ −380 GJ", "002 Fig. 3(c)", Relative(0.01))
S2_EXCHANGE = Published(1.0, "T and U fluctuate in phase with the libration", "002 Fig. 3(a, b)", Relative(1e-6))
"""Ratio of the potential energy's swing to the kinetic energy's: they exchange one for one."""

# S3 to S5 (002 Figs. 4 and 7, 001 Figs. 3 to 12)
S3_ENERGY_GAIN = Published(
    2 * GJ, "E rises ≈ 2 GJ over ≈ 7,500 s", "002 Fig. 4(e), cited as 'Fig. 4(f)'", Relative(0.25),
    departure="002's Eq. (1) gives each sub-span the inertia of its mass lumped at its midpoint (m l²/4); the rigid "
    "rod has m l²/3. With the lumped inertia the same run does 1.81 GJ of work (docs/model.md, 'S3, energy gain')",
)  # fmt: skip
MONOTONIC_SPIN = Above(0.0)
"""rad/s; a monotonic spin-up (the smallest step increment of psi_dot) or spin (the smallest psi_dot)."""
S4_FINAL_PSI_DOT = Published(0.04, "ψ̇(24 h) ≈ 0.04 rad/s", "001 Fig. 4", Relative(0.10))
S4_TIP_SPEED = Published(2000.0, "tip speed relative to the spin axis ≈ 2 km/s", "001 Fig. 5", Relative(0.10))
S4_R_MIN = Published(6_870_000.0, "R from 6870 km (perigee)", "001 Fig. 7", Relative(0.002))
S4_R_MAX = Published(10_300_000.0, "R to ≈ 10,300 km (apogee)", "001 Fig. 7", Relative(0.01))
S4_THETA = Published(160.0, "θ(24 h) ≈ 160 rad", "001 Fig. 9", Relative(0.05))
S4_LOAD = Published(200e3, "centripetal load up to ≈ 200 kN, Eq. (3)", "001 Fig. 12, §4", Relative(0.10))
S5_ENERGY_GAIN = Published(4 * GJ, "E rises ≈ 4 GJ over ≈ 12,000 s", "002 Fig. 7(f)", Relative(0.15))

# S6 (002 section IV, Figs. 5, 6, 8, 9; physics.md section 10)
COM_JUMP_STATEMENT = "d = Δm l / M_total (validation.md S6)"


@dataclass(frozen=True)
class PublishedReset:
    """002's constant-force correction of one loss: peak axial excursion and reset time."""

    loss_percent: int
    orbit: str
    peak_excursion_m: float
    reset_time_s: float
    source: str


PUBLISHED_RESETS = (
    PublishedReset(10, "circular", 66_000.0, 10_000.0, "002 §IV.A, Fig. 5(c)"),
    PublishedReset(90, "circular", 11_000.0, 7_300.0, "002 §IV.A, Fig. 6(c)"),
    PublishedReset(10, "elliptic", 58_000.0, 6_200.0, "002 §IV.B, Fig. 8(f)"),
    PublishedReset(90, "elliptic", 13_000.0, 7_100.0, "002 §IV.B, Fig. 9(f)"),
)
CONSTANT_AXIAL_FORCE_N = 6250.0
"""002 §IV.A: "This force is set to F_z = 6250 N", held during the whole correction."""
CONSTANT_FORCE_Z_MAX_M = 49_000.0
"""m; end stops just inside the 50 km sub-span, so the excursion is limited by the tether only."""
CONSTANT_FORCE_DEPARTURE = (
    "a constant force has no restoring term: z accelerates until the end stop (physics.md §10); the published "
    "excursions cannot be reproduced from the printed equations"
)
RETURN_TO_ZERO = AtMost(0.01)
"""z at the end of the run over its peak: 002 shows z back at 0 after the excursion."""
STEADY_ACCELERATION = Relative(0.05)
"""Fitted axial acceleration against F_z / mu_r (the reduced mass of facility and carried body)."""

# S7 to S9 (000 Table 1, Figs. 6 to 19)
S7_SPIN = Published(0.2307959, "ω0 = 0.2307959 rad/s", "000 Table 1", Absolute(5e-8))
S7_AXIS = Published(8_544_000.0, "a = (r_p0 + r_a0) / 2 = 8,544,000 m", "000 Table 1", FORMULA)
S7_UNCHANGED = "unchanged by an ideal capture (000 Eqs. 6, 12)"
S7_DISSIPATION_RELATIVE = 1e-4
"""An ideal capture dissipates only the spin-up of the payloads' own inertia: a few J, the difference of
kinetic energies of 1e11 J, so agreement to this fraction of it ..."""
DISSIPATION_ROUNDING = 1e-13
"""... or to this fraction of the kinetic energy (rounding), whichever is larger (point-mass payloads
dissipate nothing)."""

S8_READING_DV = 0.8
"""m/s, where the curves of 000 Figs. 6, 7 and 10(a) end and are read."""
S8_AXIS_GROWTH = Published(150.0, "a from 8,544,000 to ≈ 8,544,150 m at 0.8 m/s, linear", "000 Fig. 6(a)",
                           Relative(0.10))  # fmt: skip
S8_APOGEE_GROWTH = Published(300.0, "r_a from 10,360,000 to ≈ 10,360,300 m at 0.8 m/s, linear", "000 Fig. 6(c)",
                             Relative(0.10))  # fmt: skip
S8_ECCENTRICITY_GROWTH = Published(1.3e-5, "e from 0.212547 to ≈ 0.212560 at 0.8 m/s, linear", "000 Fig. 6(b)",
                                   Relative(0.15))  # fmt: skip
S8_PERIGEE = Published(6_728_000.0, "r_p unchanged", "000 Fig. 6(d)", FORMULA)
S8_SPIN_AFTER = Published(0.23078, "ω after capture ≈ 0.23078 rad/s at 0.8 m/s", "000 Fig. 7", Absolute(5e-6))
S8_TANGENTIAL = Published(0.045, "ΔV_T ≈ 0.045 m/s at 0.8 m/s", "000 Fig. 10(a)", Relative(0.01))
S8_LINEAR_MOTION = Published(4.0, "dR amplitude grows about linearly with Δv", "000 §4.2, Fig. 12(b)",
                             Relative(0.10))  # fmt: skip
"""Ratio of the peak |dR| at 0.8 m/s to that at 0.2 m/s."""
ORBIT_DEVIATION_DEPARTURE = (
    "the axis ranges of 000's Figs. 12(b), 13(b), 16(b) and 17(b) are 6 to 8 times our extremes, while our "
    "deviations follow the two-body propagation of the osculating orbits right after capture (which agree with "
    "000's own Figs. 6 and 9) to 1e-5; the published orbit deviations are not consistent with the published orbit "
    "changes. The pitch deviations (Figs. 14(b), 18(b)), which do not depend on the orbit, agree in size"
)

S8_RADIUS_DEVIATION = Published(10_000.0, "dR within −5,000 .. 10,000 m at 0.8 m/s (axis range)",
                                "000 Fig. 12(b)", Factor(2.0), ORBIT_DEVIATION_DEPARTURE)  # fmt: skip
S8_ANOMALY_DEVIATION = Published(-6e-3, "dθ down to ≈ −6e-3 rad at 0.8 m/s (axis range)", "000 Fig. 13(b)",
                                 Factor(2.0), ORBIT_DEVIATION_DEPARTURE)  # fmt: skip
S8_PITCH_DEVIATION = Published(-0.4, "dψ down to ≈ −0.4 rad at 0.8 m/s (axis range)", "000 Fig. 14(b)",
                               Factor(2.0))  # fmt: skip
KEPLER_AGREEMENT = AtMost(0.01)
"""Largest |dR - dR_two-body| over the peak |dR|: the deviation is the two-body orbits' own."""
S9_DV = 0.1
"""m/s, the magnitude error of every S9 case."""
S9_NORMAL_ALPHA = 0.01
"""rad, where 000 Fig. 10(b) is read (beyond the three S9 runs: the capture impulse alone)."""
S9_NORMAL = Published(3.5, "ΔV_N ≈ 3.5 m/s at α = 0.01 rad", "000 Fig. 10(b)", Relative(0.02))
S9_PERIGEE_FALLS = Above(0.0)
"""m; the smallest drop of r_p from one alpha to the next larger one."""
S9_RADIUS_DEVIATION = Published(1.5e4, "dR within ≈ ±1.5e4 m at α = 0.009 rad (axis range)", "000 Fig. 16(b)",
                                Factor(2.0), ORBIT_DEVIATION_DEPARTURE)  # fmt: skip
S9_ANOMALY_DEVIATION = Published(-8e-3, "dθ down to ≈ −8e-3 rad at α = 0.009 rad (axis range)", "000 Fig. 17(b)",
                                 Factor(2.0), ORBIT_DEVIATION_DEPARTURE)  # fmt: skip
S9_PITCH_DEVIATION = Published(-0.04, "dψ down to ≈ −0.04 rad (axis range)", "000 Fig. 18(b)", Factor(2.0))
S9_PITCH_SPREAD = Published(0.0, "pitch nearly the same for every α at one Δv", "000 §4.2, Fig. 18(b)",
                            AtMost(0.05))  # fmt: skip
"""Spread of the peak |dψ| over the alphas, relative to its mean."""

# S10, S11 (textbook; physics.md section 9.6)
S10_RISE_HALF_LENGTHS = Published(6.0, "apogee ≈ 6 l above the release point, first order in l/R", "textbook",
                                  Relative(0.05))  # fmt: skip
S11_PERIOD = Relative(0.01)
S11_AMPLITUDE_RAD = Published(0.01, "ψ(0) = 0.01 rad, no damping", "validation.md S11", Relative(0.01))
