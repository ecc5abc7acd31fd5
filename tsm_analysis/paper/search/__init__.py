"""The search of the values the paper leaves open, and what it found.

* :mod:`~tsm_analysis.paper.search.space` (the plausible space, declared in
  ``space.toml`` beside this package's modules: every value stated, implied or
  free, with its range);
* :mod:`~tsm_analysis.paper.search.scoring` (what "holds" means for a claim and
  the objectives the search optimises);
* :mod:`~tsm_analysis.paper.search.cases` (one search case: an example, a
  potential, a configuration, and its evaluation),
  :mod:`~tsm_analysis.paper.search.optimise` (the per-claim optimisations) and
  :mod:`~tsm_analysis.paper.search.run` (the ``paper-search`` study: the
  design, the optimisations, setting B and the alternatives);
* :mod:`~tsm_analysis.paper.search.analysis` (the tables read off a search:
  shares, Sobol' indices, claims, conflicts) and
  :mod:`~tsm_analysis.paper.search.report` (their Markdown and the scene files
  of the best settings);
* :mod:`~tsm_analysis.paper.search.sensitivity` (the ``paper-sensitivity``
  study: each example's claims against one value at a time).

The search's committed tables and scene files are package data in
``searched/``; :mod:`tsm_analysis.paper.reproduce` runs setting B from them.
"""
