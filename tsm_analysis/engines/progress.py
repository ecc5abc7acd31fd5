"""Progress bars of the engines: simulated time within one run, scenes within a list of runs.

A run's bar (:class:`TimeBar`) follows the simulated time from inside the
integration, through the right-hand side python-control or the ideal engine
calls (:func:`following`): it reads the time and changes nothing else, so a
run with a bar gives the same samples as one without. A list of scenes
(:func:`tsm_analysis.engines.run_scenarios`) shows a bar of its scenes while
:func:`scene_progress` is in force: the study runner sets it around the
chunks it evaluates in its own process, so a long chunk is not silent.
Every bar appears only once its run has lasted :data:`DELAY` seconds, on stderr.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

#: Seconds a run lasts before its bar appears (a short run prints nothing).
DELAY = 1.0
#: Updates of a time bar over a run, at most (each is a call into tqdm).
TIME_UPDATES = 200

_SCENES: ContextVar[str | None] = ContextVar("scene_progress", default=None)


class TimeBar:
    """A tqdm bar over a run's simulated time.

    Parameters
    ----------
    horizon : float
        The run's last time, > 0.
    desc : str
        Label of the bar.
    enabled : bool
        False makes every method a no-op.
    """

    def __init__(self, horizon: float, desc: str, enabled: bool = True) -> None:
        from tqdm.auto import tqdm

        self.horizon = float(horizon)
        self.step = self.horizon / TIME_UPDATES
        self.shown = 0.0
        self.bar = tqdm(
            total=self.horizon,
            desc=desc,
            delay=DELAY,
            disable=not enabled,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.4g}/{total:.4g} s simulated [{elapsed}<{remaining}]",
        )

    def advance(self, t: float) -> None:
        """Move the bar to simulated time `t` (never back).

        Parameters
        ----------
        t : float
            A time the integration has reached (or tried).

        Returns
        -------
        None
            The bar shows ``min(t, horizon)``.
        """
        if t >= self.shown + self.step:
            t = min(float(t), self.horizon)
            self.bar.update(t - self.shown)
            self.shown = t

    def close(self, finished: bool = True) -> None:
        """Close the bar, filled to the horizon if the run `finished`.

        Parameters
        ----------
        finished : bool
            Whether the run reached its horizon.

        Returns
        -------
        None
            The bar is closed.
        """
        if finished and self.shown < self.horizon:
            self.bar.update(self.horizon - self.shown)
            self.shown = self.horizon
        self.bar.close()


@contextmanager
def following(owner: Any, name: str, bar: TimeBar, time_argument: int = 0) -> Iterator[None]:
    """Let a right-hand side move a time bar while the block runs.

    Parameters
    ----------
    owner : object
        What holds the function: a system (python-control's ``_rhs``) or a
        class (the ideal engine's ``IdealLoop.rhs``).
    name : str
        The function's attribute name.
    bar : TimeBar
        The bar to move.
    time_argument : int
        Position of the time among the function's arguments (after ``self``
        for a method looked up on a class).

    Returns
    -------
    contextmanager
        Inside it, each call of ``owner.name`` first moves the bar to its time
        and then returns what the function returns; afterwards the function
        is the one it was.
    """
    had_own = name in vars(owner)
    original: Callable = vars(owner)[name] if had_own else getattr(owner, name)

    def followed(*args: Any, **kwargs: Any) -> Any:
        bar.advance(args[time_argument])
        return original(*args, **kwargs)

    setattr(owner, name, followed)
    try:
        yield
    finally:
        if had_own:
            setattr(owner, name, original)
        else:
            delattr(owner, name)


@contextmanager
def scene_progress(desc: str = "scenes") -> Iterator[None]:
    """Show a bar of the scenes of each list of runs made in this block.

    Parameters
    ----------
    desc : str
        Label of the bars.

    Returns
    -------
    contextmanager
        While it is in force, :func:`scenes_bar` gives a bar.
    """
    token = _SCENES.set(desc)
    try:
        yield
    finally:
        _SCENES.reset(token)


def scenes_bar(count: int) -> Any:
    """A bar of `count` scenes if :func:`scene_progress` is in force, else None.

    Parameters
    ----------
    count : int
        Scenes in the list.

    Returns
    -------
    tqdm or None
        A bar that does not stay on screen once closed (the chunk's bar does);
        None outside :func:`scene_progress` or for a single scene.
    """
    desc = _SCENES.get()
    if desc is None or count < 2:
        return None
    from tqdm.auto import tqdm

    return tqdm(total=count, desc=f"{desc} (scenes)", unit="scene", delay=DELAY, leave=False)


__all__ = ["DELAY", "TIME_UPDATES", "TimeBar", "following", "scene_progress", "scenes_bar"]
