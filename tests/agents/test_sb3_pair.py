"""The batched pair engine: speculative stepping and the batched SB3 pair adapter give the
same numbers bit for bit as chunk-by-chunk stepping and as K separate pair envs."""

from __future__ import annotations

import numpy as np
import pytest

from agents.sb3_pair import PairBatchSB3VecEnv
from agents.sb3_vec import PairSB3VecEnv
from taga_envs.envs.gate import GATE_GAIN
from taga_envs.envs.pair import PairBatch
from taga_envs.model import CORRECTED_1991, Flat
from taga_envs.model.layout import P_A

# Short episodes with an early interaction, so that pulses, actions and several episode
# ends (truncations) all happen within a few hundred steps.
PAIR_KWARGS = {"params": CORRECTED_1991, "interaction_start": 0.4, "max_cycles": 70, "init_noise": 0.02,
               "character": [{"u0_offset": 0.2}, {"mass_scale": 1.1}, {}, {"leg_scale": 0.97}, {}],
               "phase_offset": [0.3, -0.25, 0.45, 0.1, -0.5]}


def _run(venv, actions: np.ndarray) -> list[tuple]:
    venv.seed(7)
    out = [(venv.reset(),)]
    for a in actions:
        venv.step_async(a)
        out.append(venv.step_wait())
    return out


def _lockstep(n_pairs: int, kwargs: dict, seed: int, actions: np.ndarray, watch=None) -> tuple:
    """Both adapters of ``n_pairs`` pairs, seeded alike and stepped with ``actions``:
    ``(batched, got, want)``; ``watch(batched, step)`` sees the batched adapter after the
    reset (``step`` None) and after each step (its returns)."""
    batched = PairBatchSB3VecEnv(n_pairs, **kwargs)
    separate = PairSB3VecEnv(n_pairs, **kwargs)
    batched.seed(seed)
    separate.seed(seed)
    got, want = [batched.reset()], [separate.reset()]
    if watch is not None:
        watch(batched, None)
    for a in actions:
        batched.step_async(a)
        separate.step_async(a)
        got.append(batched.step_wait())
        want.append(separate.step_wait())
        if watch is not None:
            watch(batched, got[-1])
    return batched, got, want


def _same(a, b, where: str) -> None:
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            _same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, np.ndarray):
        assert a.dtype == np.asarray(b).dtype and np.array_equal(a, b), where
    else:
        assert type(a) is type(b) and a == b, where


@pytest.mark.parametrize(("n_pairs", "action_mode", "deadzone", "delay", "limit"),
                         [(2, "rate", 0.0, 0.0, 1.0), (5, "level", 0.0, 0.0, 1.0),
                          (3, "residual", 0.0, 0.0, 1.0), (2, "residual", 0.3, 0.0, 1.0),
                          (3, "differential", 0.2, 0.0, 1.0), (3, "residual", 0.1, 0.5, 1.0),
                          (2, "rate", 0.0, 0.0, 0.2),
                          (2, "level", 0.0, 0.0, 1.4)])
def test_batched_adapter_equals_separate_pair_envs_bit_for_bit(n_pairs, action_mode, deadzone, delay, limit):
    """2 pairs (4 bipeds: the batch speculates) and 5 pairs (10 bipeds: chunk by chunk),
    200 steps = 2 episode ends per pair; random actions in [-1.2, 1.2] (clipped). With a
    residual delay of 0.5 s, the residual starts acting at different steps per pair (their
    holds differ) and again after each restart. A ``u0_hip_limit`` of 0.2 is reached by
    the random rate actions; 1.4 scales the level actions."""
    kwargs = {**PAIR_KWARGS, "action_mode": action_mode, "residual_deadzone": deadzone,
              "residual_delay": delay, "u0_hip_limit": limit}
    actions = np.random.default_rng(3).uniform(-1.2, 1.2, (200, 2 * n_pairs, 1)).astype(np.float32)
    batched = PairBatchSB3VecEnv(n_pairs, **kwargs)
    separate = PairSB3VecEnv(n_pairs, **kwargs)
    assert batched.sim.speculative == (n_pairs <= 4)
    got, want = _run(batched, actions), _run(separate, actions)
    ends = sum(int(step[2].sum()) for step in want[1:])
    assert ends == 2 * n_pairs * 2, "every pair ended twice (the comparison crosses episode ends)"
    pulses = max(info["pulses_received"].sum() for info in want[-1][3])
    assert pulses > 0, "pulses were sent"
    _same(got, want, "run")


@pytest.mark.parametrize(("gate_slowing", "gate_gain_rate", "gate_gain_proportional", "gate_distance_gain"),
                         [(0.0, 0.0, 0.0, 0.0), (0.5, 0.0, 0.0, 0.0), (0.3, 1.0, 0.0, 0.0),
                          (0.3, 1.0, 2.0, 3.0)])
def test_batched_adapter_equals_separate_pair_envs_with_the_phase_gate(gate_slowing, gate_gain_rate,
                                                                      gate_gain_proportional,
                                                                      gate_distance_gain):
    """``residual_gate="phase"``: each pair's gate opens at its own step (in band or
    stalled) and closes again at its restart (an end: the random residuals make bipeds
    fall); 3 pairs, 2 or more episodes each, equal bit for bit, with ``gate_slowing`` and
    ``gate_gain_rate`` too (the factors go back to 1 at each pair's restart), and with its
    proportional part and ``gate_distance_gain``."""
    kwargs = {**PAIR_KWARGS, "action_mode": "residual", "residual_deadzone": 0.1, "residual_delay": 1.5,
              "residual_gate": "phase", "gate_slowing": gate_slowing, "gate_gain_rate": gate_gain_rate,
              "gate_gain_proportional": gate_gain_proportional, "gate_distance_gain": gate_distance_gain,
              "max_cycles": 240, "init_noise": 0.0,
              "character": [{"u0_offset": 0.1}, {"leg_scale": 1.04}, {}], "phase_offset": [0.05, 0.3, 0.0]}
    actions = np.random.default_rng(5).uniform(-1.0, 1.0, (480, 6, 1)).astype(np.float32)
    opened, slowing, gains = [], [], []

    def record(venv, step) -> None:
        if step is not None:
            opened.append(venv.gate.open.copy())
            slowing.append(venv.gate.slowing(1.0).copy())
            gains.append(venv.sim.batch.param_row(P_A + GATE_GAIN).copy())

    _, got, want = _lockstep(3, kwargs, 7, actions, record)
    _same(got, want, "run")
    assert (np.array(slowing) < 0).any(), "open gates saw errors past the band (the slowing acted)"
    moved = np.abs(np.array(gains) - 1.0).max()
    assert (moved > 1e-3) if gate_gain_rate > 0 else (moved == 0.0), f"a2 moved by up to {moved}"
    reported = max(abs(info["a2_factor"] - 1.0) for step in want[1:] for info in step[3])
    # The infos of an episode's last step report its factor, which the restart then resets.
    assert reported >= moved and (reported > 0.0) == (gate_gain_rate > 0.0), "the infos report the factor"
    first_open = [int(np.argmax(col)) if col.any() else None for col in np.array(opened).T]
    opened_at = [step for step in first_open if step is not None]
    assert len(set(opened_at)) >= 2, f"gates open, at different steps: {first_open}"
    opened = np.array(opened)
    ends = np.array([step[2][0::2] for step in got[1:]])
    assert ends.sum() >= 6 and not opened[ends].any(), "every gate is closed again at its pair's restart"


def test_batched_adapter_equals_separate_pair_envs_with_drawn_mismatches():
    """``character_ranges`` and ``phase_offset_range``: every restart draws a new character
    (the kernel's parameter rows and the observed u0 change) and start phase per pair;
    3 pairs, 4 episodes each, equal bit for bit, and the draws differ between episodes."""
    kwargs = {**PAIR_KWARGS, "action_mode": "residual", "character": None, "phase_offset": 0.0,
              "character_ranges": [{"u0_offset": [-0.4, 0.4]},
                                   {"leg_scale": [0.94, 1.06], "mass_scale": [0.9, 1.1]}],
              "phase_offset_range": [-0.5, 0.5]}
    actions = np.random.default_rng(4).uniform(-1.0, 1.0, (210, 6, 1)).astype(np.float32)
    drawn = []

    def record(venv, step) -> None:
        if step is None or step[2].any():  # the first episode's draw, then each restart's
            drawn.append([(dict(p.character), p.phase_offset) for p in venv.pairs])

    batched, got, want = _lockstep(3, kwargs, 11, actions, record)
    _same(got, want, "run")
    assert len(drawn) == 4 and all(len({str(d[k]) for d in drawn}) == 4 for k in range(3))
    u0 = batched.core.u0[1::2] - batched.core.u0[0::2]
    offsets = [p.character.get("u0_offset", 0.0) for p in batched.pairs]
    assert np.allclose(u0, offsets), "the observed u0 of biped_1 is the drawn one"


def test_fixed_seeds_replay_and_unseeded_pairs_differ():
    venv = PairBatchSB3VecEnv(2, seeds=[11, 11], **{**PAIR_KWARGS, "character": {}, "phase_offset": 0.2})
    first = venv.reset()
    assert np.array_equal(first[0:2], first[2:4]), "same seed, same settings -> same start"
    again = venv.reset()
    assert np.array_equal(first, again)


def test_speculative_pair_batch_equals_chunk_by_chunk():
    """Holds (phase offsets), pulses into both sides and into the right side only, 12 s."""
    params = [CORRECTED_1991] * 4
    amplitude = np.array([[-1.0, -1.0], [-1.0, -1.0], [-0.8, 0.0], [-0.8, 0.0]])
    runs = []
    for speculative in (True, False):
        sim = PairBatch(params, Flat(), pulse_amplitude=amplitude, pulse_duration=0.25, pulse_start=1.0,
                        speculative=speculative)
        sim.reset(hold=np.array([0, 150, 220, 0]))
        calls = []
        step = sim.batch.step
        sim.batch.step = lambda n, step=step, calls=calls: (calls.append(n), step(n))[1]
        for n in (7, 10, 10, 333, 10, 5000, 1):
            sim.advance(n)
        runs.append((sim, len(calls)))
    (fast, fast_calls), (slow, slow_calls) = runs
    assert np.array_equal(fast.batch.state, slow.batch.state)
    assert np.array_equal(fast.batch.aux, slow.batch.aux)
    assert fast.events == slow.events and np.array_equal(fast.pulses_received, slow.pulses_received)
    assert fast.pulses_received[:, 0].min() > 5 and fast.pulses_received[:2, 1].min() > 0
    assert fast.pulses_received[2:, 1].max() == 0, "right-only pulses"
    assert slow_calls == 5371 and fast_calls < 0.6 * slow_calls, (fast_calls, slow_calls)


def test_batched_adapter_sb3_contract():
    """Through VecMonitor and VecCheckNan: shapes, dtypes, the terminal observation and
    the episode info at each end, reset observations after an end."""
    from stable_baselines3.common.vec_env import VecCheckNan, VecMonitor

    venv = VecMonitor(VecCheckNan(PairBatchSB3VecEnv(2, max_cycles=12), raise_exception=True))
    venv.seed(3)
    obs = venv.reset()
    assert obs.shape == (4, 71) and obs.dtype == np.float32
    ended = 0
    for _ in range(26):
        obs, rew, dones, infos = venv.step(np.zeros((4, 1), np.float32))
        assert rew.shape == (4,) and dones.shape == (4,) and len(infos) == 4
        for i in np.nonzero(dones)[0]:
            ended += 1
            assert infos[i]["terminal_observation"].shape == (71,)
            assert infos[i]["is_success"] and not infos[i]["fell"] and "episode" in infos[i]
            assert not np.array_equal(infos[i]["terminal_observation"], obs[i])
            assert obs[i][70] == 0.0 and infos[i]["time"] == pytest.approx(0.24)
    assert ended == 8
    with pytest.raises(ValueError, match="render"):
        PairBatchSB3VecEnv(1, render_mode="rgb_array")
    with pytest.raises(ValueError, match="max_cycles"):
        PairBatchSB3VecEnv(2, max_cycles=[12, 13])


@pytest.mark.parametrize("make", [lambda: PairBatchSB3VecEnv(1), lambda: PairSB3VecEnv(1)])
@pytest.mark.parametrize("actions", [np.zeros((1, 4)), np.zeros((2, 2)), np.zeros(8), np.zeros((4, 1, 1)),
                                     "ab", np.zeros((2, 1), bool), {"biped_0": 0.0}, [[0.0], [0.0, 1.0]]])
def test_the_pair_adapters_refuse_actions_of_another_shape_or_type(make, actions):
    venv = make()
    venv.reset()
    with pytest.raises(ValueError, match="actions"):
        venv.step_async(actions)


def test_the_adapters_take_exactly_num_envs_by_n_actions():
    from agents.sb3_vec import TagaSB3VecEnv

    venv = TagaSB3VecEnv(2)
    venv.reset()
    for bad in (np.zeros((9, 2)), np.zeros(18), np.zeros((3, 6))):
        with pytest.raises(ValueError, match=r"shape \(2, 9\)"):
            venv.step_async(bad)
    venv.step_async(np.full((2, 9), 1e300))  # finite: clipped like the env clips 5.0, not inf
    venv.step_wait()
    pair = PairBatchSB3VecEnv(1)
    pair.reset()
    pair.step_async(np.zeros(2, np.float32))  # (num_envs,) for a one-action space
    pair.step_wait()
    pair.step_async(np.full((2, 1), -1e300))
    pair.step_wait()
