"""A diagram composed by hand from the public builders equals closed_loop, and takes a block of the user's own."""

from __future__ import annotations

import control as ct
import numpy as np

from tsm_analysis.blocks import point_mass, target_generator, tsm_controller_block
from tsm_analysis.engines.control import simulate
from tsm_analysis.scenario import load_scenario
from tsm_analysis.scenario.edit import with_settings
from tsm_analysis.scenario.plan import build_plan, time_grid

SCENE = with_settings(load_scenario("disc"), horizon=3.0)  # one robot, a disc, the paper potential


def _hand_built(between=None):
    # What a user writes: the scene's plan gives the field, obstacles and gains.
    plan = build_plan(SCENE)
    rob, h = plan.robots[0], SCENE.simulation.h
    blocks = [
        point_mass("robot1", h),
        target_generator(rob.target, "target1", h),
        tsm_controller_block(rob.field, rob.obstacles, plan.gains, "ctrl1", h),
    ]
    wires = [
        ["robot1.halt_at", "ctrl1.halt_at"],
        ["ctrl1.p", "robot1.p"],
        ["ctrl1.v", "robot1.v"],
        ["ctrl1.halted", "robot1.halted"],
        ["ctrl1.tp", "target1.p"],
        ["ctrl1.tv", "target1.v"],
        ["ctrl1.ta", "target1.a"],
    ]
    if between is None:
        wires.append(["robot1.a", "ctrl1.a"])
    else:
        blocks.append(between)
        wires += [[f"{between.name}.u", "ctrl1.a"], ["robot1.a", f"{between.name}.y"]]
    loop = ct.interconnect(
        blocks,
        connections=wires,
        inplist=[],
        outlist=["robot1.p", "ctrl1.r", "ctrl1.a"],
        outputs=["x", "y", "r", "ax", "ay"],
        ignore_outputs=[
            "ctrl1.S1",
            "ctrl1.S2",
            "ctrl1.u_r",
            "ctrl1.u_theta",
            "ctrl1.beta_r",
            "ctrl1.beta_theta",
            "ctrl1.L",
            "ctrl1.grad_L",
            "ctrl1.clearance",
        ],
        dt=h,
    )
    x0 = np.zeros(loop.nstates)
    for k in (0, 1):
        x0[loop.state_labels.index(f"robot1_p[{k}]")] = SCENE.robots[0].position[k]
        x0[loop.state_labels.index(f"robot1_v[{k}]")] = SCENE.robots[0].velocity[k]
    return ct.input_output_response(loop, time_grid(SCENE), 0, X0=x0)


def test_the_hand_built_diagram_of_a_builtin_scene_equals_closed_loop():
    mine = _hand_built()
    theirs = simulate(SCENE)
    assert np.array_equal(mine.outputs[0], theirs.signal("robot1_p[0]"))
    assert np.array_equal(mine.outputs[1], theirs.signal("robot1_p[1]"))
    assert np.array_equal(mine.outputs[2], theirs.signal("robot1_r"))


def test_a_users_own_block_between_controller_and_plant():
    limit = 0.5

    def saturate(t, x, u, params):
        n = np.hypot(u[0], u[1])
        return u * min(1.0, limit / n) if n > 0 else u

    sat = ct.nlsys(None, saturate, inputs=["u[0]", "u[1]"], outputs=["y[0]", "y[1]"], dt=SCENE.simulation.h, name="sat")
    plain, limited = _hand_built(), _hand_built(sat)
    commanded = np.hypot(plain.outputs[3], plain.outputs[4])
    assert commanded.max() > limit  # the law asks for more than the actuator gives
    assert not np.allclose(plain.outputs[2], limited.outputs[2])  # and the motion shows it
