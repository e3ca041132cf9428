# Robustness of the control law to plant-model mismatch and turbulence (docs/robustness.md).
#
# The paper mission (sec:res:sim), flown by the scripted pilot, 200 times. Each run scales the
# plant's (the simulated aircraft's, params/aircraft.yaml) mass, inertias and aerodynamic
# coefficients by its own factor drawn uniform in [0.8, 1.2]; the controller's onboard model
# (params/onboard_model.yaml) keeps the nominal values, so the NDI meets an aircraft up to 20 %
# away from the one it inverts. plant.<key> reaches the plant only (tiltwing_tools.campaign_run).
#
# Run:    tiltwing campaign campaigns/robustness.yaml --workers 2 --out runs/robustness
# Report: tiltwing campaign-report runs/robustness --command "<the command above>" (Markdown on stdout)
name: robustness
seed: 20261218
pilot: mission
mission: ../params/missions/paper_mission.yaml
t_max_s: 400          # the nominal mission ends at about 240 s; a run not done by 400 s is incomplete
rate_hz: 100
random:
  n: 200
  factors:
    # ---- mass and inertia (factors on the plant's values) ------------------------------------
    plant.mass_kg: {uniform: [0.8, 1.2]}
    plant.inertia.jxx_kgm2: {uniform: [0.8, 1.2]}
    plant.inertia.jyy_kgm2: {uniform: [0.8, 1.2]}
    plant.inertia.jzz_kgm2: {uniform: [0.8, 1.2]}
    # ---- aerodynamic coefficients: lift slopes, drag, pitching moment, control effectiveness --
    plant.aero.cl_alpha_2d_per_rad: {uniform: [0.8, 1.2]}
    plant.aero.cd0: {uniform: [0.8, 1.2]}
    plant.aero.cd90: {uniform: [0.8, 1.2]}
    plant.aero.cm0: {uniform: [0.8, 1.2]}
    plant.aero.elevon_tau: {uniform: [0.8, 1.2]}
    plant.aero.elevon_cm_per_rad: {uniform: [0.8, 1.2]}
    plant.fin.cl_alpha_per_rad: {uniform: [0.8, 1.2]}
    plant.fuselage.cda_m2: {uniform: [0.8, 1.2]}
    plant.airbrake.cw: {uniform: [0.8, 1.2]}
    # ---- moderate Dryden turbulence, its own seed per run (params/environment.yaml) ----------
    param.environment.turbulence.intensity: {choice: [moderate]}
    param.environment.turbulence.seed: {integer: [0, 2147483647]}
