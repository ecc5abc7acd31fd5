"""The reproduction of the paper's section 7: its claims, its three examples, the runs and the report.

* :mod:`~tsm_analysis.paper.claims` (each sentence of section 7 measured on a
  run as a signed margin), :mod:`~tsm_analysis.paper.examples` (the scenes of
  examples 7.1 to 7.3, quick and full, the gain and flaw runs),
  :mod:`~tsm_analysis.paper.reproduce` (``tsm-analysis reproduce``: the runs,
  figures, claims table and run record) and :mod:`~tsm_analysis.paper.report`
  (the rendered blocks of ``paper/README.md``);
* :mod:`~tsm_analysis.paper.search`, the search of the values the paper leaves
  open (the plausible space, the joint search, the sensitivity study and the
  committed tables they produced).

The theorem checks of ``tsm-analysis verify`` do not depend on the
reproduction and live in :mod:`tsm_analysis.verification`.
"""
