# Atmosphere in motion for the plant (tiltwing_fdm.environment): steady wind, a 1-cosine gust and
# Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797 forms). Read by the fdm node (--params-file, after
# aircraft.yaml) and by the in-process chain (tiltwing sim, campaigns); the controller never reads
# it. Every key is validated against tiltwing_fdm.environment.ENVIRONMENT_SCHEMA (unit, range,
# meaning are declared there). Off by default: still air, the plant exactly as without this file.
# SI units; the wind direction in degrees (labelled). N = North-East-Down.
fdm:
  ros__parameters:
    wind:
      speed_mps: 0.0                  # steady horizontal wind speed
      from_deg: 0.0                   # blows from, clockwise from north (270: from the west)
    gust:
      amplitude_n_mps: [0.0, 0.0, 0.0]  # 1-cosine peak velocity of the air, N/E/D (D < 0: up-gust)
      start_s: 0.0                    # simulation time the gust starts
      duration_s: 1.0                 # rise and fall of the gust
    turbulence:
      intensity: "off"                # off | light | moderate | severe (W_20 15 / 30 / 45 kt low down)
      seed: 0                         # white-noise seed: the same seed flies the same turbulence
      min_airspeed_mps: 5.0           # lowest V in the time scale L/V (frozen field fails in hover)
