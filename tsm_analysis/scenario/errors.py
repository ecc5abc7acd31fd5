"""The errors of what a user gave, apart from the errors of the code.

A :class:`UserError` is a mistake in the input: a scene file, a scene built
in Python, a command-line argument. The command line shows it as one line
(``error: controller.K: expected a number, got '1.5' (str)``) and exits 2;
any other exception is a bug and keeps its traceback. Both are
:class:`ValueError` subclasses, so code that catches ``ValueError`` catches
them as before.
"""

from __future__ import annotations


class UserError(ValueError):
    """A mistake in what the user gave (a scene, a file, a command-line argument), named in its message.

    The message starts with what it names (``--workers: ...``,
    ``controller.K: ...``) and is meant to be shown as it is, without a
    traceback.
    """


class ScenarioError(UserError):
    """A scene that is wrong: a field of the wrong type or value, a TOML file that is not a scene.

    Raised by :mod:`tsm_analysis.scenario.loading` and the rules of
    :mod:`tsm_analysis.scenario.validate`, the message naming the field first
    (``robots[1].position: ...``).
    """


__all__ = ["ScenarioError", "UserError"]
