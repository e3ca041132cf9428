"""Parameters of the pilot command filter (sec:pilotcontrol), node 'command_filter'.

Every gain and limit the command filters use, with unit, allowed range and meaning. Angles in
radians, speeds in m/s, accelerations in m/s^2 (SI inside; degrees only in the docs).
Signed limits: *_min values are negative (deceleration, sink), *_max values positive.
"""

from __future__ import annotations

import math

from tiltwing_common.params import Param, Schema

D2R = math.pi / 180.0

COMMAND_FILTER_SCHEMA = Schema(
    "command_filter",
    [
        # stick conditioning on entry (sec:pilotcontrol, Pilot Control Interface)
        Param("stick.dead_zone", 0.1, 0.0, 0.5, "1", "dead zone half width; the rest is rescaled by 1/(1 - dead_zone)"),
        Param(
            "stick.tau_s", 0.1, 0.0, 2.0, "s", "time constant of the first-order stick low-pass 1/(tau s + 1); 0 = none"
        ),
        Param("stick.timeout_s", 0.5, 0.01, 10.0, "s", "an inceptor sample older than this counts as released"),
        # flight phases (sec:config); reported only, never used to switch command semantics
        Param("phase.v_min_mps", -5.0, -20.0, 0.0, "m/s", "V_min: slowest (backward) commanded v^C_x"),
        Param(
            "phase.v_ht_mps",
            10.0,
            1.0,
            30.0,
            "m/s",
            "V_h/t: hover/transition boundary; hover-damping threshold r_th of v^C_x",
        ),
        Param("phase.v_tc_mps", 37.0, 5.0, 80.0, "m/s", "V_t/c: transition/cruise boundary"),
        Param("phase.v_max_mps", 70.0, 10.0, 120.0, "m/s", "V_max: fastest commanded v^C_x"),
        Param(
            "phase.tilt_cruise_max_rad",
            12.0 * D2R,
            0.0,
            math.pi / 2,
            "rad",
            "largest wing tilt counted as cruise (12 deg)",
        ),
        # HAT funnel
        Param("funnel.h_f_m", 30.0, 0.1, 1000.0, "m", "funnel height h_f: eta(h_HAT) = ([h_HAT/h_f]_0^1)^2"),
        # forward velocity command filter
        Param(
            "forward.vdot_max_mps2", 5.0, 0.1, 20.0, "m/s^2", "vdot^C_x,max: forward acceleration at full forward stick"
        ),
        Param(
            "forward.vdot_min_mps2",
            -2.5,
            -20.0,
            -0.1,
            "m/s^2",
            "vdot^C_x,min (negative): deceleration at full aft stick",
        ),
        Param(
            "forward.delta_th",
            0.7,
            0.05,
            1.0,
            "1",
            "delta_th: stick deflection whose hover-damping equilibrium is V_h/t; "
            "K_zeta,vx = vdot_max delta_th / V_h/t",
        ),
        Param("forward.k_omega", 3.0, 0.01, 50.0, "1/s", "K_omega,vx: hover-damping rate gain"),
        Param(
            "forward.k_envelope",
            1.0,
            0.01,
            50.0,
            "1/s",
            "speed limits eta V_min, eta V_max approached with "
            "d v_x,d/dt bounded by k_envelope times the distance to the limit (no jump of the acceleration)",
        ),
        # lateral velocity command filter (sideward acceleration / coordinated turn)
        Param(
            "lateral.a_y_hover_max_mps2",
            2.5,
            0.1,
            10.0,
            "m/s^2",
            "sideward acceleration command at full lateral stick in hover",
        ),
        Param(
            "lateral.phi_turn_max_rad",
            30.0 * D2R,
            1.0 * D2R,
            60.0 * D2R,
            "rad",
            "bank angle of a coordinated turn at full lateral stick in cruise: n^C_y,c g = g tan(phi_turn_max)",
        ),
        Param(
            "lateral.v_y_max_mps",
            5.0,
            0.1,
            20.0,
            "m/s",
            "hover-damping equilibrium sideward speed at full stick (K_zeta,vy = a_y_hover_max / v_y_max)",
        ),
        Param("lateral.k_omega", 3.0, 0.01, 50.0, "1/s", "K_omega,vy: lateral hover-damping rate gain"),
        Param("lateral.trc_k_p", 0.3, 0.0, 20.0, "1/s", "K_P of the TRC PI controller (eq:trc_filter)"),
        Param("lateral.trc_k_i", 0.02, 0.0, 20.0, "1/s^2", "K_I of the TRC PI controller (eq:trc_filter)"),
        Param("lateral.trc_k_ff", 1.0, 0.0, 5.0, "1", "K_FF of the TRC feed-forward path (eq:trc_filter)"),
        Param("lateral.trc_tau_s", 0.5, 0.01, 10.0, "s", "K_TRC: time constant of the TRC first-order reference model"),
        Param(
            "lateral.vdot_y_max_mps2",
            5.0,
            0.1,
            20.0,
            "m/s^2",
            "envelope of the sideward acceleration command vdot^C_y,c",
        ),
        # altitude command filter
        Param("altitude.hdot_max_mps", 3.0, 0.1, 10.0, "m/s", "hdot_max: climb rate at full up heave input"),
        Param(
            "altitude.hdot_min_mps",
            -4.0,
            -10.0,
            -0.1,
            "m/s",
            "hdot_min (negative): sink rate at full down heave input, before the funnels",
        ),
        Param("altitude.k_h", 0.5, 0.01, 10.0, "1/s", "K_h: altitude feedback v^C_z,d = -K_h (h_com - h)"),
        Param("altitude.k_hdot", 0.2, 0.0, 10.0, "1/s", "K_hdot: vdot^C_z,d = -K_hdot (hdot_com + v^C_z)"),
        Param(
            "altitude.decel_funnel_mps2",
            2.5,
            0.1,
            20.0,
            "m/s^2",
            "normaliser of the deceleration funnel eta(vdot^C_x,d - vdot^C_x,min): full sink rate once vdot_x,d - vdot_x,min >= this",
        ),
        Param(
            "altitude.sink_touchdown_mps",
            0.3,
            0.0,
            3.0,
            "m/s",
            "sink rate at full down input that the funnels never reduce below (touchdown)",
        ),
        Param(
            "altitude.ground_margin_m",
            0.5,
            0.0,
            5.0,
            "m",
            "h_com may lie this far below the terrain (firm touchdown, no wind-up)",
        ),
        Param("altitude.h_err_max_m", 10.0, 0.5, 100.0, "m", "h_com stays within h +- this (anti-wind-up)"),
        Param("altitude.h_max_m", 3000.0, 10.0, 10000.0, "m", "highest commanded altitude"),
        Param("altitude.v_z_max_mps", 5.0, 0.1, 20.0, "m/s", "envelope |v^C_z,d| (tab:Vars)"),
        Param("altitude.vdot_z_max_mps2", 5.0, 0.1, 20.0, "m/s^2", "envelope |vdot^C_z,d| (tab:Vars)"),
        # yaw/course command filter
        Param(
            "yaw.psi_dot_max_radps",
            15.0 * D2R,
            0.1 * D2R,
            90.0 * D2R,
            "rad/s",
            "psi_dot_max: heading rate at full yaw stick in stationary hover; envelope of every commanded heading rate",
        ),
        Param(
            "yaw.integrate_turn_rate",
            False,
            unit="",
            doc="add the turn rate psi_dot_c (eq:phi_dot_turn) to psi_d; false: the "
            "controller's reference model adds psi_coord (sec:refmodel)",
        ),
        # attitude envelope (tab:Vars)
        Param("limits.phi_max_rad", 45.0 * D2R, 1.0 * D2R, 80.0 * D2R, "rad", "envelope |phi_d|"),
        Param("limits.theta_max_rad", 15.0 * D2R, 0.0, 45.0 * D2R, "rad", "envelope |theta_d|"),
        Param("limits.phi_dot_max_radps", 30.0 * D2R, 1.0 * D2R, 180.0 * D2R, "rad/s", "envelope |phi_dot_d|"),
        Param(
            "limits.phi_dot_tau_s",
            0.1,
            0.0,
            1.0,
            "s",
            "time constant of the derivative filter s / (tau s + 1) that gives phi_dot_d from phi_d; "
            "0: the plain difference quotient, which passes the noise of the measured v^C_y in the "
            "TRC (eq:trc_filter) as noise / dt",
        ),
        Param("limits.theta_dot_max_radps", 5.0 * D2R, 0.1 * D2R, 90.0 * D2R, "rad/s", "envelope |theta_dot_d|"),
        # optional outer position hold in hover (off by default)
        Param(
            "position_hold.enabled",
            False,
            unit="",
            doc="outer proportional position loop in hover while the stick is centred",
        ),
        Param(
            "position_hold.k_p",
            0.3,
            0.0,
            5.0,
            "1/s",
            "position-hold gain: velocity correction per metre of position error",
        ),
        Param("position_hold.v_max_mps", 1.5, 0.0, 10.0, "m/s", "largest velocity correction of the position hold"),
        Param(
            "position_hold.capture_speed_mps",
            0.5,
            0.0,
            5.0,
            "m/s",
            "position is captured once |v^C_xy| falls below this",
        ),
        # node
        Param("dt_s", 0.01, 1e-4, 0.1, "s", "nominal step when consecutive states carry no usable time difference"),
    ],
)
