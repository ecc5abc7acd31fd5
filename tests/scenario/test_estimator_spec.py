import numpy as np
import pytest

from tsm_analysis.scenario import EstimatorSpec, scenario_from_dict


def _doc(**estimator):
    return {
        "name": "kf",
        "simulation": {"h": 0.01, "horizon": 1.0, "capture_radius": 0.05},
        "robots": [
            {
                "name": "robot1",
                "position": [-4.0, 0.3],
                "target": {"kind": "circle", "centre": [0.0, 0.0], "radius": 1.6, "omega": 0.1},
                "estimator": estimator,
            }
        ],
        "discs": [{"centre": [0.0, 0.0], "radius": 1.0}],
    }


def test_toml_estimator_table():
    sc = scenario_from_dict(_doc(kind="kf-ca", measurement_std=0.02, seed=3, dropout_windows=[[0.5, 0.7]]))
    e = sc.robots[0].estimator
    assert e.kind == "kf-ca" and e.dropout_windows == ((0.5, 0.7),) and e.is_filter
    np.testing.assert_allclose(np.diag(e.covariance()), [4e-4, 4e-4, 1, 1, 1, 1])
    assert scenario_from_dict(_doc()).robots[0].estimator == EstimatorSpec()
    P = np.diag([1.0, 1.0, 2.0, 2.0]).tolist()
    assert scenario_from_dict(_doc(kind="kf-cv", initial_covariance=P)).robots[0].estimator.covariance()[2, 2] == 2.0


@pytest.mark.parametrize(
    ("estimator", "field"),
    [
        ({"kind": "ukf"}, "estimator.kind"),
        ({"kind": "kf-cv", "measurement_std": -0.1}, "estimator.measurement_std"),
        ({"kind": "kf-cv", "process_noise": -1.0}, "estimator.process_noise"),
        ({"kind": "kf-cv", "seed": -1}, "estimator.seed"),
        ({"kind": "kf-cv", "h": 0.02}, "estimator.h"),
        ({"kind": "kf-cv", "initial_covariance": np.eye(6).tolist()}, "estimator.initial_covariance"),
        (
            {"kind": "kf-cv", "initial_covariance": [[1, 2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},
            "estimator.initial_covariance",
        ),
        ({"kind": "kf-cv", "initial_covariance": (-np.eye(4)).tolist()}, "estimator.initial_covariance"),
        ({"kind": "kf-ca", "initial_covariance": [1, 1, 1, 1, 0, 1]}, "estimator.initial_covariance"),
        ({"kind": "kf-cv", "dropout_windows": [[0.5, 0.2]]}, "estimator.dropout_windows"),
        ({"kind": "kf-cv", "dropout_windows": [[0.0, 0.2]]}, "estimator.dropout_windows"),
        ({"kind": "kf-cv", "line_of_sight": True}, "estimator.line_of_sight"),
        ({"kind": "kf-cv", "colour": "red"}, "estimator"),
    ],
)
def test_bad_estimator_settings_name_the_field(estimator, field):
    with pytest.raises(ValueError, match=rf"robots\[0\]\.{field}"):
        scenario_from_dict(_doc(**estimator))


def test_continuous_mode_refuses_a_filter():
    doc = _doc(kind="kf-cv")
    doc["simulation"].update(mode="continuous")
    doc["controller"] = {"switching": "sat"}
    with pytest.raises(ValueError, match=r"robots\[0\]\.estimator\.kind"):
        scenario_from_dict(doc)
    doc["robots"][0]["estimator"] = {"kind": "oracle"}
    scenario_from_dict(doc)
