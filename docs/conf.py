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
exclude_patterns = ["_build", "_templates", "jupyter_execute"]
# The notebooks' pages render the executed copies under docs/notebooks (docs/execute_notebooks.py
# writes them), so a build needs no kernel and takes seconds.
nb_execution_mode = "off"
nb_execution_raise_on_error = True
html_theme = "pydata_sphinx_theme"
html_title = "tsm-analysis"
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
autosummary_generate = True
templates_path = ["_templates"]


def _module_all() -> dict[str, list[str]]:
    # Each module's ``__all__``: autodoc documents only those names of a module that has one, so
    # the module template (docs/_templates/autosummary/module.rst) lists only those in its tables.
    import importlib
    import pkgutil

    import tsm_analysis

    out = {}
    for info in pkgutil.walk_packages(tsm_analysis.__path__, "tsm_analysis."):
        if info.name.endswith("__main__"):
            continue
        try:
            module = importlib.import_module(info.name)
        except ImportError:  # a module of an optional extra that is not installed
            continue
        if hasattr(module, "__all__"):
            out[info.name] = list(module.__all__)
    return out


autosummary_context = {"module_all": _module_all()}
autodoc_default_options = {"members": True, "undoc-members": False}
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()
nitpicky = True
# The build is offline, so no intersphinx inventory can be fetched: a reference into another package
# cannot resolve. These patterns match other packages' names only, never tsm_analysis's.
nitpick_ignore_regex = [
    # numpy, and the aliases of numpy.typing that type hints print bare (NDArray, ArrayLike).
    (r"py:.*", r"(numpy|np)\..*"),
    (r"py:.*", r"NDArray|ArrayLike"),
    # pandas.
    (r"py:.*", r"(pandas|pd)\..*"),
    # python-control (the interconnected systems the blocks build).
    (r"py:.*", r"control\..*"),
    # matplotlib (figures and axes the plots return); a bare Figure is matplotlib.figure.Figure
    # imported for type checking only, so a signature names it unqualified.
    (r"py:.*", r"matplotlib\..*|Figure"),
    # scipy.
    (r"py:.*", r"scipy\..*"),
    # SALib (the Sobol analysis of the sensitivity study).
    (r"py:.*", r"SALib\..*"),
    # Python's standard library.
    (r"py:.*", r"(collections|concurrent|dataclasses|os|pathlib|warnings|typing)(\..*)?"),
]


def _factory_defaults(app, what, name, obj, options, signature, return_annotation):
    # A dataclass field with a default_factory shows as ``= <factory>``, which is not Python: Sphinx
    # then cannot parse the signature, splits it at every comma (``dict[str, float]`` into a
    # reference to ``dict[str``) and prints the annotations raw. ``...`` parses.
    if signature and "<factory>" in signature:
        signature = signature.replace("<factory>", "...")
    return signature, return_annotation


def setup(app):
    """Hook the signature fix into autodoc."""
    app.connect("autodoc-process-signature", _factory_defaults)


suppress_warnings = ["myst.header", "myst.xref_missing", "ref.python", "autosummary.import_cycle"]
