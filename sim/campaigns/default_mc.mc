# default_mc: the default mission (sim/scenarios/default.scn) over its dispersions (issue 17).
# B-dot detumble from any rate up to 3 deg/s in any direction and any attitude, then
# three-axis magnetic stabilization, 4 orbits.  Format: tools/mc_campaign.py (tools/mc.py runs it).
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
