# What the dynamics applied for one payload event (or one simultaneous group of events).

std_msgs/Header header         # stamp = simulation time of the event
string id                      # the request's id, or the group's name for requests applied together
uint8 kind                     # PayloadEventRequest.KIND_*
uint8 end                      # 1, 2, or 3 for both ends
float64 time                   # s, exact simulation time the event was applied

float64 mass_change            # kg, mass added to the tether (negative for a loss or release)
float64 end1_mass_before       # kg
float64 end1_mass_after        # kg
float64 end2_mass_before       # kg
float64 end2_mass_after        # kg

float64 spin_rate_before       # rad/s, inertial
float64 spin_rate_after        # rad/s, inertial
geometry_msgs/Vector3 com_velocity_before  # m/s ("eci")
geometry_msgs/Vector3 com_velocity_after   # m/s ("eci")
float64 com_velocity_tangential_change     # m/s, along the facility's velocity direction
float64 com_velocity_normal_change         # m/s, along the outward local vertical
float64 energy_dissipated      # J, kinetic energy lost in the event (>= 0 for a capture)

OrbitElements com_orbit_before
OrbitElements com_orbit_after
string released_body_id        # id of the body that left, empty for a capture
