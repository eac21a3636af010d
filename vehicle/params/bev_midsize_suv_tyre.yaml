# bev_midsize on the SUV tyre (suv_pac2002), its rolling radius taken from the tyre file.
# The same car as bev_midsize.yaml, every value copied unchanged (sources beside them), but
# rolling_radius_m is left out: bev_midsize's 0.336 m is the Tesla Model 3's measured
# dynamic radius on the Sedan tyre (r0 0.344 m); on the SUV tyre's r0 of 0.409 m it would
# be 0.82 r0, a tyre pressed flatter than a loaded tyre ever rolls (0.85 .. 1.02 r0). Left
# out, the radius is the tyre file's effective rolling radius at a quarter of the car's
# weight (vehicle.chassis.tyre_geometry, Pacejka 2012 A3): Re = R0 - (Fz0 / Cz)
# (DREFF atan(BREFF rho) + FREFF rho) = 0.398 m = 0.97 r0 for 5396 N, and the vertical
# stiffness is the file's 248.3 kN/m. This is the car bench/slip_abs_catalogue.py builds
# ("own radius") for the SUV tyre; tests/vehicle/test_tyre_vehicle_audit.py keeps the two
# files' values equal.
# Kept from bev_midsize though a taller tyre changes them on a real car, so that a
# comparison of the two files shows the tyre's force curves and radius alone: cog_height_m
# (r0 is 0.062 m larger), unsprung_mass_per_wheel_kg and wheel_spin_inertia_kg_m2 (a 265/70
# R18 is heavier than a 245/40 R18), tyre_vertical_damping_N_s_per_m (the SUV file's
# VERTICAL_DAMPING is 500 N s/m), and the suspension rates, worked out with the Sedan's Cz.
# SI units unless the key says otherwise. "TUM" = TUM electric-car parameter set, see
# docs/references.md.
name: bev_midsize_suv_tyre
mass_kg: 2200.0                  # Polestar 2 2123 kg kerb + 75 kg driver (docs/references.md)
wheelbase_m: 2.735               # Polestar 2 (docs/references.md)
track_front_m: 1.54              # TUM
track_rear_m: 1.51               # TUM
front_axle_load_fraction: 0.53   # TUM: 53 % on the front axle
cog_height_m: 0.547              # TUM: 0.20 m above wheel centre + r0 0.347 m
unsprung_mass_per_wheel_kg: 45.0 # TUM wheel 20 kg + hub, brake, half the links (~25 kg, estimate)
body_roll_inertia_kg_m2: 1500.0  # TUM body Ixx
body_pitch_inertia_kg_m2: 2000.0 # TUM body Iyy
body_yaw_inertia_kg_m2: 2500.0   # TUM body Izz (unsprung masses are added by pack_params)
wheel_spin_inertia_kg_m2: 1.2    # TUM wheel Iyy (docs/references.md range 0.5-1.2)
# tyre_vertical_stiffness_N_per_m and rolling_radius_m are left out: the tyre file gives
# them (header; vehicle.chassis.tyre_geometry)
drag_coefficient: 0.267          # TUM Cd
frontal_area_m2: 2.36            # TUM
air_density_kg_m3: 1.204         # ISO standard air at 20 degC, 101.325 kPa
rolling_resistance_coefficient: 0.009  # EU tyre label class B-C: 6.6-9.0 N/kN
gravity_m_s2: 9.81               # standard gravity (9.80665), rounded
# Suspension: body bounce ~1.4 Hz, the usual comfort-tuned passenger-car value.
# Ride rate k_ride = ks kt/(ks + kt); front corner sprung mass ~535 kg:
# (2 pi 1.4)^2 x 535 = 41.4 kN/m ride rate -> ks = 48 kN/m with kt below.
spring_rate_front_N_per_m: 48000.0
spring_rate_rear_N_per_m: 46000.0    # rear corner ~475 kg at 1.45 Hz -> ride 39.4 kN/m
# Damping ratio ~0.3 of the body mode: c = 2 zeta sqrt(k_ride m)
damper_front_N_s_per_m: 2800.0
damper_rear_N_s_per_m: 2600.0
# Anti-roll bars as a linear rate on the left-right difference of wheel travel;
# front-biased (~60 % of roll stiffness) for understeer, a common set-up choice.
antiroll_front_N_per_m: 20000.0
antiroll_rear_N_per_m: 10000.0
tyre_vertical_damping_N_s_per_m: 2000.0    # Sedan_Pac02Tire.tir VERTICAL_DAMPING
# Low-speed tyre treatment (numerical regularisation, not car data):
slip_speed_floor_m_s: 0.3        # v_eps in max(|Vcx|, v_eps (1 - w)): slip ODE well-conditioned at low speed
low_speed_blend_m_s: 1.0         # carcass damping fades in below this speed (TNO VXLOW = 1 m/s)
# Carcass damping at standstill, ~0.5 of critical for carcass stiffness Kx/sigma_k
# ~114 kN/m against a quarter car of ~550 kg: 0.5 x 2 sqrt(114e3 x 550) ~ 8 kN s/m.
carcass_damping_long_N_s_per_m: 8000.0
carcass_damping_lat_N_s_per_m: 8000.0
# Residual carcass damping at every speed, damper / carcass stiffness (vehicle.chassis):
# MF-Swift's DAMP_RESIDUAL, 0.002 s in the public MF 6.x parameter sets (the PAC2002 .tir
# files carry none). Without it the wheel rings on its carcass at 12-27 Hz, damped only
# by the slip; README.md, "The residual carcass damper".
carcass_damping_residual_long_s: 0.002
relaxation_length_min_m: 0.05    # floor on sigma: keeps the slip ODE finite near lift-off (Fz -> 0)
# Steering (vehicle.chassis, "Steering"):
steering_ratio: 15.0             # steering-wheel / road-wheel angle; passenger cars 14-18 (Gillespie, Fundamentals of Vehicle Dynamics, 1992, ch. 8); mid value
ackermann_fraction: 0.5          # partial Ackermann; road cars sit between parallel (0) and full (1) steer, ~0.5 a common compromise (Milliken & Milliken, Race Car Vehicle Dynamics, 1995, sec. 19.2)
# Traction motors as generators (vehicle/powertrain.py): Polestar 2 Long Range Dual Motor
# (2020-2023), the car whose mass and wheelbase this file uses.
powertrain:
  layout: both                     # one permanent-magnet synchronous motor per axle (Polestar 2 LRDM; mypolestar2.com "Polestar 2 Specifications", drehmoment.net)
  motor_peak_torque_Nm: 330.0      # per motor: "two 150 kW and 330 Nm electric motors" (mypolestar2.com specifications; 660 Nm system)
  motor_peak_power_kW: 150.0       # per motor, same source (300 kW system)
  gear_ratio: 8.0                  # ASSUMED: no public figure found; single-speed EV reductions are 8-10:1, and 8 puts the 150 kW base speed (4340 rpm) at 69 km/h and 205 km/h (the car's top speed) at 13000 rpm, inside a PMSM's range
  motor_inverter_efficiency: 0.90  # ASSUMED wheel-to-battery efficiency in generation: PMSM ~95 % and SiC/IGBT inverter ~97-98 % near their best points, less in the part-load corners a stop sweeps through
  battery_charge_power_kW: 150.0   # the 78 kWh pack's peak DC charging power, "150 kW fast charging capability" (mypolestar2.com specifications), taken as what it accepts from regeneration
  regen_fade_start_kmh: 8.0        # regeneration fades out below this speed and ... (ASSUMED: production cars blend to friction at ~5-10 km/h, where motor torque control near zero speed is poor and creep-free stops need the friction brake)
  regen_fade_end_kmh: 2.0          # ... is gone here
