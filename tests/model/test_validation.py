"""Bad input raises ValueError naming the field; nothing reaches the kernel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taga_envs.model import (
    CORRECTED_1991,
    NOMINAL,
    BipedBatch,
    BipedParams,
    BodyParams,
    Composite,
    FeedbackGains,
    GroundParams,
    Hill,
    Irregular,
    JointParams,
    NeuralParams,
    Push,
    Sinusoid,
    Slope,
    TorqueGains,
    parse_terrain,
    preset,
    simulate,
    validate_dt,
)
from taga_envs.model.kernel import sincos


@pytest.mark.parametrize("field", ["hip_mass", "thigh_mass", "shank_mass", "thigh_length",
                                   "shank_length", "gravity"])
@pytest.mark.parametrize("value", [0.0, -1.0, math.nan, math.inf])
def test_body_rejects_non_physical_values(field, value):
    with pytest.raises(ValueError, match=f"BodyParams.{field}"):
        BodyParams(**{field: value})


@pytest.mark.parametrize("cls, field", [
    (JointParams, "hip_damping"), (JointParams, "knee_stop_stiffness"),
    (GroundParams, "stiffness"), (GroundParams, "damping"),
    (NeuralParams, "tau_hip"), (NeuralParams, "tau_adapt_distal"), (NeuralParams, "beta"),
    (TorqueGains, "ankle_flexor"), (TorqueGains, "hip_extensor"),
])
def test_component_rejects_negative_and_nan(cls, field):
    for value in (-1.0, math.nan):
        with pytest.raises(ValueError, match=f"{cls.__name__}.{field}"):
            cls(**{field: value})


def test_feedback_and_drive_ranges_are_named():
    with pytest.raises(ValueError, match=r"FeedbackGains.a3 .* range \[-100.0, 100.0\]"):
        FeedbackGains(a3=1e3)
    with pytest.raises(ValueError, match="BipedParams.u0"):
        BipedParams(u0=math.nan)
    with pytest.raises(ValueError, match="BipedParams.body"):
        BipedParams(body="heavy")


@pytest.mark.parametrize("dt", [0.0, -1e-4, 3e-4, math.nan, math.inf])
def test_dt_outside_the_stable_bound_is_rejected(dt):
    with pytest.raises(ValueError, match="dt"):
        validate_dt(dt)
    with pytest.raises(ValueError, match="dt"):
        simulate(CORRECTED_1991, duration=0.1, dt=dt)


def test_from_dict_round_trips_and_names_unknown_keys():
    assert BipedParams.from_dict(CORRECTED_1991.to_dict()) == CORRECTED_1991
    with pytest.raises(ValueError, match="speed"):
        BipedParams.from_dict({"speed": 1.0})
    with pytest.raises(ValueError, match="BipedParams.torque"):
        BipedParams.from_dict({"torque": {"ankle": 1.0}})
    with pytest.raises(ValueError, match="params must be one of"):
        preset("fast")


def test_body_total_mass_and_params_round_trip():
    body = BodyParams()
    assert body.total_mass == body.hip_mass + 2 * body.thigh_mass + 2 * body.shank_mass == 70.0
    assert BipedParams.from_dict(NOMINAL.to_dict()) == NOMINAL
    assert BodyParams(hip_mass=np.float32(50.0)).hip_mass == 50.0


@pytest.mark.parametrize("make, field", [
    (lambda: Slope(1.5), "Slope.grade"),
    (lambda: Slope(math.nan), "Slope.grade"),
    (lambda: Hill(up=-0.1), "Hill.up"),
    (lambda: Hill(down=0.1), "Hill.down"),
    (lambda: Sinusoid(wavelength=0.0), "Sinusoid.wavelength"),
    (lambda: Sinusoid(amplitude=-0.1), "Sinusoid.amplitude"),
    (lambda: Irregular(seed=-1), "Irregular.seed"),
    (lambda: Irregular(correlation_length=0.5), "Irregular.correlation_length"),
    (lambda: Composite(()), "Composite.parts"),
    (lambda: Composite((Hill(), Slope(0.1), Slope(0.1))), "Composite.parts"),
])
def test_bad_terrain_is_rejected(make, field):
    with pytest.raises(ValueError, match=field):
        make()


@pytest.mark.parametrize("text", ["slope", "slope:x", "hill:0.1", "sine:8", "irregular:1.5",
                                  "mountain:1", "slope:2.0"])
def test_bad_terrain_text_is_rejected(text):
    with pytest.raises(ValueError, match="terrain|Slope"):
        parse_terrain(text)


def test_terrain_text_builds_the_documented_shapes():
    assert parse_terrain("slope:0.10@5") == Slope(0.10, 5.0)
    assert parse_terrain("hill:0.09,-0.09") == Hill(0.09, -0.09)
    assert parse_terrain("sine:8,0.16") == Sinusoid(8.0, 0.16)
    assert parse_terrain("irregular:7,0.02") == Irregular(7, 0.02)
    both = parse_terrain("slope:0.05+sine:8,0.1")
    assert isinstance(both, Composite)
    x = np.linspace(0, 40, 101)
    np.testing.assert_allclose(both.height(x), Slope(0.05).height(x) + Sinusoid(8, 0.1).height(x),
                               atol=1e-9)


def test_irregular_terrain_is_seeded_smooth_and_slow():
    a, b, c = Irregular(seed=1), Irregular(seed=1), Irregular(seed=2)
    x = np.linspace(0, 100, 5001)
    assert np.array_equal(a.height(x), b.height(x))
    assert not np.array_equal(a.height(x), c.height(x))
    # Slowly varying: the height changes little within a step (0.85 m), and is C1.
    h = a.height(x)
    assert np.max(np.abs(np.diff(h))) < 0.01
    assert np.max(np.abs(np.diff(a.slope(x)))) < 0.02


@pytest.mark.parametrize("kwargs, field", [
    (dict(force_x=math.nan, duration=0.2, start=1.0), "Push.force_x"),
    (dict(force_x=280, duration=0.0, start=1.0), "Push.duration"),
    (dict(force_x=280, duration=0.2, start=-1.0), "Push.start"),
])
def test_bad_push_is_rejected(kwargs, field):
    with pytest.raises(ValueError, match=field):
        Push(**kwargs)


def test_push_text_and_limits():
    assert Push.parse("280:0.2@8.3") == Push(280.0, 0.2, 8.3)
    with pytest.raises(ValueError, match="FX:DUR@T0"):
        Push.parse("280@8")
    batch = BipedBatch(CORRECTED_1991)
    with pytest.raises(ValueError, match="at most 4 pushes"):
        batch.set_pushes(0, [Push(1.0, 0.1, float(t)) for t in range(5)])


def test_drive_inputs_must_be_finite_and_shaped():
    batch = BipedBatch(CORRECTED_1991, n=3)
    before = batch.params.copy()
    with pytest.raises(ValueError, match="u0 must be finite"):
        batch.set_drive(u0=[5.0, math.nan, 5.0])
    with pytest.raises(ValueError, match="extra must broadcast"):
        batch.set_drive(extra=np.zeros((3, 11)))
    with pytest.raises(ValueError, match="feedback must be finite"):
        batch.set_drive(feedback=np.full((3, 8), math.inf))
    assert np.array_equal(before, batch.params), "a rejected input must not change the batch"


def test_simulate_rejects_bad_durations():
    for duration in (0.0, -1.0, math.nan):
        with pytest.raises(ValueError, match="duration"):
            simulate(CORRECTED_1991, duration=duration)
    with pytest.raises(ValueError, match="record_interval"):
        simulate(CORRECTED_1991, duration=1.0, record_interval=0.0)


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=-100.0, max_value=100.0, allow_nan=False))
def test_polynomial_sincos_matches_libm(x):
    s, c = sincos(x)
    assert abs(s - math.sin(x)) <= 2e-16 * max(1.0, abs(x))
    assert abs(c - math.cos(x)) <= 2e-16 * max(1.0, abs(x))



@pytest.mark.parametrize("i", [-1, 3, 7, 1.0, "1", True])
@pytest.mark.parametrize("method", ["set_terrain", "set_pushes", "set_params"])
def test_batch_biped_indices_are_integers_in_range(method, i):
    batch = BipedBatch(CORRECTED_1991, n=3)
    before = batch.params.copy()
    arg = {"set_terrain": Slope(0.1), "set_pushes": [], "set_params": CORRECTED_1991}[method]
    with pytest.raises(ValueError, match=r"^i (must|=|is)"):
        getattr(batch, method)(i, arg)
    assert np.array_equal(before, batch.params), "padding lane 7 (i = -1) must stay untouched"


def test_batch_step_counts_are_integers_and_params_match_n():
    batch = BipedBatch(CORRECTED_1991, n=3)
    for n_steps in ("3", 1.5, None):
        with pytest.raises(ValueError, match="n_steps"):
            batch.step(n_steps)
    with pytest.raises(ValueError, match="params"):
        BipedBatch([CORRECTED_1991, CORRECTED_1991], n=3)
    batch.step(np.int64(2))


def test_character_mass_scale_starts_where_the_envs_dt_walks_the_lighter_body() -> None:
    """mass x 0.6 at dt = 2e-4 falls within 0.03 s where dt = 1e-4 walks it (a numerical
    fall, not the body's), so it is refused, naming the range; the lightest allowed body,
    x 0.65, walks at the envs' dt as it does at half of it."""
    import warnings

    from taga_envs.model.group import CHARACTER_RANGES, character_params
    from taga_envs.model.simulate import simulate

    with pytest.raises(ValueError, match=r"mass_scale.*0\.6"):
        character_params(NOMINAL, {"mass_scale": 0.6})
    light = character_params(NOMINAL, {"mass_scale": CHARACTER_RANGES["mass_scale"][0]})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        runs = [simulate(light, duration=3.0, dt=dt) for dt in (2e-4, 1e-4)]
    assert not any(r.fell or r.diverged for r in runs)
    assert abs(runs[0].hip_x[-1] - runs[1].hip_x[-1]) < 0.05
