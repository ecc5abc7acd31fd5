"""Sphinx configuration of the documentation: ``pip install '.[docs]'``, then ``sphinx-build -W docs docs/_build``."""

project = "tsm-analysis"
author = "the tsm-analysis developers"
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "mutation.md"]
html_theme = "pydata_sphinx_theme"
html_title = "tsm-analysis"
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
autosummary_generate = True
autodoc_default_options = {"members": True, "undoc-members": False}
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()
nitpicky = False
suppress_warnings = ["myst.header", "myst.xref_missing", "ref.python", "autosummary.import_cycle"]
