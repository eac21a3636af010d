# dehb tune gains of ringing_rotor.yaml, as the co-design fitted them (scenarios/codesign.py)
cycle_s: 0.001
current_limit_over_I_max: 1.1
generator_accel_fraction: 0.8
generator_bandwidth_rad_s: 30.0
designs:
  ringing_rotor:
    position:
      Kp_V_per_m: 16492.571187528894
      Ki_V_per_m_s: 452942.04065215023
      Kd_V_s_per_m: 75.06614532404438
      Tf_s: 0.001
      Tt_s: 0.018206050341212237
    pressure:
      Kp: 0.8226613737496398
      Ki_per_s: 7.5310254771680425
      Kd_s: 0.0
      Tf_s: 0.001
      Tt_s: 0.054618151023636714
      dp_max_bar: 30.0
      p_on_bar: 1.0
    tuning:
      wc_position_rad_s: 109.8535905655873
      td_position: 0.5
      wc_pressure_rad_s: 36.61786352186243
      cycle_s: 0.001
      rule_met_with_reserve: true
