# default_mc: the default mission (sim/scenarios/default.scn) over its dispersions (issue 17).
# B-dot detumble from any rate up to 3 deg/s in any direction and any attitude, then
# three-axis magnetic stabilization, 4 orbits.  Format: tools/adcs_harness/campaign/mc_campaign.py (tools/adcs_harness/campaign/mc.py runs it).
campaign.scenario = ../scenarios/default.scn
campaign.runs     = 1000 -        # 1000/1000 passes demonstrate 0.997 (95 % lower bound 0.99701)
campaign.seed     = 20260117 -
campaign.timeout  = 10 min

# Mass properties: inertia +-10 % per axis (3 sigma, truncated there), products up to 0.5 kg m^2
body.inertia             = normal(20 20 20, 0.6667, 18, 22) kg*m^2
body.products_of_inertia = uniform(-0.5 -0.5 -0.5, 0.5) kg*m^2
# Residual dipole of a magnetically clean build: 0.01 A m^2 per axis (1 sigma), <= 0.03
body.residual_dipole     = normal(0 0 0, 0.01, -0.03, 0.03) A*m^2
# Coil strength +-5 % per axis
coil.max_dipole          = uniform(6.65 6.65 6.65, 7.35) A*m^2

# Initial state: any attitude; rate any direction, magnitude up to 3 deg/s (inertial)
init.q_BO                = attitude() -
init.omega_BN            = direction(uniform(0, 3)) deg/s

# Sensor errors around the default's parts (sim/plant/sensors.c)
mag.bias                 = normal(0 0 0, 150, -450, 450) nT
mag.noise                = uniform(30, 70) nT
gyro.bias                = normal(0 0 0, 0.01, -0.03, 0.03) deg/s
gyro.arw                 = uniform(0.2, 0.4) deg/sqrt(h)
sun.noise                = uniform(0.5, 1.5) deg

require.detumble             = detumble_time_s < 1.5 orbit
require.detumble.probability = 0.997 -
require.pointing             = max_attitude_error_last_orbit_deg < 10 deg
require.pointing.probability = 0.95 -

# What this campaign finds.  All 1000 runs (17.6 min on 2 workers here): detumble 1000/1000
# (95 % lower bound 0.9970: met; the slowest 6025 s of the 8595 allowed), pointing 397/1000
# (NOT demonstrated; p50 11.6 deg, p95 92 deg).  The first 60 (make report section 7): 23/60
# pass (p50 10.7 deg, p95 58 deg).  Each group of
# dispersions alone, the rest at the default's values:
#   residual dipole + coil strength   60/60 (p50 4.7 deg)
#   sensor errors                     60/60 (p50 4.2 deg)
#   initial attitude + rate           40/60 (p50 5.9, p90 37 deg): from an arbitrary attitude
#       after detumble law (7) needs more than the 2.5-3 orbits left (S vanishes at 180 deg)
#   inertia + products                19/60 (p50 18 deg): a product of inertia of 0.5 kg m^2
#       alone leaves a 9-10 deg standing error: gravity gradient 3 w0^2 J_xy = 1.8e-6 N m
#       balanced by k_S S with the designed k_S = 1.5e-5 N m (fw.magctrl.k_s)
#   everything, 8 orbits instead of 4 42/60 (p50 7.9, p90 11.7 deg)
# i.e. the requirement needs a stiffer law (7) or gravity-gradient compensation, not a
# longer run; the campaign states it as the mission would and reports the miss.
