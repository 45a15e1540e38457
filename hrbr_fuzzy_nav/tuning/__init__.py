"""Tuning and sensitivity of the path-tracking laws (issue 11).

* :mod:`.batch_plant`, :mod:`.batch_laws`, :mod:`.batch`: N closed-loop runs in lock-step;
* :mod:`.vector`: a ``.fis`` ↔ a bounded parameter vector, valid by construction;
* :mod:`.objective`: the robust tuning objective over courses and plant variants;
* :mod:`.cmaes`: the seeded CMA-ES loop (``cma``), locally or on a Dask cluster;
* :mod:`.sensitivity`: SALib Sobol indices over membership-function and plant parameters.
"""

from __future__ import annotations

__all__: list[str] = []
