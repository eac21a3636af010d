# ISO 7975 (braking in a turn, open-loop method) read as a closed-loop test: steady turn on a
# 100 m radius at 80 km/h (lateral acceleration ~4.9 m/s^2, ISO 7975's 5 m/s^2 level): the
# lane-keeping driver holds the circle and the accelerator holds the speed (hold_speed) for 8 s,
# long enough for the car to settle from its start on the circle's tangent into the steady
# turn ISO 7975 brakes from (the slowest mode, the driver's lane loop, has a ~8 s period), then
# the accelerator is released and a full ABS stop starts. The catalogue asks for no lock and for
# the car to stay within 0.5 m of its lane.
name: turn_iso7975
description: "ISO 7975 braking in a turn: R 100 m, 80 km/h, full ABS stop, driver steering"
tyre: {model: mf, file: sedan_pac2002, relaxation_scale: 0.3, lmuv: 0.15}   # relaxation as emergency_130.yaml; LMUV 0.15: locked-wheel friction on dry asphalt drops ~15-20 % from 20 to 100 km/h
road:
  path_radius_m: 100.0
  segments:
    - {x_from_m: 0.0, mu_left: 1.0, mu_right: 1.0}
initial_speed_kmh: 80.0
driver: {steering: preview, hold_speed: true, t_start_s: 8.0, p_demand_bar: 150.0, rear_share: 0.45, ramp_s: 0.0}
abs: {enabled: true}
sim: {t_end_s: 14.0, dt_s: 1.0e-4, vehicle_substeps: 10, output_dt_s: 1.0e-3}
