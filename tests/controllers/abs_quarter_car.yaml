# ABS ECU parameters for the quarter-car plant of tests/controllers/test_abs.py (25 ms
# first-order actuator, 30 N m/bar, tyre peak at 10 % slip): the values the logic was first
# tuned on there.  The shipped file, controllers/params/abs.yaml, is tuned for the 14-DoF car
# with the DEHB corners and is checked by tests/scenarios/test_closed_loop.py.
# ABS ECU (acceleration-threshold logic, Bosch style; controllers/abs.py), one value a line.
# No public source gives numeric thresholds (docs/references.md, "ABS logic"): each value below is
# a choice with its reasoning.  Unless marked CALIBRATED, values were chosen before the
# quarter-car test (tests/controllers/test_abs.py) was run.  Units in the key; g = 9.80665 m/s^2.

# --- timing and sensing -------------------------------------------------------------------
cycle_time_ms: 5.0                 # ECU loop period; ABS ECUs run at 5-10 ms, 5 ms keeps the threshold detection delay below the 20-30 ms actuator lag
wheel_radius_m: 0.34               # nominal rolling radius coded in the ECU (wheel speed = omega * r); 215/55 R18 dynamic radius ~0.335-0.34 m (docs/references.md: TUM r0 0.347 m, Tesla Model 3 0.336 m)
accel_filter_ms: 5.0               # first-order low-pass on the differentiated wheel speed; one ECU cycle: rejects sensor-tooth jitter without delaying the -a detection by more than ~1 cycle

# --- thresholds (the -a, +a, +A, lambda1 of the Bosch cycle) -------------------------------
decel_threshold_g: 1.6             # -a, as a magnitude. CALIBRATED on the quarter car (tests/controllers/test_abs.py): a wheel at constant slip decelerates with the car (~1 g on dry asphalt), and the stepped re-apply adds ~0.3-0.5 g at 130 km/h, so at 1.4 g every step tripped -a and the wheel cycled at 13/s at 4 % slip (MFDD 8.2 m/s^2); 1.6 g, the top of the usual 1.2-1.6 g band, trips only past the friction peak
accel_threshold_g: 1.0             # +a: a wheel re-accelerating by more than 1 g is running back towards vehicle speed, i.e. back on the stable side
accel_high_threshold_g: 8.0        # +A: re-acceleration this strong means the brake torque is far below the tyre's grip, so pressure may be built quickly (chosen in the 5-10 g band)
slip_threshold: 0.12               # lambda1: just past the ~0.10 slip of peak friction on dry asphalt, so reduction starts only once the wheel is really past the peak and not on a -a transient

# --- pressure modulation ------------------------------------------------------------------
reduce_rate_bar_per_s: 1000.0      # dump rate of the pressure reference: 60 bar (the lock pressure of a dry-road front wheel) in 60 ms, a hydraulic ABS outlet valve's speed. CALIBRATED between 800 and 1500: 1500 dumped too deep (slip mean 5 %), 800 let the wheel run past 0.5 slip for 5-30 ms
build_rate_bar_per_s: 800.0        # build while above +A (phase 4): about half the ~1500 bar/s of the driver's first application
reapply_step_bar: 2.0              # stepped re-apply (phase 6): step height; with the period below 50 bar/s on average, 8 times slower than the ~400 bar/s of the first application measured on the quarter car (docs/references.md: 5-10 times slower). CALIBRATED: 4 bar steps each tripped -a
reapply_period_ms: 40.0            # stepped re-apply: time between steps (8 ECU cycles), longer than the actuator's 20-30 ms settling so that each step's wheel transient is over before the next; gives ~7 cycles/s on the quarter car
hold_time_ms: 20.0                 # phase 3 hold: if +a is not reached within this time and slip is still beyond lambda1, reduce again (the low-friction branch of the Bosch cycle)
pressure_model_lag_ms: 25.0        # ECU's first-order model of the corner pressure loop, used to freeze the reference at the pressure actually reached (not the driver's 150 bar demand) when -a is passed; DEHB corner loop 20-30 ms

# --- vehicle reference speed and switch-off ------------------------------------------------
ref_ramp_decel_g: 1.2              # without accelerometer: the ramp slope, the highest deceleration a car reaches on dry road (~1.1-1.2 g); the reference then follows the fastest wheel, ~7 % below the car under ABS
ref_ramp_margin_g: 0.005           # with accelerometer: the ramp falls this much faster than measured, so that a sensor offset up to this size cannot hold the reference above the car; an offset-learned (against the wheel speeds while cruising) MEMS sensor; 0.02 g let the reference sink 5-7 % below the car by 10 m/s, because under ABS no wheel returns to zero slip
switch_off_speed_m_per_s: 2.5      # ABS off below this reference speed (p_ref = driver demand): slip is ill-defined near standstill; production systems hand over at ~2-3 m/s
ref_rise_limit_g: 5.0              # no practical limit: the quarter car's wheel does not overshoot the car
accelerometer_filter_ms: 0.0       # the quarter car's accelerometer is noise-free
p_min_active_bar: 0.0              # the quarter car's actuator has no pad-disc gap
first_apply_rate_bar_per_s: 100000.0  # no gradient limit: the driver's 1500 bar/s ramp is the first application
rear_select_low: 0                 # one wheel: nothing to select

# the friction-adaptive features of controllers/params/abs.yaml, switched off: this rig tests the
# fixed-rate Bosch cycle
first_apply_lead_bar: 1000.0
reduce_rate_rel_per_s: 0.0
deep_slip: 1.0
deep_reduce_factor: 1.0
reapply_jump_fraction: 0.0
reapply_rate_rel_per_s: 0.0
reapply_escalation_s: 10.0
slip_trip_factor: 0.0
slip_threshold_min: 0.5
yaw_moment_delay_offset_bar: 0.0
yaw_moment_delay_rate_bar_per_s: 0.0
split_ratio: 0.6
yaw_moment_cut_bar_per_rad: 0.0
yaw_moment_cut_deadband_deg_per_s: 2.0
slip_filter_ms: 0.0
p_min_deep_slip_bar: 0.0
deep_slip_release_ms: 0.0
first_apply_lead_rel: 0.0
release_decel_g: 0.0
release_scales_with_friction: 0.0  # off, as the release it scales (release_decel_g 0) and -a (threshold_friction_* 1.0)
release_until_bar: 3.0
release_until_fraction: 0.0
first_release_fraction: 1.0
first_release_outright_below_bar: 0.0
first_apply_contact_ms: 0.0
threshold_friction_floor_g: 1.0   # a fixed -a (floor = full)
threshold_friction_full_g: 1.0
threshold_friction_decay_g_per_s: 1.0
