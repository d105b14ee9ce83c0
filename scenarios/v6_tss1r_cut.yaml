# V6 (outside the three papers): TSS-1R, 1996-02-25. The Tethered Satellite hung 19,695 m above the Shuttle Columbia
# in a ~300 km orbit at 28.5 deg when the tether broke near the top of the deployer boom; the satellite flew off with
# the whole deployed tether trailing below it. Here the rigid model cuts the upper sub-span at its root (u = 0): the
# satellite and the 19,695 m of tether leave as one rigid rod. Flown afterwards: satellite ~316 x 413 km, Shuttle
# 291 x 299 km; a release of the satellite alone from a circular orbit (v6_tss1r_release) gives ~315 x 435 km.
# Inputs, each with its source (docs/validation.md, "TSS-1R"):
#   satellite 518 kg, 1.6 m across: Science News, "TSS-1: the science mission that got away" (1992); NSSDC 1996-012B
#   deployed length 19,695 m, 28.5 deg, break near the boom's top: Stone et al., "The TSS-1R mission: overview and
#     scientific context", Geophys. Res. Lett. 25 (1998)
#   the orbit: the Shuttle's flown 291 x 299 km (the TBS satellite encyclopedia, TSS 1R), taken as the system's
#     centre of mass's before the break (the Shuttle is 99.4 % of the mass; the cut moves it by under a kilometre)
#   the break at the Shuttle's apogee: ASSUMED (its time, 7:30 p.m. CST on 1996-02-25, is in NASA's STS-75 Mission
#     Control Status Report 8, its phase in the orbit in none of the sources searched); the flown apsides point to
#     it: the cut adds its own 52 km of apsis spread to the Shuttle's 4 km, and only near the Shuttle's apogee do
#     the two subtract to the flown 48.5 (docs/validation.md; the report shows the other phases)
#   tether 2.54 mm across: satobs.org/tss.html; 0.24 cm: Eos 72 (1991), "The flight of the tethered satellite system"
#   tether 8.2 kg/km: ASSUMED (the value the Tethers in Space Handbook, Cosmo & Lorenzini 1997, is usually quoted
#     for; not found in the sources searched): material_density is 8.2e-3 kg/m over the 2.54 mm cross-section
#   orbiter 110,874 kg: midway between Columbia's liftoff (118,610 kg) and landing (103,138 kg) masses on STS-75
#     (spacefacts.de, astronautix.com); ASSUMED at the break; the released orbit moves < 0.1 km across that range
# Assumed by the model: the tether is straight and rigid along the local vertical (it hung so, gravity-gradient
# stabilised); the rigid model needs two sub-spans of one density, so the facility sits 12 m above end 2 (a 0.1 kg
# stub below the Shuttle, no body at its end: the boom's length, negligible); no drag, no electrodynamic force.
name: v6_tss1r_cut
description: "V6: TSS-1R, the tether cut at the Shuttle: the satellite and 19.7 km of tether leave as one rod"
duration: 2800.0             # s, about half an orbit (T = 5,425 s): the released body reaches its apogee
control_step: 10.0           # s
earth:
  mu: 3.986004418e14          # m^3/s^2
facility:
  mass: 110874.0              # kg, the orbiter (assumed, above)
  radius: 0.0                 # m
tether:
  half_length: 9853.5         # m, (19,695 + 12) / 2: the deployed tether and the 12 m stub
  material_density: 1618.2906979397874  # kg/m^3, 8.2e-3 kg/m over 5.0670747909749785e-6 m^2
  cross_section_area: 5.0670747909749785e-6  # m^2, 2.54 mm across
ends:
  end1: {equipment_mass: 0.0, payload_mass: 518.0, radius: 0.8}   # the satellite, 1.6 m across
  end2: {equipment_mass: 0.0, payload_mass: 0.0, radius: 0.0}     # nothing: the end of the stub
gravity_elements: 3
initial_state:
  com_orbit:                  # the system on the Shuttle's flown orbit, broken at its apogee (assumed, above)
    perigee_radius: 6669137.0 # m, 6,378,137 + 291,000
    apogee_radius: 6677137.0  # m, 6,378,137 + 299,000
    true_anomaly: 3.141592653589793  # rad: at the apogee
    psi: 0.0                  # hanging along the local vertical, end 1 (the satellite) up,
    psi_dot: 0.0              # turning with it
    z: -9841.5                # m, the facility 12 m above end 2: the upper sub-span is the 19,695 m deployed
actuators:
  motor_reaction: lvlh
controller:
  modes: [constant]
  motor_torque: 0.0           # N m
  axial_force: 0.0
events:
  - id: break
    kind: sever
    end: 1
    trigger: time
    time: 0.0
    at: 0.0                   # at the root: the Shuttle end
integrator:
  method: DOP853
  rtol: 1.0e-10
  atol: 1.0e-12
