# Test campaign (tests/py/test_mc.py): 20 short runs of the default mission's dispersions.
campaign.scenario = ../../sim/scenarios/default.scn
campaign.runs     = 20 -
campaign.seed     = 42 -
campaign.timeout  = 5 min
run.duration      = 300 s

body.inertia             = normal(20 20 20, 0.6667, 18, 22) kg*m^2
coil.max_dipole          = uniform(6.65 6.65 6.65, 7.35) A*m^2 
init.q_BO                = attitude() -
init.omega_BN            = direction(uniform(0, 3)) deg/s
mag.noise                = choice(30, 50, 70) nT
fault.gyro.0.probability = 0.3 -
fault.gyro.0.kind        = stuck
fault.gyro.0.start       = uniform(50, 200) s

require.rate             = final_rate_deg_s < 3 deg/s
require.rate.probability = 0.8 -
# met by about half the runs: some rows are requirement_missed (their outputs are kept)
require.calm             = final_rate_deg_s < 1.5 deg/s
require.calm.probability = 0.1 -
