"""Sphinx configuration of the documentation: ``pip install '.[docs]'``, then ``sphinx-build -W docs docs/_build``."""

project = "tsm-analysis"
author = "the tsm-analysis developers"
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "jupyter_execute"]
# The notebooks' pages render the executed copies under docs/notebooks (docs/execute_notebooks.py
# writes them), so a build needs no kernel and takes seconds.
nb_execution_mode = "off"
nb_execution_raise_on_error = True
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
