"""Fitting the vehicle models to a plant or to real runs (issue 3 §1, issue 10).

* :mod:`~sim_jackal.calibration.protocol`: the step-command protocol, and the fit of the
  kinematic model to the dynamic model or to a bag (``hrbr-nav sim calibrate [--from-bag]``);
* :mod:`~sim_jackal.calibration.runs`: the runs manifest, and a bag → the arrays a closed-loop
  comparison needs (timed or pose-only);
* :mod:`~sim_jackal.calibration.fit`: the closed-loop fit to real runs with scipy.optimize, with
  uncertainties (``hrbr-nav sim calibrate --from-runs``);
* :mod:`~sim_jackal.calibration.validate`: predicted vs real, in space (``hrbr-nav sim validate``);
* :mod:`~sim_jackal.calibration.presets`: the preset files a fit writes.

Submodules are imported on use (Pinocchio and the bag reader are heavy).
"""

from __future__ import annotations

__all__: list[str] = []
