"""Every buffer a scene implies is in the memory estimate; a scene over the limit is refused, naming the field."""

from __future__ import annotations

import dataclasses
import tracemalloc

import pytest

import tsm_analysis as ta
from tsm_analysis.cli import main
from tsm_analysis.scenario import ActuatorSpec, DisturbanceSpec, EstimatorSpec, scenario_to_toml
from tsm_analysis.scenario.plan import RECORD_COPIES, check_memory, memory_items, n_steps, record_bytes

BASE = ta.load_scenario("directionless")  # h = 1e-3, horizon 10 s: 10,001 samples


def robot(**changes) -> ta.Scenario:
    return BASE.replace(robots=(dataclasses.replace(BASE.robots[0], **changes),))


def refused(scene: ta.Scenario) -> str:
    tracemalloc.start()
    try:
        with pytest.raises(ValueError) as caught:
            check_memory(scene)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20  # an estimate, not an allocation of the buffers it refuses
    return str(caught.value)


@pytest.mark.parametrize(
    ("scene", "field", "what"),
    [
        (
            robot(actuator=ActuatorSpec(delay=1_000_000_000)),
            "robots[0].actuator.delay",
            "the delay line of 1,000,000,000 samples, recorded at each of 10,001 samples would take about 4.47e+05 GiB",
        ),
        (
            robot(disturbance=DisturbanceSpec(kind="random", bound=0.3, hold=1e-9)),
            "robots[0].disturbance.hold",
            "the disturbance's 10,000,000,001 random pieces would take about 298 GiB",
        ),
        (
            BASE.replace(simulation=dataclasses.replace(BASE.simulation, h=1e-7)),
            "simulation.h, simulation.horizon",
            "100,000,000 steps (10 s at h = 1e-07) would take about 53.6 GiB for the record",
        ),
    ],
)
def test_each_guard_names_the_field_that_drives_it(scene, field, what):
    message = refused(scene)
    assert message.startswith(f"{field}: {what} (")
    assert "above simulation.max_memory_mb = 2048;" in message and message.endswith("or raise simulation.max_memory_mb")


def test_a_filters_history_is_counted_and_named():
    kalman = robot(estimator=EstimatorSpec(kind="kf-ca"))
    items = {item.field: item.size for item in memory_items(kalman)}
    samples = n_steps(kalman) + 1
    assert items["robots[0].estimator.kind"] == RECORD_COPIES * samples * (6 + 36 + 1) * 8
    tight = kalman.replace(simulation=dataclasses.replace(kalman.simulation, max_memory_mb=1.0))
    assert refused(tight).startswith("robots[0].estimator.kind: the kf-ca filter's 43 states at each of 10,001")


def test_the_total_is_the_sum_of_every_buffer():
    scene = robot(
        actuator=ActuatorSpec(delay=5),
        disturbance=DisturbanceSpec(kind="random", bound=0.3, hold=0.1, seed=1),
        estimator=EstimatorSpec(kind="kf-cv"),
    )
    samples = n_steps(scene) + 1
    sizes = {item.field: item.size for item in memory_items(scene)}
    assert sizes == {
        "simulation.h, simulation.horizon": RECORD_COPIES * record_bytes(scene),
        "robots[0].actuator.delay": 5 * 16 * (RECORD_COPIES * samples + 1),
        "robots[0].disturbance.hold": samples * 16 + 4 * 101 * 8,
        "robots[0].estimator.kind": RECORD_COPIES * samples * 21 * 8,
    }
    total = sum(sizes.values())
    at_limit = scene.replace(simulation=dataclasses.replace(scene.simulation, max_memory_mb=total / 2**20))
    check_memory(at_limit)  # exactly at the limit: accepted
    over = scene.replace(simulation=dataclasses.replace(scene.simulation, max_memory_mb=0.999 * total / 2**20))
    assert refused(over).startswith("simulation.h, simulation.horizon: ")


@pytest.mark.slow
def test_the_cli_refuses_a_delay_that_would_take_the_machine_in_one_line(tmp_path, capsys):
    scene = tmp_path / "delay.toml"
    scene.write_text(scenario_to_toml(robot(actuator=ActuatorSpec(delay=1_000_000_000))))
    assert main(["simulate", str(scene)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "robots[0].actuator.delay: the delay line of 1,000,000,000 samples" in err
    assert "\n" not in err


def test_the_readme_quotes_the_guards_as_they_are():
    from pathlib import Path

    readme = (Path(__file__).parents[2] / "README.md").read_text()
    delay = refused(robot(actuator=ActuatorSpec(delay=1_000_000_000)))
    hold = refused(robot(disturbance=DisturbanceSpec(kind="random", bound=0.3, hold=1e-9)))
    quoted = [message.split(" would take ")[1].split(" (")[0] for message in (delay, hold)]
    assert f"refused at once ({quoted[0]}), as is `hold = 1e-9` ({quoted[1]})." in readme
