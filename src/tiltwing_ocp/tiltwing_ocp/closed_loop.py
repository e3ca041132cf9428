"""Case 1 of sec:res:ocp: the closed-loop aircraft with the input straight into the reference model.

The simulation's inner loop (tiltwing_fcs.controller) is: reference models (sec:refmodel,
eq:pt2_filter) -> hybrid NDI (ndi.py) -> tilt law and OSQP allocation. Written here for the
collocation, as a continuous-time closed loop with these stand-ins (docs/ocp.md "Case 1"):

* Reference models: one second-order model per channel c in (v^C_x, v^C_z, phi, theta, psi),
      sigma_ddot = omega_0^2 (sigma_d - sigma) - 2 zeta omega_0 sigma_dot      (eq:pt2_filter),
  omega_0, zeta from params/controller.yaml. The simulation's limited form (fig:referencemodel)
  clips sigma_d, sigma_dot and sigma_ddot; here the same limits are bounds of the problem on
  sigma, sigma_dot and d sigma_dot/dt (the tighter of tab:Vars' reference-model rows and the
  controller's parameters). Within the limits the two are the same model; where the simulation
  saturates, the problem instead picks a sigma_d that rides the bound, so both reach the same set
  of reference trajectories. The inputs sigma_d (the OCP's controls of the loop) are bounded like
  sigma. Turn coordination is not modelled: psi_d is an input of its own here, so the heading
  reference is any that its bounds allow, coordinated or not; v^C_y,d is 0 (tab:Vars bounds it by
  1/M) and v^C_y is left to the aircraft within its v^B_y bounds.
* NDI: exact tracking. The hybrid NDI inverts the velocity and attitude dynamics onto the
  pseudo-controls; in continuous time with perfect inversion the aircraft follows its reference,
  so the problem requires v^C_x = sigma_vx, v^C_z = sigma_vz, phi, theta, psi = their references
  at every node (the simulation's gains K_v, K_p, K_d then see no error, and its hedging is idle).
* Allocation: the QP is replaced by feasibility. The aircraft's actuators stay variables of the
  problem within their position and rate limits and must produce, through the full flight
  dynamics, the motion the reference demands. The simulation's QP picks the least-effort
  actuators for the demanded pseudo-controls; this choice is not imposed (the KKT or
  weighted-least-squares forms suggested for it are not built), so case 1 here is a lower bound
  of the closed loop with its allocation: any allocation the QP could pick is allowed, and some
  it would not pick are too.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from . import sim
from .bounds import Bound, ProblemSpec, case0_spec

D = math.radians
CHANNELS = ("vx", "vz", "phi", "theta", "psi")
UNITS = {"vx": "m/s", "vz": "m/s", "phi": "rad", "theta": "rad", "psi": "rad"}


def reference_limits(params: dict) -> dict:
    """Per channel (lo, hi, rate_lo, rate_hi, acc_lo, acc_hi, omega_0, zeta): the tighter of
    tab:Vars' reference-model rows and the controller's parameters, SI."""
    p = params
    vlo, vhi = p["ref.vel.lo_mps"], p["ref.vel.hi_mps"]
    vrlo, vrhi, vacc = p["ref.vel.rate_lo_mps2"], p["ref.vel.rate_hi_mps2"], p["ref.vel.acc_max_mps3"]
    amax, arate, aacc = p["ref.att.max_rad"], p["ref.att.rate_max_radps"], p["ref.att.acc_max_radps2"]
    vw, vz_ = p["ref.vel.omega_radps"], p["ref.vel.zeta"]
    aw, az = p["ref.att.omega_radps"], p["ref.att.zeta"]
    big = 1e4
    return {
        "vx": (
            max(vlo[0], -5.0),
            min(vhi[0], 55.0),
            max(vrlo[0], -2.5),
            min(vrhi[0], 5.0),
            -min(vacc[0], 5.0),
            min(vacc[0], 5.0),
            vw[0],
            vz_[0],
        ),
        "vz": (
            max(vlo[2], -5.0),
            min(vhi[2], 5.0),
            max(vrlo[2], -5.0),
            min(vrhi[2], 5.0),
            -min(vacc[2], 5.0),
            min(vacc[2], 5.0),
            vw[2],
            vz_[2],
        ),
        "phi": (
            -min(amax[0], D(45)),
            min(amax[0], D(45)),
            -min(arate[0], D(30)),
            min(arate[0], D(30)),
            -min(aacc[0], D(10)),
            min(aacc[0], D(10)),
            aw[0],
            az[0],
        ),
        "theta": (
            -min(amax[1], D(15)),
            min(amax[1], D(15)),
            -min(arate[1], D(5)),
            min(arate[1], D(5)),
            -min(aacc[1], D(10)),
            min(aacc[1], D(10)),
            aw[1],
            az[1],
        ),
        "psi": (
            -big,
            big,
            -min(arate[2], D(15)),
            min(arate[2], D(15)),
            -min(aacc[2], D(10)),
            min(aacc[2], D(10)),
            aw[2],
            az[2],
        ),
    }


class ClosedLoop:
    """Case-1 extension of the collocation (collocation.Transcription ext): reference-model
    states [sigma_c, sigma_dot_c] per channel after the aircraft's 12 states, inputs sigma_d,c
    after the 11 actuator controls, exact-tracking path constraints, reference at rest at x_0."""

    def __init__(self, params: dict | None = None) -> None:
        self.lim = reference_limits(sim.controller_params() if params is None else params)

    def states(self) -> list[Bound]:
        out = []
        for c in CHANNELS:
            lo, hi, rlo, rhi, alo, ahi, _, _ = self.lim[c]
            out.append(Bound(f"ref_{c}", UNITS[c], lo, hi, rlo, rhi))
            out.append(Bound(f"ref_{c}_dot", UNITS[c] + "/s", rlo, rhi, alo, ahi))
        return out

    def controls(self) -> list[Bound]:
        return [Bound(f"{c}_d", UNITS[c], self.lim[c][0], self.lim[c][1]) for c in CHANNELS]

    def spec(self, vehicle) -> ProblemSpec:
        s = case0_spec(vehicle)
        s.states = s.states + self.states()
        s.controls = s.controls + self.controls()
        return s

    # ---- the parts the collocation calls -------------------------------------------------------
    def f(self, x, u, f_aircraft):
        """d/dt of the reference states: eq:pt2_filter per channel."""
        out = []
        for k, c in enumerate(CHANNELS):
            s, sd, sdes = x[12 + 2 * k], x[13 + 2 * k], u[11 + k]
            w0, z = self.lim[c][6], self.lim[c][7]
            out += [sd, w0 * w0 * (sdes - s) - 2.0 * z * w0 * sd]
        return ca.vertcat(*out)

    @staticmethod
    def tracked(x):
        """The aircraft's tracked outputs (v^C_x, v^C_z, phi, theta, psi) of the 12 states."""
        phi, th, ub, vb, wb = x[3], x[4], x[6], x[7], x[8]
        cf, sf, ct, st = ca.cos(phi), ca.sin(phi), ca.cos(th), ca.sin(th)
        vcx = ct * ub + sf * st * vb + cf * st * wb
        vcz = -st * ub + sf * ct * vb + cf * ct * wb
        return ca.vertcat(vcx, vcz, phi, th, x[5])

    def path(self, x, u, f):
        """Exact tracking (module docstring): tracked outputs minus references, scaled to order one."""
        ref = ca.vertcat(*[x[12 + 2 * k] for k in range(len(CHANNELS))])
        scale = ca.DM([10.0, 5.0, 0.3, 0.2, 0.5])
        return [("tracking", (self.tracked(x) - ref) / scale, 0.0, 0.0)]

    def initial(self, x0, u0):
        """The reference starts at rest (Controller.reset): sigma_dot = 0 in every channel."""
        return [("reference at rest x_0", ca.vertcat(*[x0[13 + 2 * k] for k in range(len(CHANNELS))]))]

    def guess(self, X, U) -> None:
        """Reference states and inputs of the initial guess from its aircraft states (in place):
        sigma = the tracked output, sigma_dot = its slope over the node index (times the node
        spacing of the guess is unknown here, so 0), sigma_d = sigma."""
        for p in range(X.shape[0]):
            x = X[p]
            phi, th, ub, vb, wb = x[3], x[4], x[6], x[7], x[8]
            vcx = np.cos(th) * ub + np.sin(phi) * np.sin(th) * vb + np.cos(phi) * np.sin(th) * wb
            vcz = -np.sin(th) * ub + np.sin(phi) * np.cos(th) * vb + np.cos(phi) * np.cos(th) * wb
            for k, val in enumerate((vcx, vcz, phi, th, x[5])):
                X[p, 12 + 2 * k] = val
                X[p, 13 + 2 * k] = 0.0
                U[p, 11 + k] = val
