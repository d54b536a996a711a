# paper001_mc: paper 001's rest-to-rest slew (sim/scenarios/paper001_slew.scn) with the
# plant's inertia, the wheels' stored momentum H0 and the slew axis dispersed (issue 17).
# The firmware keeps its nominal inertia (fw.sc.j_*): the plant is what differs from it.
campaign.scenario = ../scenarios/paper001_slew.scn
campaign.runs     = 500 -
campaign.seed     = 1001 -
campaign.timeout  = 5 min
# a slew has no detumble and no "last orbit": the report's figures are the slew's own
campaign.figures  = final_attitude_error_deg final_rate_deg_s max_abs_voltage_V -

body.inertia        = normal(50 70 90, 1.667 2.333 3, 45 63 81, 55 77 99) kg*m^2   # +-10 % (3 sigma)
init.wheel_momentum = normal(20 0 0, 1, 17 -3 -3, 23 3 3) N*m*s
fw.slew.axis_x      = normal(-0.8, 0.05) -     # the firmware normalizes the axis
fw.slew.axis_y      = normal(0.33, 0.05) -
fw.slew.axis_z      = normal(0.47, 0.05) -

require.pointing             = final_attitude_error_deg < 1 deg
require.pointing.probability = 0.99 -
