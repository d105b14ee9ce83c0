"""A minimal external controller for tether_ros: a PD law on the tether's spin rate."""
