import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.patches import Circle

from tsm_analysis.engines import run_scenarios
from tsm_analysis.paper.examples import RunSize, example_scenario
from tsm_analysis.plotting import control_figure, save_figure, scene_figure, snapshot_times
from tsm_analysis.plotting.animation import animate, frame_times
from tsm_analysis.plotting.flaws import hessian_figure, offset_minimum_figure, polar_singularity_figure
from tsm_analysis.plotting.style import ROBOT_COLOUR, TARGET_COLOUR
from tsm_analysis.results.replay import direction_along, range_term

TINY = RunSize("tiny", 4e-3, 2.0, (1.0,), (1.0,), 0.5, (4e-3,))


@pytest.fixture(scope="module")
def runs():
    keys = [("7.1", "paper"), ("7.1", "corrected"), ("7.3", "paper")]
    res = run_scenarios([example_scenario(ex, pot, TINY) for ex, pot in keys], "batch")
    return dict(zip(keys, res, strict=True))


def test_scene_draws_obstacles_and_robots_to_scale(runs):
    res = runs[("7.1", "paper")]
    fig = scene_figure(res, t=1.0)
    ax = fig.axes[0]
    radii = sorted(round(p.radius, 6) for p in ax.patches if isinstance(p, Circle))
    sc = res.scenario
    assert sc.discs[0].radius in radii
    assert radii.count(sc.robots[0].radius) == 2
    assert ax.get_aspect() == 1.0
    colours = {to_rgba(line.get_color()) for line in ax.lines}
    assert to_rgba(ROBOT_COLOUR) in colours and to_rgba(TARGET_COLOUR) in colours
    robot_path = next(line for line in ax.lines if line.get_label() == "robot1 path")
    k = int(np.searchsorted(res.time, 1.0, side="right"))
    assert np.allclose(robot_path.get_xydata(), res.robot("robot1").position[:k])
    plt.close(fig)


def test_control_figure_marks_the_switch(runs):
    res = runs[("7.1", "corrected")]
    fig = control_figure(res)
    assert len(fig.axes) == 3
    vlines = [
        ln.get_xdata()[0] for ln in fig.axes[0].lines if len(set(ln.get_xdata())) == 1 and ln.get_linestyle() == "--"
    ]
    for name in res.scenario.robot_names:
        t = res.metrics[name]["reaching_time"]
        if t is not None:
            assert t in vlines
    plt.close(fig)


def test_snapshot_times_are_in_the_run(runs):
    res = runs[("7.3", "paper")]
    times = snapshot_times(res)
    assert set(times) == {"mobile", "stationary", "final"}
    assert all(0.0 <= t <= res.time[-1] for t in times.values())


def test_save_figure_writes_png_and_pdf(tmp_path, runs):
    paths = save_figure(scene_figure(runs[("7.1", "paper")]), tmp_path / "sub" / "scene")
    assert [p.suffix for p in paths] == [".png", ".pdf"] and all(p.stat().st_size > 1000 for p in paths)


def test_animation_writes_a_gif(tmp_path, runs):
    res = runs[("7.3", "paper")]
    times = frame_times(res, 0.5)
    assert times[0] == 0.0 and times[-1] == pytest.approx(res.time[-1])
    with pytest.raises(ValueError, match="frame_step"):
        frame_times(res, 0.0)
    path = animate(res, tmp_path / "a.gif", frame_step=1.0, dpi=40)
    assert path.read_bytes()[:3] == b"GIF"


def test_flaw_figures_use_the_runs(runs):
    d = direction_along(runs[("7.1", "paper")], 0)
    tr = runs[("7.1", "paper")].robot("robot1")
    assert np.allclose(d.beta_r, tr.beta_r) and np.allclose(d.beta_theta, tr.beta_theta)
    for fig in (
        offset_minimum_figure(runs[("7.1", "paper")], runs[("7.1", "corrected")]),
        hessian_figure(runs[("7.1", "paper")]),
    ):
        assert fig.axes
        plt.close(fig)


def test_range_term_is_the_u_r_term_along_the_run(runs):
    res = runs[("7.1", "corrected")]
    r, term, s1 = range_term(res, 0)
    tr = res.robot("robot1")
    assert np.allclose(r, tr.r) and np.allclose(s1, np.abs(tr.S1))
    # r' = S1 - b_r r^(3/5) from the controller's own S1, independently of the recomputed polar state
    expected = np.abs(tr.beta_r * 0.6 * r**-0.4 * (tr.S1 - tr.beta_r * r**0.6))
    far = r > 1e-3
    assert far.sum() > 100
    assert np.allclose(term[far], expected[far], rtol=1e-6, atol=1e-9)
    fig = polar_singularity_figure(res, res)
    assert len(fig.axes) == 2
    plt.close(fig)


def test_time_response_plot_draws_a_panel_per_quantity_and_a_column_per_robot():
    import matplotlib.pyplot as plt

    from tsm_analysis import load_scenario
    from tsm_analysis.engines import simulate_batch
    from tsm_analysis.plotting import time_response_plot
    from tsm_analysis.scenario.edit import with_settings

    result = simulate_batch([with_settings(load_scenario("paper-7.1"), horizon=1.0)])[0]
    fig, axes = time_response_plot(result)
    assert axes.shape == (4, 2) and [a.get_title() for a in axes[0]] == ["robot1", "robot2"]
    assert axes[1, 0].get_yscale() == "log"
    assert len(axes[0, 0].lines) == 2  # x and y of the position
    plt.close(fig)
    fig, axes = time_response_plot(result, signals=["clearance"], robots=["robot2"])
    assert axes.shape == (1, 1)
    plt.close(fig)
    with pytest.raises(ValueError, match="signals"):
        time_response_plot(result, signals=["speed"])
    with pytest.raises(ValueError, match="robots"):
        time_response_plot(result, robots=["robot9"])
