"""Theory against simulation: the theorem checks behind ``tsm-analysis verify``.

* :mod:`~tsm_analysis.verification.checks` (one check: a closed form, a
  measurement and the rule that compares them, with their tolerances);
* :mod:`~tsm_analysis.verification.theorems` (the checks of the reaching and
  sliding times, the convergence order, the singularity and the Lyapunov
  function, and :func:`~tsm_analysis.verification.theorems.run_checks`);
* :mod:`~tsm_analysis.verification.surface_checks` (the same checks for each
  sliding surface of :data:`tsm_analysis.theory.family.SURFACES`).

The checks use the engines, the closed forms of :mod:`tsm_analysis.theory`
and the theory studies of :mod:`tsm_analysis.studies`; nothing here depends on
the reproduction of section 7 (:mod:`tsm_analysis.paper`).
"""
