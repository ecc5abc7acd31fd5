"""The study registry: every study ``tsm-analysis sweep NAME`` can run.

:data:`BUILTIN` names each built-in study and the module whose ``STUDY`` it
is; a module is imported when its study is first asked for. Studies of your
own join with :func:`register`.
"""

from __future__ import annotations

import importlib

from tsm_analysis.studies.study import Study

#: Built-in studies: name -> the module that defines it as ``STUDY``.
BUILTIN: dict[str, str] = {
    "convergence": "tsm_analysis.studies.convergence",
    "singularity": "tsm_analysis.studies.singularity",
    "lyapunov": "tsm_analysis.studies.lyapunov",
    "chattering": "tsm_analysis.studies.chattering",
    "robustness": "tsm_analysis.studies.robustness",
    "kf-noise": "tsm_analysis.studies.kalman.noise",
    "kf-feedforward": "tsm_analysis.studies.kalman.feedforward",
    "kf-occlusion": "tsm_analysis.studies.kalman.occlusion",
    "fuzz": "tsm_analysis.studies.fuzz",
    "surfaces": "tsm_analysis.studies.surfaces",
    "disturbance": "tsm_analysis.studies.disturbance",
    "baselines": "tsm_analysis.studies.baselines",
    "paper-sensitivity": "tsm_analysis.paper.search.sensitivity",
    "paper-search": "tsm_analysis.paper.search.run",
}

_REGISTERED: dict[str, Study] = {}


def register(study: Study) -> Study:
    """Add a study of your own to the registry.

    Parameters
    ----------
    study : Study
        The study; its name must be new.

    Returns
    -------
    Study
        The same study.
    """
    if study.name in BUILTIN or (study.name in _REGISTERED and _REGISTERED[study.name] is not study):
        raise ValueError(f"study.name: a study called {study.name!r} is already registered")
    _REGISTERED[study.name] = study
    return study


def study_names() -> list[str]:
    """Names of every study, without importing any.

    Returns
    -------
    list of str
        Sorted names.
    """
    return sorted([*BUILTIN, *_REGISTERED])


def get_study(name: str) -> Study:
    """Look a study up by name.

    Parameters
    ----------
    name : str
        Study name.

    Returns
    -------
    Study
        The study.

    Raises
    ------
    ValueError
        If no study has that name.
    """
    if name in _REGISTERED:
        return _REGISTERED[name]
    if name not in BUILTIN:
        raise ValueError(f"study: unknown study {name!r}; known studies are {study_names()}")
    study = importlib.import_module(BUILTIN[name]).STUDY
    if study.name != name:
        raise ValueError(f"study: {BUILTIN[name]}.STUDY is called {study.name!r}, not {name!r}")
    return study


def studies() -> dict[str, Study]:
    """Every study, importing the built-in study modules.

    Returns
    -------
    dict
        Name -> :class:`~tsm_analysis.studies.study.Study`, sorted by name.
    """
    return {name: get_study(name) for name in study_names()}


__all__ = ["BUILTIN", "get_study", "register", "studies", "study_names"]
