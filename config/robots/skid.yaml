# edgetrack robot configuration. Units: m, s, rad unless the key ends in _deg.
# Every field is optional in a user's file: a missing one takes this preset's value.
robot: skid      # skid | car | 4ws
y_d: 1          # m, desired lateral offset; > 0: structure on the right
v_desired: 0.5   # m/s
geometry:
  wheelbase: 0.6      # L, m
  half_track: 0.25     # T, m
  front_length: 0.5   # L1, m, reference point to the front
  safety_margin: 0.05  # m, added to T in the collision bound (trunk radius, canopy)
limits:
  v_max: 1
  omega_max: 1.5
  steer_max_front_deg: 30
  steer_max_rear_deg: 0
  steer_rate_max_front_deg: 60   # deg/s
  steer_rate_max_rear_deg: 60    # deg/s
gains:              # negative; or give settling_distance_y / settling_time_theta / settling_distance_r (k = -3/d)
  k_y: -0.5         # 1/m
  k_theta: -5     # 1/s (Eq. 10, time domain)
  k_r: -3         # 1/m (Eq. 22, 4WS only)
speed_profile:      # skid-steer only (section 4.2)
  threshold_deg: 30   # v = 0 beyond this heading error
  plateau: 0.5         # full speed below plateau * threshold
rear_switch:        # 4WS only, Eq. (24)
  threshold_deg: 15
  smooth: false
  smooth_width_deg: 6
guards:             # singularities, see docs/control.md
  alpha_min: 0.1
  theta_d_max_deg: 80
  fallback_start_deg: 70
  fallback_end_deg: 85
actuators:          # 95 % settling times of the first-order lags (simulation)
  v_settling_time: 0.1
  omega_settling_time: 0.1
  steer_settling_time: 0.1
