"""Actuator: one DEHB corner (DC motor, gearbox, ball screw, master cylinder,
pipe, caliper).

- :mod:`actuator.params`  parameter file and designs (Table 2a, Solution A)
- :mod:`actuator.sizing`  the analytic sizing framework, eq. (1)-(10)

The commands' functions (README, "Python API"): ``dehb size``
:func:`actuator.sizing_report.sizing_report`; ``dehb sensitivity``
:func:`actuator.sensitivity.write_sensitivity`; ``dehb optimise``
:func:`actuator.optimise.run_ga`, :func:`actuator.optimise.run_de`,
:func:`actuator.pareto.run_nsga2`; ``dehb crosscheck``
:func:`actuator.crosscheck.crosscheck_report`.
"""

import dehb_io.numba_cache  # noqa: F401  (first: numba's cache folder, before any kernel)
