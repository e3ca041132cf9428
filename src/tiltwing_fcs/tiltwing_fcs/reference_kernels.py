"""Compiled (numba) step of the limited second-order reference models of reference_model.py.

One step of LimitedSecondOrder (eq:pt2_filter with value, rate and acceleration bounds, the hedge
and the braking rate towards the value bounds; reference_model's module docstring) for every
channel, on the state and parameters held as arrays. Per step and channel these are some forty
scalar operations, which the interpreter spends most of its time dispatching.

inner_step is one step of reference_model.InnerReference (both models, the heading unwrapped onto
the running reference, the coordinated roll bound and the turn coordination), on the same arrays.

The kernels are defined in controller_kernels.py, beside the controller's step that calls them
(numba's cache keys a compiled function on its own file only: a caller in another file would keep
the old code of a changed callee), and re-exported here. NUMBA_DISABLE_JIT=1 runs them as plain
Python; ``pt2_step.py_func`` is the interpreted reference the tests compare against.
"""

from __future__ import annotations

from .controller_kernels import (  # noqa: F401  (the reference models' kernels and their layout)
    ACC_HI,
    ACC_LO,
    C_G,
    C_PHI_HI,
    C_PHI_LO,
    C_VFULL,
    C_VMIN,
    HI,
    K_ACC,
    K_RATE,
    LO,
    RATE_HI,
    RATE_LO,
    inner_step,
    pt2_step,
)
from .controller_kernels import warm_up_reference as warm_up  # noqa: F401
