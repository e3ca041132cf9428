"""The flight dynamics of the simulation written once symbolically in CasADi (eq:sys6dof, sec:config).

f(x, u) = dx/dt for x = [r^N (m), (phi, theta, psi) (rad), v^B (m/s), omega^B (rad/s)] (N =
North-East-Down, B = body) and the 15 actual actuators u of the simulation's layout
[T_1..8 (N), delta_w,1..2, delta_e,1..4, delta_ab (rad)]. The algebra is that of
tiltwing_fdm.kernels (stations with slipstream strips, fuselage, fins, air brake, rigid body), line
by line, from the same packed constants (sim.constants, loaded from params/aircraft.yaml).

Two variants, chosen by ``smooth``:

* exact (smooth=False): the simulation's own branches as CasADi fmax / fabs, equal to the
  simulation's derivative to rounding (test/ocp/test_ocp_dynamics.py: 1e-9 relative);
* smooth (smooth=True), the one the collocation uses, with these stand-ins (docs/ocp.md gives the
  largest difference from the exact variant, measured by ``smoothing_report``):
    - the hub's half axial inflow max(h, 0) (descent takes the hover value) becomes
      0.5 (h + sqrt(h^2 + eps_h^2)), eps_h = EPS_INFLOW_MPS; this also keeps the momentum-theory
      root sqrt(h^2 + T/(2 A rho)) away from 0 at T = 0, where its slope is infinite;
    - the fin's |u_f| becomes sqrt(u_f^2 + eps_u^2), eps_u = EPS_FIN_MPS;
    - the airspeed |v^B| of the fuselage and air-brake drag (-rho/2 |v| C_D S v) becomes
      sqrt(|v^B|^2 + eps_v^2), eps_v = EPS_SPEED_MPS: its slope is not defined at v^B = 0,
      the hover of x_0 and x_3;
    - max(T, 0) is T: the problem bounds every thrust to T >= 0, where both agree.

Not modelled here (and why it does not matter in the problem): the landing gear (zero above
its reach, GEAR_REACH below the CG; the problem keeps r_z <= R_Z_MAX_M), the density clamp to
-500..11000 m (the problem flies 0..220 m) and the simulation's zero strip load at a local speed
below 1e-6 m/s (a strip never sees still air in flight with a propeller in front of it).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from . import sim

EPS_INFLOW_MPS = 0.1  # smoothing width of max(h, 0) on the half axial inflow, m/s
EPS_FIN_MPS = 0.5  # smoothing width of |u_f| of the fin's side force, m/s
EPS_SPEED_MPS = 0.1  # smoothing of the airspeed |v^B| in the fuselage and air-brake drag, m/s
STATE_NAMES = [
    "r_n_x_m",
    "r_n_y_m",
    "r_n_z_m",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "v_b_x_mps",
    "v_b_y_mps",
    "v_b_z_mps",
    "omega_b_x_radps",
    "omega_b_y_radps",
    "omega_b_z_radps",
]


class SymbolicModel:
    """eq:sys6dof of one vehicle as CasADi functions f(x, u15) (exact and smooth) and v^C (eq:vc)."""

    def __init__(self, vehicle=None) -> None:
        self.vehicle = sim.load_vehicle() if vehicle is None else vehicle
        c = sim.constants(self.vehicle)
        self.st, self.prm, self.gp, self.rbp = c["st"], c["prm"], c["gp"], c["rbp"]
        self.gear_reach_m = float(self.prm[sim.PRM["GEAR_REACH"]])
        x = ca.SX.sym("x", 12)
        u = ca.SX.sym("u", sim.N_U)
        self.f_exact = ca.Function("f_exact", [x, u], [self.derivative(x, u, smooth=False)])
        self.f = ca.Function("f", [x, u], [self.derivative(x, u, smooth=True)])
        self.v_c = ca.Function("v_c", [x], [v_control_frame(x)])

    # ---- loads (kernels.strip_loads, station_setup, airframe) ---------------------------------
    def _p(self, name: str) -> float:
        return float(self.prm[sim.PRM[name]])

    def density(self, h_m):
        """ISA density, kg/m^3 (kernels.density without its -500..11000 m clamp)."""
        p = self._p
        t = p("ISA_T0") - p("ISA_LAPSE") * h_m
        return p("ISA_RHO0") * (t / p("ISA_T0")) ** (p("ISA_EXP") - 1.0)

    def loads(self, x, u, smooth: bool):
        """Non-gravitational body force (3, N) and moment (3, N m) in B at state x, actuators u."""
        p = self._p
        ub, vb, wb, pr, qr, rr = x[6], x[7], x[8], x[9], x[10], x[11]
        rho = self.density(-x[2])
        k_ss, eta, area, chord = p("K_SS"), p("ETA"), p("S_STRIP"), p("CHORD")
        cla, a0, als, blend, cd0, ki = p("CL_A"), p("ALPHA0"), p("ALPHA_S"), p("BLEND"), p("CD0"), p("K_I")
        cd90, cm0, tau, cme, tau_s = p("CD90"), p("CM0"), p("TAU_E"), p("CM_E"), p("TAU_ES")
        l_hub, disc, k_q = p("L_HUB"), p("DISC"), p("K_Q")
        cos_w = [ca.cos(u[8]), ca.cos(u[9])]
        sin_w = [ca.sin(u[8]), ca.sin(u[9])]
        fx = fz = mx = my = mz = 0.0
        for i in range(self.st.shape[0]):
            xs, ys, zs, spin = (float(v) for v in self.st[i, :4])
            wing, el = int(self.st[i, 4]), int(self.st[i, 5])
            cd, sd, thrust, de = cos_w[wing], sin_w[wing], u[i], u[10 + el]
            # station_setup: thrust line along x_W = (cd, 0, -sd), reaction torque, hub position
            hx, hz = xs + l_hub * cd, zs - l_hub * sd
            tfx, tfz = thrust * cd, -thrust * sd
            tq = -spin * k_q * thrust
            tk = (thrust if smooth else ca.fmax(thrust, 0.0)) / (2.0 * disc)
            fx, fz = fx + tfx, fz + tfz
            mx, my, mz = mx + ys * tfz + tq * cd, my + hz * tfx - hx * tfz, mz - ys * tfx - tq * sd
            # strip_loads
            h = 0.5 * ((ub + qr * hz - rr * ys) * cd - (wb + pr * ys - qr * hx) * sd)
            if smooth:
                h = 0.5 * (h + ca.sqrt(h * h + EPS_INFLOW_MPS**2))
            else:
                h = ca.fmax(h, 0.0)
            u_slip = k_ss * (ca.sqrt(h * h + tk / rho) - h)
            sx, sz = ub + qr * zs - rr * ys, wb + pr * ys - qr * xs
            u_f, w_f = sx * cd - sz * sd, sx * sd + sz * cd
            u_e = u_f + eta * u_slip
            ve2 = u_e * u_e + w_f * w_f
            us = u_f + u_slip
            w2 = w_f * w_f
            qs = 0.5 * rho * area * (eta * (us * us + w2) + (1.0 - eta) * (u_f * u_f + w2))
            alpha = ca.atan2(w_f, u_e)
            xb = (alpha * alpha - als * als) / (2.0 * als * blend)
            s = 0.5 * (1.0 + ca.tanh(xb))  # kernels: 1.0 for xb >= 40, where tanh is 1.0 too
            t = 1.0 - s
            af = alpha + tau_s * de
            sa = ca.sin(af)
            cl_a = cla * (alpha - a0 + tau * de)
            cl = t * cl_a + s * cd90 * sa * ca.cos(af)
            cdr = cd0 + t * ki * cl_a * cl_a + s * cd90 * sa * sa
            cm = cm0 + t * cme * de - s * 0.25 * cd90 * sa
            k = qs / ca.sqrt(ve2)
            X, Z = k * (cl * w_f - cdr * u_e), -k * (cl * u_e + cdr * w_f)
            bx, bz = X * cd + Z * sd, Z * cd - X * sd
            fx, fz = fx + bx, fz + bz
            mx, my, mz = mx + ys * bz, my + zs * bx - xs * bz + qs * chord * cm, mz - ys * bx
        # airframe: fuselage drag, air brake, fin
        dab = u[14]
        vel2 = ub * ub + vb * vb + wb * wb
        vel = ca.sqrt(vel2 + EPS_SPEED_MPS**2) if smooth else ca.sqrt(vel2)
        kf = -0.5 * rho * vel * (p("CDA") + p("AB_SCW") * ca.sin(dab))
        kab = -0.5 * rho * vel * p("AB_SCW") * ca.sin(dab)
        ax, az = p("AB_X"), p("AB_Z")
        sa_f, fxm, fzm = p("FIN_SA"), p("FIN_X"), p("FIN_Z")
        vf, uf = vb + rr * fxm - pr * fzm, ub + qr * fzm
        auf = ca.sqrt(uf * uf + EPS_FIN_MPS**2) if smooth else ca.fabs(uf)
        yf = -0.5 * rho * sa_f * auf * vf
        f = ca.vertcat(fx + kf * ub, kf * vb + yf, fz + kf * wb)
        m = ca.vertcat(mx - az * kab * vb - fzm * yf, my + az * kab * ub - ax * kab * wb, mz + ax * kab * vb + fxm * yf)
        return f, m

    # ---- eq:sys6dof (kernels.rigid_body_derivative) -------------------------------------------
    def derivative(self, x, u, smooth: bool = True):
        """dx/dt (12) of eq:sys6dof; gravity as R_BN g (eq:sys6dof_v)."""
        f, m = self.loads(x, u, smooth)
        phi, th, psi = x[3], x[4], x[5]
        ub, vb, wb, pr, qr, rr = x[6], x[7], x[8], x[9], x[10], x[11]
        R = rotation_nb(phi, th, psi)
        v_b = ca.vertcat(ub, vb, wb)
        cf, sf, ct, tt = ca.cos(phi), ca.sin(phi), ca.cos(th), ca.tan(th)
        g, mass = float(self.rbp[1]), float(self.rbp[0])
        J = self.rbp[2:11].reshape(3, 3)
        Ji = self.rbp[11:20].reshape(3, 3)
        w = ca.vertcat(pr, qr, rr)
        hvec = ca.mtimes(ca.DM(J), w)
        rot = ca.mtimes(ca.DM(Ji), m - ca.cross(w, hvec))
        return ca.vertcat(
            ca.mtimes(R, v_b),
            pr + (qr * sf + rr * cf) * tt,
            qr * cf - rr * sf,
            (qr * sf + rr * cf) / ct,
            ca.vertcat(rr * vb - qr * wb, pr * wb - rr * ub, qr * ub - pr * vb) + g * R[2, :].T + f / mass,
            rot,
        )


def rotation_nb(phi, theta, psi):
    """R_NB (body to N) of the 3-2-1 Euler angles (rigid_body.rotation_nb), CasADi 3 x 3."""
    cf, sf, ct, st, cp, sp = ca.cos(phi), ca.sin(phi), ca.cos(theta), ca.sin(theta), ca.cos(psi), ca.sin(psi)
    return ca.vertcat(
        ca.horzcat(ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp),
        ca.horzcat(ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp),
        ca.horzcat(-st, sf * ct, cf * ct),
    )


def v_control_frame(x):
    """v^C of eq:vc (m/s): v^B rotated by roll and pitch (heading-aligned, z down)."""
    phi, th, u, v, w = x[3], x[4], x[6], x[7], x[8]
    cf, sf, ct, st = ca.cos(phi), ca.sin(phi), ca.cos(th), ca.sin(th)
    return ca.vertcat(ct * u + sf * st * v + cf * st * w, cf * v - sf * w, -st * u + sf * ct * v + cf * ct * w)


def random_flight_points(n: int, seed: int, model: SymbolicModel) -> tuple[np.ndarray, np.ndarray]:
    """n random states and actuator sets over the problem's envelope, above the gear's reach:
    r_z in [-220, -(reach + 1)] m, |phi| <= 60 deg, |theta| <= 30 deg, any psi, v^B_x in [-5, 60],
    |v^B_y| <= 8, |v^B_z| <= 12 m/s, |omega^B| <= 0.6 rad/s; thrust 0..max, tilts, elevons and air
    brake uniform within their limits. Returns (X (n x 12), U (n x 15))."""
    rng = np.random.default_rng(seed)
    lo, hi, _ = sim.actuator_limits(model.vehicle)
    x_lo = np.array([-1e3, -1e3, -220.0, -1.05, -0.52, -np.pi, -5.0, -8.0, -12.0, -0.6, -0.6, -0.6])
    x_hi = np.array([1e3, 1e3, -(model.gear_reach_m + 1.0), 1.05, 0.52, np.pi, 60.0, 8.0, 12.0, 0.6, 0.6, 0.6])
    X = x_lo + (x_hi - x_lo) * rng.random((n, 12))
    U = lo + (hi - lo) * rng.random((n, sim.N_U))
    return X, U


def check_against_simulation(model: SymbolicModel, n: int = 300, seed: int = 1) -> dict:
    """Largest relative difference max_j |f_sym - f_sim| / max(|f_sim|, 1) over n random points
    (random_flight_points), of the exact variant (the check) and of the smooth one (the stand-ins'
    effect), with the state component where the smooth one differs most."""
    X, U = random_flight_points(n, seed, model)
    worst_exact, worst_smooth, where = 0.0, 0.0, ""
    for x, u in zip(X, U):
        ref = sim.sim_derivative(model.vehicle, x, u)
        scale = np.maximum(np.abs(ref), 1.0)
        e = np.abs(np.asarray(model.f_exact(x, u)).ravel() - ref) / scale
        s = np.abs(np.asarray(model.f(x, u)).ravel() - ref) / scale
        worst_exact = max(worst_exact, float(e.max()))
        if s.max() > worst_smooth:
            worst_smooth, where = float(s.max()), STATE_NAMES[int(s.argmax())] + "_dot"
    return {"n": n, "exact_rel": worst_exact, "smooth_rel": worst_smooth, "smooth_worst_component": where}


def difference_along(model: SymbolicModel, X: np.ndarray, U15: np.ndarray) -> dict:
    """Largest relative difference (as check_against_simulation) of the smooth model from the
    simulation's derivative at given states X (n x 12) and actuators U15 (n x 15): the stand-ins'
    effect along an optimum."""
    worst, where = 0.0, ""
    for x, u in zip(X, U15):
        ref = sim.sim_derivative(model.vehicle, x, u)
        s = np.abs(np.asarray(model.f(x, u)).ravel() - ref) / np.maximum(np.abs(ref), 1.0)
        if s.max() > worst:
            worst, where = float(s.max()), STATE_NAMES[int(s.argmax())] + "_dot"
    return {"smooth_rel": worst, "worst_component": where, "n": int(len(X))}
