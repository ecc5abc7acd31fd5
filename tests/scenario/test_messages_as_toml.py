"""A scene error shows an array as the scene file wrote it: a TOML list, not a Python tuple."""

import pytest

from tsm_analysis.scenario import scenario_from_dict
from tsm_analysis.scenario.validate import as_toml


def _scene(**robot):
    base = {"position": [1.0, 1.0], "target": {"kind": "stationary", "position": [0.0, 0.0]}}
    return {"robots": [{**base, **robot}]}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (
            _scene(target={"kind": "waypoints", "points": [[0, 0], [1, 1]], "times": [1, 0]}),
            "robots[0].target.times: expected strictly increasing times, got [1, 0]",
        ),
        (
            _scene(estimator={"kind": "kf-cv", "dropout_windows": [[2, 1]]}),
            "robots[0].estimator.dropout_windows[0]: expected start < stop, got [2, 1]",
        ),
        (
            _scene(estimator={"kind": "kf-cv", "dropout_windows": [[0, 1]]}),
            "so a window must start after 0, got [0, 1]",
        ),
        (
            {**_scene(), "walls": [{"point": [5, 0], "normal": [0, 0]}]},
            "walls[0].normal: expected a non-zero vector, got [0, 0]",
        ),
    ],
)
def test_a_scene_error_echoes_a_list_as_a_list(data, message):
    with pytest.raises(ValueError) as err:
        scenario_from_dict(data)
    assert str(err.value).endswith(message) and "(" not in str(err.value).split("got ")[-1]


def test_as_toml_turns_nested_tuples_into_lists_and_leaves_the_rest():
    assert as_toml(((1.0, 2.0), (3.0, 4.0))) == [[1.0, 2.0], [3.0, 4.0]]
    assert as_toml("abc") == "abc" and as_toml(1.5) == 1.5 and as_toml([1, (2, 3)]) == [1, (2, 3)]
