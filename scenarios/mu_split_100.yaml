# mu-split stop from 100 km/h: dry asphalt under the left wheels, a snow-like surface under
# the right ones, and no one at the wheel (the steering held straight).  Per-wheel ABS keeps
# the car braking, and the split yaw moment turns it toward the high-friction (left) side
# until it spins (README, "A car that spins").  With `driver: {steering: preview}` and
# `abs: {type: slip}` the car stays straight (README, "Split adhesion above the regulation's
# 50 km/h"); R13-H's split test with the driver is scenarios/catalogue/split_50.yaml.
name: mu_split_100
description: "mu-split stop from 100 km/h: mu 1.0 left, 0.3 right, ABS on"
vehicle: bev_midsize
tyre: {model: mf, file: sedan_pac2002, relaxation_scale: 0.3, lmuv: 0.15}
actuator: {design: optimised}
road:
  segments:
    - {x_from_m: 0.0, mu_left: 1.0, mu_right: 0.3}
initial_speed_kmh: 100.0
driver: {t_start_s: 0.1, p_demand_bar: 150.0, rear_share: 0.45, ramp_s: 0.0}
abs: {enabled: true}
sim: {t_end_s: 12.0, dt_s: 1.0e-4, vehicle_substeps: 10, output_dt_s: 1.0e-3}
