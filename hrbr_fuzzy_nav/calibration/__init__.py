"""Fitting the vehicle models to a plant or to real runs (issue 3 §1, issue 10).

The calibration sits above both packages (issue 17 §3): fitting the plant (:mod:`sim_jackal`) to
real runs drives the laws on courses (:mod:`hrbr_fuzzy_nav.runner`), so it may import either,
and only the commands (``hrbr-nav sim ...``) and the report tables import it
(``test/unit/test_layers.py``).

* :mod:`~hrbr_fuzzy_nav.calibration.protocol`: the step-command protocol, and the fit of the
  kinematic model to the dynamic model or to a bag (``hrbr-nav sim calibrate [--from-bag]``);
* :mod:`~hrbr_fuzzy_nav.calibration.runs`: the runs manifest, and a bag → the arrays a closed-loop
  comparison needs (timed or pose-only);
* :mod:`~hrbr_fuzzy_nav.calibration.fit`: the closed-loop fit to real runs with scipy.optimize,
  with uncertainties (``hrbr-nav sim calibrate --from-runs``);
* :mod:`~hrbr_fuzzy_nav.calibration.validate`: predicted vs real, in space
  (``hrbr-nav sim validate``);
* :mod:`~hrbr_fuzzy_nav.calibration.presets`: the preset files a fit writes.

Submodules are imported on use (Pinocchio and the bag reader are heavy).
"""

from __future__ import annotations

__all__: list[str] = []
