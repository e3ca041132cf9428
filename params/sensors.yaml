# Sensors between the flight dynamics and the flight control system (package tiltwing_fdm, read
# by the fdm node and the in-process chain). Model, keys and defaults: docs/sensors.md; schema
# with ranges: tiltwing_fdm.sensors.SENSORS_SCHEMA. Per channel: noise std (sigma, Gaussian,
# seeded), constant bias, transport delay (s, rounded to plant steps) and sample rate (Hz,
# sample-and-hold; 0 = every plant step). Units are in the key names (deg at this edge only).
fdm:
  ros__parameters:
    sensors:
      enabled: false          # false: the flight control system sees exactly the true state
      seed: 0                 # noise seed: a run repeats per seed
      rates:                  # rate gyros, omega^B (p, q, r)
        sigma_degps: [0.02, 0.02, 0.02]
        bias_degps: [0.0, 0.0, 0.0]
        delay_s: 0.0
        rate_hz: 0.0
      attitude:               # attitude reference (phi, theta, psi)
        sigma_deg: [0.02, 0.02, 0.02]
        bias_deg: [0.0, 0.0, 0.0]
        delay_s: 0.0
        rate_hz: 0.0
      specific_force:         # accelerometers, load factor n^B (eq:loadfactor)
        sigma_g: [0.001, 0.001, 0.001]
        bias_g: [0.0, 0.0, 0.0]
        delay_s: 0.0
        rate_hz: 0.0
      velocity:               # satellite navigation, v^N (north, east, down)
        sigma_mps: [0.01, 0.01, 0.01]
        bias_mps: [0.0, 0.0, 0.0]
        delay_s: 0.0
        rate_hz: 0.0
      altitude:               # altimeter, -r^N_z (h_hat shifts with its error)
        sigma_m: 0.1
        bias_m: 0.0
        delay_s: 0.0
        rate_hz: 0.0
      air_data:               # pitot and vanes: true/calibrated airspeed, alpha, beta
        airspeed_sigma_mps: 0.2
        airspeed_bias_mps: 0.0
        alpha_sigma_deg: 0.2
        alpha_bias_deg: 0.0
        beta_sigma_deg: 0.2
        beta_bias_deg: 0.0
        delay_s: 0.0
        rate_hz: 0.0
