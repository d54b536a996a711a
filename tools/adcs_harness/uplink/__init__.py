"""The on-board orbit's uplink: least-squares fit to the truth (orbit_uplink) or from a TLE (tle_uplink)."""
