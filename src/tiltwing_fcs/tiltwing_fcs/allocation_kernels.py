"""Compiled (numba) data preparation and read-out of the allocation QP of allocation.py.

Per step the allocation writes the QP data OSQP holds (the M block of A, c in l/u, q, the box in
l/u) from B, dnu and the actuator state, and after the solve turns the scaled solution back into
actuator commands with their achieved pseudo-controls, residual and limit flags. On 13 variables
and 5 rows those are some 30 small numpy calls; here they are two compiled loops.
The algebra is the one of allocation.py's module docstring, term by term:

    M  = B diag(range) / nu_scale          (written transposed into the CSC data of A)
    c  = (dnu - B (lo - u_lin)) / nu_scale  (rows of the equality M s - r = c)
    q  = -W_p^2 s_pref,   s_pref = (u_pref - lo) / range
    box: max(lo, u_prev - rate dt) .. min(hi, u_prev + rate dt), scaled to [0, 1]

The kernels are defined in controller_kernels.py, beside the controller's step that calls them
(numba's cache keys a compiled function on its own file only: a caller in another file would keep
the old code of a changed callee), and re-exported here. NUMBA_DISABLE_JIT=1 runs them as plain
Python; ``prepare.py_func`` / ``finish.py_func`` are the interpreted reference the tests compare
against.
"""

from __future__ import annotations

from .controller_kernels import finish, finish_into, prepare  # noqa: F401
from .controller_kernels import warm_up_allocation as warm_up  # noqa: F401
