# The paper's Section 4.2 manoeuvre: emergency stop from 130 km/h on a dry, high-friction
# road, ABS on, the optimised DEHB (Table 2a) at all four corners.
# Paper: MFDD 8.986 m/s^2, stopping distance 82.21 m.
name: emergency_130
description: "Emergency stop from 130 km/h, dry asphalt, ABS on, optimised DEHB (paper Sec. 4.2)"
vehicle: bev_midsize
tyre:
  model: mf
  file: sedan_pac2002
  mu_scale: 0.90          # CALIBRATED (issue 11): the paper's road and tyre are unknown; the ABS retuned on the whole catalogue (scenarios/catalogue/) brakes at 9.77 m/s^2 on the Sedan tyre's own friction, so the paper's road is taken as 0.90 of it (MFDD 9.07 against the paper's 8.986, 81.69 m against 82.21; 8.98 and 82.05 m before the car's residual carcass damper, which moved every stop: 0.89 would give 8.98 m/s^2 and 82.43 m but the no-ABS twin 6.67 against 6.83, README). The ABS is not tuned to this stop
  relaxation_scale: 0.3   # TNO LSGKP/LSGAL: the Sedan PAC2002 file gives a longitudinal relaxation length of 0.8-1.4 m (PTX1 2.37 x R0); measured passenger-car values are 0.04-0.3 m (relaxation-length literature). At 1.0 the wheel-tyre mode rings at ~8 Hz with 30 % wheel-speed overshoot after each ABS release
  lmuv: 0.03              # CALIBRATED (issue 11) with mu_scale: TNO LMUV, sliding friction falls with slip speed, mu / (1 + LMUV Vs / 16.6 m/s). The catalogue's roads take 0.15 (locked-wheel friction on dry asphalt drops ~15-20 % from 20 to 100 km/h, skid-trailer speed gradient); the paper's locked wheels (no-ABS MFDD 6.83 m/s^2) lose less: 0.03 gives 6.76 m/s^2 on the 0.90 road
actuator:
  design: optimised
road:
  grade_pct: 0.0
  segments:
    - {x_from_m: 0.0, mu_left: 1.0, mu_right: 1.0}
initial_speed_kmh: 130.0
driver:
  t_start_s: 0.1        # the driver's demand starts here; stopping distance counts from it
  p_demand_bar: 150.0   # panic stop: the full design pressure (paper Sec. 3.1: p_max = 150 bar)
  rear_share: 0.45      # rear demand per wheel = 0.45 x front: the ideal distribution at 1 g (axle loads 0.53 + h/L = 0.73 front, 0.27 rear, rear discs 115/130 mm), which a conventional system builds in with a smaller rear caliper
  ramp_s: 0.0           # a step: the driver stamps on the pedal
abs:
  enabled: true
sim:
  t_end_s: 10.0
  dt_s: 1.0e-4
  vehicle_substeps: 10
  output_dt_s: 1.0e-3
