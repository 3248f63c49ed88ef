"""The analytic coupler (``agents.analytic_coupler``) is equation (5) of the paper on the
pair env's observation; the pair env's claims run with it in ``tests/envs/test_pair.py``."""

from __future__ import annotations

import numpy as np
import pytest

from agents.analytic_coupler import AnalyticCoupler, make_contender
from taga_envs.envs.pair import PAIR_OBS_SIZE


def test_analytic_coupler_is_equation_5():
    coupler = AnalyticCoupler(tau0=2.0, c1=0.5, c2=1.0, rate_scale=0.5)
    obs = np.zeros(PAIR_OBS_SIZE, np.float32)
    obs[62], obs[63] = 0.2, -0.05  # the other is 0.2 m ahead, 0.05 m/s slower
    a = coupler.act({"biped_0": obs})["biped_0"]
    assert a.shape == (1,) and a.dtype == np.float32
    assert a[0] == pytest.approx((0.5 * 0.2 + 1.0 * -0.05) / 2.0 / 0.5)
    obs[62] = 50.0
    assert coupler.act({"biped_0": obs})["biped_0"][0] == 1.0  # clipped
    with pytest.raises(ValueError, match="tau0"):
        AnalyticCoupler(tau0=float("nan"))
    with pytest.raises(ValueError, match="name"):
        make_contender("telepathy")
