"""Named state: ``BipedBatch``'s views read and write the kernel rows they name, and
``GroupBatch`` routes touchdown pulses along its coupling graph (the observation spec
built on them: ``tests/envs/test_observation_spec.py``)."""

from __future__ import annotations

import numpy as np
import pytest

from taga_envs.model import MAX_PUSHES, NOMINAL, BipedBatch, Flat, Push, Recording
from taga_envs.model.fields import AUX_FIELDS, DRIVE_FIELDS, LINKS, STATE_FIELDS
from taga_envs.model.group import CouplingGraph, GroupBatch, PairBatch


@pytest.fixture(scope="module")
def walked() -> BipedBatch:
    batch = BipedBatch([NOMINAL.with_(u0=4.8 + 0.1 * i) for i in range(11)], Flat(), dt=2e-4)
    batch.step(6000)  # 1.2 s: touchdowns and work on every biped, 11 bipeds over two blocks
    return batch


def test_state_views_are_the_named_columns_of_the_state_matrix(walked):
    s = walked.state_matrix()
    assert s.shape == (11, len(STATE_FIELDS))
    np.testing.assert_array_equal(walked.hip_x, s[:, STATE_FIELDS["hip_x"]])
    np.testing.assert_array_equal(walked.hip_y, s[:, STATE_FIELDS["hip_y"]])
    np.testing.assert_array_equal(walked.hip_vx, s[:, STATE_FIELDS["hip_vx"]])
    np.testing.assert_array_equal(walked.hip_velocity, s[:, [STATE_FIELDS["hip_vx"], STATE_FIELDS["hip_vy"]]])
    np.testing.assert_array_equal(walked.link_angles, s[:, [STATE_FIELDS[k] for k in LINKS]])
    np.testing.assert_array_equal(walked.link_rates, s[:, [STATE_FIELDS[f"{k}_rate"] for k in LINKS]])
    assert (walked.hip_x > 0.3).all()  # it walked forward (m)
    assert ((walked.link_angles > 0.5) & (walked.link_angles < 2.7)).all()  # rad, legs below the hip


def test_bookkeeping_views_have_units_and_shapes(walked):
    counts, times, x = walked.touchdown_counts, walked.touchdown_times, walked.touchdown_x
    assert counts.shape == times.shape == x.shape == (11, 2)
    assert (counts >= 1).all() and np.array_equal(counts, np.round(counts))
    np.testing.assert_allclose(walked.clock, 6000 * 2e-4)  # s, every biped's own clock
    assert ((times > 0) & (times <= walked.clock[:, None])).all()
    assert (walked.work > 0).all()
    assert walked.fell.dtype == bool and not walked.fell.any() and not walked.diverged.any()
    assert walked.active.all()


def test_drive_views_round_trip_through_the_kernel_rows():
    batch = BipedBatch(NOMINAL, Flat(), dt=2e-4, n=3)
    batch.u0 = [4.0, 5.0, 6.0]
    batch.u0_hip = np.array([[0.1, -0.2], [0.3, 0.0], [0.0, 0.5]])
    gains = np.arange(24.0).reshape(3, 8) / 10
    batch.feedback_gains = gains
    extra = np.zeros((3, 12))
    extra[:, 2] = -0.75
    batch.extra_input = extra
    np.testing.assert_array_equal(batch.u0, [4.0, 5.0, 6.0])
    np.testing.assert_array_equal(batch.u0_hip, [[0.1, -0.2], [0.3, 0.0], [0.0, 0.5]])
    np.testing.assert_array_equal(batch.feedback_gains, gains)
    np.testing.assert_array_equal(batch.extra_input, extra)
    batch.u0_hip = np.array([0.4, 0.5, 0.6])  # (N,): both sides alike
    np.testing.assert_array_equal(batch.u0_hip, [[0.4, 0.4], [0.5, 0.5], [0.6, 0.6]])
    index = batch.flat_index("params", ("u0", "u0_hip_left", "gain_8"))
    expected = np.c_[batch.u0, batch.u0_hip[:, 1], gains[:, 7]]
    np.testing.assert_array_equal(batch.params.reshape(-1)[index], expected)
    with pytest.raises(ValueError, match="u0_hip"):
        batch.u0_hip = np.ones((3, 3))
    with pytest.raises(ValueError, match="unknown params field"):
        batch.flat_index("params", ("u0", "not_a_drive"))
    assert set(DRIVE_FIELDS) >= {"u0", "u0_hip_right", "gain_1", "extra_12"}


def test_active_flag_freezes_a_biped_and_dynamics_copy_one_into_another(walked):
    batch = BipedBatch(NOMINAL, Flat(), dt=2e-4, n=2)
    batch.step(500)
    batch.active = [True, False]
    before = batch.state_matrix()
    batch.step(200)
    after = batch.state_matrix()
    assert np.array_equal(after[1], before[1]) and not np.array_equal(after[0], before[0])
    batch.set_dynamics(batch.dynamics([0]), [1])  # biped 0's state and clock into biped 1
    np.testing.assert_array_equal(batch.state_matrix()[1], batch.state_matrix()[0])
    assert batch.active.all() and batch.clock[1] == batch.clock[0]
    batch.step(300)
    np.testing.assert_array_equal(batch.state_matrix()[1], batch.state_matrix()[0])  # bit for bit after


def test_recording_fields_and_pushes():
    batch = BipedBatch(NOMINAL, Flat(), dt=2e-4, n=2)
    batch.set_pushes(1, [Push(50.0, 0.1, 0.2)])
    assert batch.pushes(0) == () and batch.pushes(1) == (Push(50.0, 0.1, 0.2),) and MAX_PUSHES == 4
    rec = Recording(*batch.record(50, 40))
    assert rec.hip_x.shape == rec.fell.shape == (41, 2) and rec.contacts.shape == (41, 2, 2)
    np.testing.assert_array_equal(rec.hip_x[-1], batch.hip_x)
    np.testing.assert_array_equal(rec.aux_field("td_count_right")[-1], batch.touchdown_counts[:, 0])
    assert set(AUX_FIELDS) >= {"fell", "diverged", "work", "steps", "active"}


# --------------------------------------------------------------------------- coupled groups

def test_ring_graph_targets_and_validation():
    ring = CouplingGraph.ring(3)
    assert [t.tolist() for t in ring.targets(2)] == [[1], [2], [0], [4], [5], [3]]
    assert [t.tolist() for t in CouplingGraph.pair().targets(2)] == [[1], [0], [3], [2]]
    with pytest.raises(ValueError, match="edge"):
        CouplingGraph(3, ((0, 3),))


def test_three_bipeds_in_a_ring_pulse_their_next_neighbour():
    """Biped 0 pulses 1, 1 pulses 2, 2 pulses 0; in group 1 only biped 3 sends (the others'
    targets take no pulse): every pulse arrives where the graph points and nowhere else."""
    params = [NOMINAL.with_(u0=4.9 + 0.05 * i) for i in range(6)]
    amplitude = np.full((6, 2), -0.3)
    amplitude[[3, 5]] = 0.0  # in group 1 only biped 4 (target of biped 3) takes pulses
    group = GroupBatch(params, Flat(), graph=CouplingGraph.ring(3), pulse_amplitude=amplitude,
                       pulse_duration=0.1, pulse_start=0.5)
    group.advance(1500)  # 3 s
    sent = np.array([[sum(1 for t, _ in group.events[i][side] if t >= 0.5) for side in range(2)]
                     for i in range(6)])
    assert (sent[:3] > 0).all()
    expected = np.zeros((6, 2), np.int64)
    for i in range(6):
        for j in group.targets[i]:
            expected[j] += sent[i] * (amplitude[j] != 0)
    np.testing.assert_array_equal(group.pulses_received, expected)
    assert group.pulses_received[[3, 5]].sum() == 0 and (group.pulses_received[4] > 0).all()


def test_speculation_changes_no_bit_in_a_ring():
    params = [NOMINAL.with_(u0=4.9 + 0.05 * i) for i in range(3)]
    runs = []
    for speculative in (True, False):
        group = GroupBatch(params, Flat(), graph=CouplingGraph.ring(3), pulse_duration=0.1, pulse_start=0.3,
                           speculative=speculative)
        group.advance(600)
        runs.append((group.batch.state_matrix(), group.pulses_received.copy()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def test_pair_batch_is_the_two_member_group():
    pair = PairBatch([NOMINAL, NOMINAL], Flat())
    assert pair.group_size == 2 and pair.graph == CouplingGraph.pair()
    assert [int(t[0]) for t in pair.targets] == pair.partner.tolist() == [1, 0]


def test_threads_only_for_calls_with_enough_work(monkeypatch):
    """Batches of >= PARALLEL_MIN_BIPEDS go to the threads only when a call integrates at
    least PARALLEL_MIN_WORK biped-steps (short pulse chunks stay on one thread), and the
    two give the same bits."""
    from taga_envs.model import batch as batch_module

    seen = []
    real = batch_module.run_blocks

    def recording(op, n_blocks, args, *, threaded):
        seen.append(threaded)
        real(op, n_blocks, args, threaded=threaded)

    monkeypatch.setattr(batch_module, "run_blocks", recording)
    n = batch_module.PARALLEL_MIN_BIPEDS
    short = -(-batch_module.PARALLEL_MIN_WORK // n) - 1  # one step short of the threshold
    a, b = BipedBatch(NOMINAL, Flat(), n=n), BipedBatch(NOMINAL, Flat(), n=n)
    a.step(short + 1)
    for _ in range(short + 1):
        b.step(1)
    assert seen[0] is True and not any(seen[1:])
    assert np.array_equal(a.state, b.state) and np.array_equal(a.aux, b.aux)
