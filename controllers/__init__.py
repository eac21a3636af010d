"""Controllers: the corner's cascaded position/pressure PIDs and the ABS ECU.

Both are discrete, run at a fixed cycle, and see only what a real ECU sees
(wheel speeds, the corner's own position, pressure and current sensors).

The commands' functions (README, "Python API"): ``dehb tune``
:func:`controllers.tuning.tune_report`; ``dehb steps``
:func:`controllers.steps.pressure_steps`.
"""

import dehb_io.numba_cache  # noqa: F401  (first: numba's cache folder, before any kernel)
