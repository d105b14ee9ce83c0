# Osculating Keplerian elements of one body in the orbit plane (two-body, point-mass Earth).
# Angles are measured in the Earth-centred inertial frame "eci" (x, y span the orbit plane).

std_msgs/Header header         # stamp = simulation time; frame_id = "eci"
string body                    # "com", "facility", or the id of a released body

float64 semi_major_axis        # m; negative for a hyperbolic orbit
float64 eccentricity           # 1 (dimensionless)
float64 argument_of_perigee    # rad, from the x axis of "eci"
float64 true_anomaly           # rad, in [0, 2 pi)
float64 perigee_radius         # m
float64 apogee_radius          # m; +inf when the orbit is not bound
float64 period                 # s; +inf when the orbit is not bound
float64 specific_energy        # J/kg (v^2/2 - mu/r)
float64 c3                     # m^2/s^2, characteristic energy = 2 * specific_energy
bool escape                    # true when specific_energy >= 0 (the body leaves Earth)
