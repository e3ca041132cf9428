"""Altitude command filter (sec:pilotcontrol, Altitude Command Filter).

    hdot_com = delta_h hdot_max                                                  delta_h >= 0
             = delta_h max(|hdot_min| eta(h_HAT) eta(vdot^C_x,d - vdot^C_x,min), v_td)  delta_h < 0
    d h_com/dt = hdot_com
    v^C_z,d    = -K_h (h_com - h)
    vdot^C_z,d = -K_hdot (hdot_com + v^C_z)

h is the altitude (m, up), v^C_z the measured vertical speed in C (m/s, down). The second funnel
eta(vdot_x,d - vdot_x,min) uses the normaliser decel_funnel (m/s^2) in place of h_f: the sink rate
shrinks while decelerating (energy, after May2025jgcd). With decel_funnel = |vdot_x,min| it is
(1 + vdot_x,d / |vdot_x,min|)^2 while the forward channel commands an acceleration: 0 at full aft
stick (vdot_x,d = vdot_x,min), so a full-stick deceleration holds the altitude (but for v_td),
and deceleration with descent (sec:res:sim) is flown with part of the aft stick (half stick:
vdot_x,d = -1.1 m/s^2, eta 0.31, 1.2 m/s sink at full down heave). v_td (sink_touchdown) is a
floor of this implementation so that the quadratic HAT funnel still lets the aircraft touch down.
Envelope: |v^C_z,d| <= v_z_max, |vdot^C_z,d| <= vdot_z_max, h_com within h +- h_err_max, at most
ground_margin below the terrain (h - h_HAT) and at most h_max.
"""

from __future__ import annotations

from .funnel import funnel_eta


def climb_rate_command(
    dh: float, eta_hat: float, eta_dec: float, hdot_max: float, hdot_min: float, sink_touchdown: float
) -> float:
    """hdot_com (m/s, + up) for the conditioned heave input dh in [-1, 1]."""
    if dh >= 0.0:
        return dh * hdot_max
    return dh * max(-hdot_min * eta_hat * eta_dec, sink_touchdown)


class AltitudeFilter:
    """h_com, v^C_z,d and vdot^C_z,d from the heave input."""

    def __init__(self, p: dict):
        self.hdot_max, self.hdot_min = p["altitude.hdot_max_mps"], p["altitude.hdot_min_mps"]
        self.k_h, self.k_hdot = p["altitude.k_h"], p["altitude.k_hdot"]
        self.decel_funnel = p["altitude.decel_funnel_mps2"]
        self.sink_td = p["altitude.sink_touchdown_mps"]
        self.margin, self.h_err = p["altitude.ground_margin_m"], p["altitude.h_err_max_m"]
        self.h_max = p["altitude.h_max_m"]
        self.v_z_max, self.vdot_z_max = p["altitude.v_z_max_mps"], p["altitude.vdot_z_max_mps2"]
        self.vdot_x_min = p["forward.vdot_min_mps2"]
        self.h_com = 0.0
        self.hdot_com = 0.0

    def reset(self, h_m: float) -> None:
        """Initialise h_com with the current altitude (m)."""
        self.h_com = float(h_m)
        self.hdot_com = 0.0

    def step(
        self, dh: float, eta_hat: float, vdot_x_d: float, h_m: float, h_hat_m: float, v_c_z_mps: float, dt_s: float
    ) -> tuple[float, float]:
        """Advance by dt_s; returns (v^C_z,d in m/s, vdot^C_z,d in m/s^2); h_com, hdot_com kept."""
        eta_dec = funnel_eta(vdot_x_d - self.vdot_x_min, self.decel_funnel)
        self.hdot_com = climb_rate_command(dh, eta_hat, eta_dec, self.hdot_max, self.hdot_min, self.sink_td)
        upper = min(h_m + self.h_err, self.h_max)
        lower = min(max(h_m - self.h_err, h_m - h_hat_m - self.margin), upper)
        self.h_com = min(max(self.h_com + self.hdot_com * dt_s, lower), upper)
        v_z_d = -self.k_h * (self.h_com - h_m)
        vdot_z_d = -self.k_hdot * (self.hdot_com + v_c_z_mps)
        return (min(max(v_z_d, -self.v_z_max), self.v_z_max), min(max(vdot_z_d, -self.vdot_z_max), self.vdot_z_max))
