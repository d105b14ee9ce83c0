"""The scenario schema's bounds: what a scenario file may say about each physical quantity, and why.

Every physical quantity is kept to what the model can integrate in a bounded time and what the messages can
carry, so that a scenario outside them is refused before anything starts (never an overflow, a singular mass
matrix or a run that does not end). The shipped scenarios sit far inside every one. The types below are the
schema's field types (``tether_ros.core.scenario.schema``); the physics' own rules (a mass >= 0, ...) are the core's.
"""

from __future__ import annotations

import sys
from typing import Annotated

from pydantic import Field

from tether_ros.core.physics.orbits import EARTH_RADIUS_M

STAMP_MAX_S = 2**31 - 1
"""s; builtin_interfaces/Time counts seconds in an int32: no time of a run (duration, event) may exceed it."""
MIN_CONTROL_STEP_S = 1e-6
"""s; stamps and the run's clock count whole nanoseconds: a step of at least a thousand changes by under 0.1 %
when rounded to them (1e-12 rounded to 0 ns, and the run never advanced)."""
MAX_GAIN_RADPS = 2.0 / MIN_CONTROL_STEP_S
"""rad/s, any loop's bandwidth or natural frequency: no loop sampled once a control step is stable above 2 per
step (:func:`tether_ros.core.run.feedback.unstable_gains`: the spin loop's limit is 0.83 per step, the axial
reset's at most 2, at damping_ratio 0.5), and no step is shorter than the shortest."""
MAX_CONTROL_STEPS = 1_000_000
"""Control steps in a run: each writes about a kilobyte of messages, so a run stays under about a GB of bag
and a quarter of an hour headless (the shipped runs have at most 9,000)."""
MAX_TURNS = 1e5
"""Turns of any rotation over a run (rate times duration over 2 pi): the integrator spends about 90 right-hand
side evaluations on a turn (DOP853 at rtol 1e-10), so rotation costs a run two minutes at most. The shipped
runs turn at most 1,100 times; S7 held for 30 days would turn 95,000 times."""
MAX_ORBIT_RADIUS_M = 1e9
"""m; beyond the Earth's sphere of influence (9.2e8 m) a point-mass Earth alone no longer describes an orbit."""
MU_RANGE_FACTOR = 10.0
"""earth.mu within this factor of the papers' value: the radius bounds are the Earth's, not another body's."""
MAX_MASS_KG = 1e9
"""kg, any body, the tether too (a million tonnes, over a thousand times the ISS); with the smallest body mass
below, mass ratios stay under 1e12, so the mass matrix keeps four significant digits and never turns singular."""
MIN_MASS_KG = 1e-3
"""kg, the lightest body that may carry a mass of its own (facility, counter-mass, captured payload)."""
MAX_MASS_RATIO = 1e6
"""The whole configuration's mass over the facility's: a facility lighter than a millionth of what it rides
on makes the axial motion so stiff that the integrator crawls (or the mass matrix turns singular)."""
MAX_LENGTH_M = 1e7
"""m, lengths and body radii: the Earth's radius and more (the papers' tethers are 10 to 50 km long)."""
MIN_LENGTH_M = 1e-3
"""m, the shortest tether or outrigger arm; shorter ones turn the mass moments to rounding."""
MAX_SPEED_MPS = 1e5
"""m/s, any speed (tip speeds, capture velocities): nine times the escape speed at the Earth's surface."""
MAX_ANGLE_RAD = 1e6
"""rad, any angle: its rounding (2e-10 rad at 1e6 rad) stays below what the integrator resolves."""
MAX_DENSITY_KGPM3 = 1e5
"""kg/m^3, over four times the densest element (osmium, 22,590 kg/m^3)."""
MAX_AREA_M2 = 1.0
"""m^2, a tether's cross-section (the papers' tethers have 63 mm^2)."""
MAX_STRENGTH_PA = 1e12
"""Pa, ten times the strength of graphene; a stronger material makes the taper's tip vanish to rounding."""
MAX_DAMPING_RATIO = 100.0
"""The axial reset's damping ratio: far above critical (1) it only slows the reset down."""
MAX_GRAVITY_ELEMENTS = 1000
"""gravity_elements, point masses per sub-span: each costs the right-hand side two gravity terms."""
MAX_SEGMENTS = 500
"""tether.segments, per sub-span: the explicit integrator's step shrinks as 1/N and each step costs N, so 500
costs 2,500 times what 10 cost, and each /tether/shape message carries 2N + 1 points (about 80 kB at 500)."""
MIN_YOUNGS_MODULUS_PA = 1e6
"""Pa; rubber has about 1e7: a softer tether stretches to several times its length under its own spin."""
MAX_YOUNGS_MODULUS_PA = 1e18
"""Pa, a million times graphene's (1e12): the rigid-limit checks (docs/flexible.md section 5.4) stiffen a tether
until its strain is below 1e-6, about 1e16 Pa on the papers' tethers; stiffer only shrinks the step further."""
MAX_ROOT_STIFFNESS_NMPRAD = 1e15
"""N m/rad of the root clamp: a million times what holds the papers' largest torque (1e6 N m) within 1e-3 rad."""
MAX_ROOT_DAMPING_NMSPRAD = 1e15
"""N m s/rad of the root clamp, bounded as its stiffness."""
MIN_RTOL = 100 * sys.float_info.epsilon
"""The integrator's smallest relative tolerance: scipy's solve_ivp raises a smaller one to this anyway."""
MIN_ATOL = 1e-20
"""The integrator's smallest absolute tolerance: each state component's error is scaled by atol + rtol |y|,
and at 1e-200 that scale overflows the error norm on a component that starts at 0 (the work integrals)."""
MAX_ATOL = 1.0
"""The integrator's absolute tolerance, in SI units of every state component (m, rad, m/s)."""
MAX_INTEGRATOR_STEPS = 100_000_000
"""integrator.max_steps: solver steps in one control step, about an hour of a lumped tether's evaluations."""
MIN_TIME_RATE = 1e-3
"""time.rate (simulated s per wall s) of a paced run: slower, a run of one minute takes 17 hours."""
MAX_TIME_RATE = 1e9
"""time.rate: any faster is as fast as the run goes."""
MIN_SPLIT_SIZE_BYTES = 1024
"""record.split_size: rosbag2_storage_mcap's smallest split (tether_ros.bags.writer.MIN_SPLIT_SIZE_BYTES)."""
MIN_SPLIT_DURATION_S = 1.0
"""record.split_duration: rosbag2 splits by whole seconds (max_bagfile_duration)."""
MAX_EVENTS = 1000
"""Events of a scenario, and event requests pending in a run (capture_event_node refuses more): the run scans the
pending ones at every event it applies (the shipped scenarios have 2)."""
MAX_EVENT_ID_CHARS = 100
"""Characters of an event's id or group: they name log lines, reports and service answers (the shipped ones have
under 20; a request with a 200,000-character id was taken)."""
MAX_NAME_CHARS = 100
"""Characters of a scenario's name: it names log directories and bag files (255 bytes each at most)."""
MAX_SCENARIO_BYTES = 1024 * 1024
"""Bytes of a scenario file (the shipped ones have under 3 KB; a thousand events take about 200 KB)."""
MAX_INTEGER_CHARS = 1000
"""Characters of an integer in a scenario's YAML. No value needs more than 20 (int64), and a longer one is
refused by the schema naming its key (a float's range ends at 309 digits); but Python refuses to convert more
than 4,300 digits at all (a ValueError before the schema sees it)."""
MAX_NESTING_DEPTH = 32
"""Nesting of a scenario's YAML: the schema's deepest value (events.N.velocity.vector.N) is 6 levels down."""

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Mass = Annotated[float, Field(ge=MIN_MASS_KG, le=MAX_MASS_KG, allow_inf_nan=False)]
"""kg, a body that must have a mass."""
MassOrNone = Annotated[float, Field(le=MAX_MASS_KG, allow_inf_nan=False)]
"""kg, a body that may be absent (0; >= 0 is the core's rule, :class:`~tether_ros.core.physics.model.EndBody`)."""
Length = Annotated[float, Field(ge=MIN_LENGTH_M, le=MAX_LENGTH_M, allow_inf_nan=False)]
Radius = Annotated[float, Field(le=MAX_LENGTH_M, allow_inf_nan=False)]
"""m, a body's radius (0: a point mass; >= 0 is the core's rule)."""
Offset = Annotated[float, Field(ge=-MAX_LENGTH_M, le=MAX_LENGTH_M, allow_inf_nan=False)]
OrbitRadius = Annotated[float, Field(gt=EARTH_RADIUS_M, le=MAX_ORBIT_RADIUS_M, allow_inf_nan=False)]
"""m, from the Earth's centre: above its surface (orbits.EARTH_RADIUS_M), inside its sphere of influence."""
Speed = Annotated[float, Field(ge=-MAX_SPEED_MPS, le=MAX_SPEED_MPS, allow_inf_nan=False)]
PositiveSpeed = Annotated[float, Field(gt=0.0, le=MAX_SPEED_MPS, allow_inf_nan=False)]
Angle = Annotated[float, Field(ge=-MAX_ANGLE_RAD, le=MAX_ANGLE_RAD, allow_inf_nan=False)]
Rate = Finite
"""rad/s; bounded by :data:`MAX_TURNS` over the duration (Scenario._check_rates)."""
Gain = Annotated[float, Field(gt=0.0, le=MAX_GAIN_RADPS, allow_inf_nan=False)]
"""rad/s, a loop's bandwidth; bounded over the control step by the sampled loop's stability
(:func:`tether_ros.core.run.feedback.unstable_gains`, Scenario._check_rates)."""
Instant = Annotated[float, Field(ge=0.0, le=STAMP_MAX_S, allow_inf_nan=False)]
"""s of simulation time, from 0 to what a stamp carries."""
Vector2 = Annotated[list[Speed], Field(min_length=2, max_length=2, description="x, y in frame 'eci'")]
Limit = Annotated[float, Field(allow_inf_nan=True)]
"""An actuator limit: ``.inf`` (unlimited) allowed; > 0 is the core's rule
(:class:`~tether_ros.core.physics.model.ActuatorLimits`)."""
