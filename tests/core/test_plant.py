import numpy as np

from tsm_analysis.core.plant import zoh_step


def test_zoh_step_vectorised():
    p, v = zoh_step(np.zeros((3, 2)), np.ones((3, 2)), np.ones((3, 2)), 0.1)
    np.testing.assert_allclose(p, 0.105)
    np.testing.assert_allclose(v, 1.1)
