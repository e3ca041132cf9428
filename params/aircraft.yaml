# Tandem tilt-wing eVTOL, Vahana-like (sec:config; A3 Vahana-like dimensions and mass).
# Read by tiltwing_fdm.vehicle.load_vehicle and by the fdm node (--params-file). Every key is
# validated against tiltwing_fdm.vehicle.FDM_SCHEMA (unit, range, meaning are declared there).
# SI units and radians. Body frame: origin at the CG, x forward, y right, z down.
fdm:
  ros__parameters:
    # ---- run parameters of the fdm node -------------------------------------------------------
    mode: realtime              # 'realtime' for a pilot in the loop; launches use 'lockstep' for batch runs
    rate_hz: 100.0              # fixed step (100-400 Hz usable); 100 Hz keeps tilt/gear modes well resolved by RK4
    lockstep_timeout_s: 1.0     # wall-clock wait for the command of the last state
    realtime_priority: 10       # realtime: SCHED_FIFO priority of the fdm where permitted, 0 = off (docs/performance.md)
    lockstep_wait_for: ""       # lockstep: nodes that must subscribe the state before it is published (launch: the recorder, the loop nodes, a scripted pilot)
    init:
      r_n_m: [0.0, 0.0, 0.0]    # start at the origin; z replaced by the gear's static height when on_ground
      euler_rad: [0.0, 0.0, 0.0]
      v_b_mps: [0.0, 0.0, 0.0]
      omega_b_radps: [0.0, 0.0, 0.0]
      on_ground: true           # the mission of sec:res:sim starts on the ground
      u: idle                   # on-ground idle: zero thrust, wings at 90 deg (hover), surfaces neutral

    # ---- mass and inertia ----------------------------------------------------------------------
    mass_kg: 750.0              # about 750 kg (A3 Vahana demonstrator ~745 kg MTOW)
    inertia:
      jxx_kgm2: 1400.0          # order of magnitude; wing and 8 motors far out in span dominate roll
      jyy_kgm2: 1100.0          # two wings at +-1.9 m dominate pitch
      jzz_kgm2: 2300.0          # ~ Jxx + Jyy for a flat mass distribution
      jxz_kgm2: 0.0             # assumed symmetric about the x-y plane to first order

    # ---- wings (two identical tilt wings) ------------------------------------------------------
    wing:
      span_m: 6.2               # about 6.2 m span per wing
      chord_m: 0.65             # 0.65 m chord -> 8.06 m^2 for both wings, aspect ratio 9.5
      front_x_m: 1.9            # front wing ahead of the CG by about 1.9 m
      front_z_m: 0.2            # ... and below it (0.4 m vertical separation split evenly)
      rear_x_m: -1.9            # rear wing behind the CG
      rear_z_m: -0.2            # ... and above it
      tilt_aligned: false       # the paper assumes both tilts aligned; the controller commands both, so off here

    # ---- strip aerodynamics (per strip; thin-airfoil theory and flat-plate post-stall) ---------
    aero:
      cl_alpha_2d_per_rad: 6.2832   # thin-airfoil theory 2 pi; 3D slope a0/(1+a0/(pi e AR)) = 5.1 /rad
      oswald: 0.9               # typical straight rectangular wing
      alpha0_rad: -0.035        # -2 deg: moderately cambered section (NACA 2412-like)
      alpha_stall_rad: 0.28     # 16 deg blend centre: C_Lmax 1.33 at 14 deg, clean-wing stall speed 33.5 m/s
      stall_blend_rad: 0.03     # ~2 deg blend to flat plate: smooth, no force jump over -180..180 deg
      cd0: 0.009                # section profile drag of a smooth laminar-ish section
      cd90: 1.98                # flat plate normal force at 90 deg (Hoerner)
      cm0: -0.02                # small nose-down moment of a mildly cambered section
      elevon_tau: 0.45          # 25 %-chord plain flap (thin-airfoil flap theory ~0.55, reduced for gaps)
      elevon_cm_per_rad: -0.35  # same flap theory, quarter-chord moment, reduced like tau
      elevon_tau_stalled: 0.2   # a flap still turns separated flow a little (assumed ~40 % of tau)

    # ---- propellers: 4 per wing, numbered left tip to right tip, front wing 1-4, rear 5-8 ---------
    prop:
      y_m: [-2.325, -0.775, 0.775, 2.325]  # one propeller centred on each quarter of the span (strip centres)
      radius_m: 0.7             # about 0.7 m; 1.4 m discs fit the 1.55 m strips with tip clearance
      hub_offset_m: 0.5         # hub ahead of the pivot along the chord (nacelle length)
      spin: [1, -1, 1, -1, -1, 1, -1, 1]   # alternating along each wing and mirrored front/rear: torques cancel
                                           # in pairs, diagonal pairs give differential-thrust yaw in hover
      torque_per_thrust_m: 0.06 # Q/T = (C_Q/C_T) D for a hover-optimised rotor, ~0.04 D
      slipstream_factor: 1.5    # wing sits ~1 radius behind the disc: slipstream between 1 w (disc) and 2 w (far)
      immersed_fraction: 0.9    # disc diameter 1.4 m over a 1.55 m strip

    # ---- propeller map and motors (tiltwing_model.propulsion, docs/power.md) -------------------
    # Generic fixed-pitch form of published propeller data (NACA TR-640; UIUC propeller database):
    # C_T(J) = C_T0 (1 - J/J_0), C_P(J) = C_P0 (1 - k_P (J/J_0)^2), J = V_ax / (n D); the numbers are
    # chosen (not fitted to a measured propeller) and C_P0 follows from momentum theory in hover.
    propulsion:
      ct0: 0.15                 # static C_T = T / (rho n^2 D^4): the 919 N hover share at 36.1 rev/s (2170 rpm)
      j_zero_thrust: 1.1        # zero thrust at J = 1.1 (pitch about D): 370 N per rotor left at 70 m/s = V_max
      figure_of_merit: 0.7      # hover FM (good rotors 0.7-0.8, Leishman; less for a pitch fit for 70 m/s): C_P0 = 0.0662
      cp_drop_at_j0: 0.75       # C_P at zero thrust 25 % of static, zero at 1.15 J_0; peak efficiency 0.83 at J 0.73
      n_max_rev_per_s: 55.0     # 3300 rpm: tip speed 242 m/s (Mach 0.71), helical tip Mach 0.74 at 70 m/s
      shaft_power_max_w: 40000.0  # the 1250 N thrust limit up to 10 m/s axial inflow (32.5 kW of it in hover)
      efficiency_electric: 0.9  # permanent-magnet motor ~0.93 x motor controller ~0.97, constant over the load

    # ---- fuselage, fins, air brake ------------------------------------------------------------
    fuselage:
      cda_m2: 0.5               # drag area of a 1-seat pod with skids (cruise L/D ~ 10 at 50 m/s)
    fin:
      area_m2: 1.2              # two rear-wing tip fins, sized for weathercock stability
      cl_alpha_per_rad: 3.0     # low-aspect-ratio fin
      x_m: -2.1
      z_m: -0.7
    airbrake:
      area_m2: 0.8              # sized so full brake roughly doubles cruise drag at 50 m/s
      cw: 1.2                   # flat plate normal to the flow, pure drag (sec:config equation)
      x_m: 0.0                  # at the CG: no pitching moment
      z_m: 0.0

    # ---- landing gear: two skids, contact points at their ends ----------------------------------
    gear:
      x_m: [1.2, 1.2, -1.2, -1.2]
      y_m: [-0.9, 0.9, -0.9, 0.9]
      z_m: 1.0                  # skids 1 m below the CG
      stiffness_npm: 17500.0    # Raymer ch. 11 (tiltwing_fdm README "Gear"): leaf spring, N_gear 3 at 10 ft/s sink;
                                # static deflection m g / (4 k) = 10.5 cm, heave mode 1.5 Hz
      damping_nspm: 1800.0      # heave damping ratio 0.5, the most that keeps N_gear 3 at 10 ft/s (README "Gear")
      friction_mu: 0.5          # skids on concrete
      friction_v_eps_mps: 0.3   # regularised Coulomb friction; time constant ~0.1 s, stable with RK4 at 100 Hz

    # ---- actuators: position and rate limits, first-order bandwidth ----------------------------
    act:
      thrust_max_n: 1250.0      # total thrust up to 10 kN over 8 propellers
      thrust_rate_nps: 5000.0   # electric motor: 0 to full thrust in 0.25 s
      thrust_tau_s: 0.08        # motor + rotor spin-up time constant
      tilt_min_rad: 0.0         # 0 deg (cruise), sec:config
      tilt_max_rad: 1.5707963   # 90 deg (hover), sec:config
      tilt_rate_radps: 0.523598775598 # 30 deg/s, tab:Vars (to the digit: the envelope check allows 1e-9 relative above it)
      tilt_tau_s: 0.1
      elevon_max_rad: 0.4363323 # +-25 deg
      elevon_rate_radps: 1.0471976 # 60 deg/s, typical electromechanical servo
      elevon_tau_s: 0.05
      airbrake_max_rad: 1.5707963  # 0..90 deg, tab:Vars
      airbrake_rate_radps: 0.5235988 # 30 deg/s, tab:Vars
      airbrake_tau_s: 0.1
