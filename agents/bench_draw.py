"""Benchmark suites drawn from a declared family, reproducibly from a seed.

A bench config's ``draw:`` block (:class:`DrawConfig`) declares a family of conditions:
how many slopes, hills, sinusoids, composites, irregular grounds, pushes, pair mismatches
and start phases, and the range each value is drawn from. :func:`draw_suite` turns it and
a seed into a plain bench suite (the ``biped:`` / ``pair:`` mappings of ``BenchConfig``),
and :func:`suite_yaml` writes that as YAML that ``taga-envs bench --config`` reads.

Reproducible on any machine: every value is an integer drawn with
``numpy.random.default_rng([seed, stream])`` times a fixed step (``STEPS``: 0.01 for a
grade, 10 N for a force, ...), rounded to 6 decimals, so the YAML bytes depend on the
seed and the draw alone. Each family of values has its own ``stream`` (``STREAMS``): a
draw that changes how many slopes it takes leaves its pushes and mismatches as they were.

``DEFAULT_DRAW`` is the family of the one-off suites the models were judged on after
they were chosen (126 biped runs and 56 pair runs per contender); ``configs/bench/``
holds example draws (``drawn.yaml``, the anti-phase and the short-leg pair families).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import yaml

from taga_envs.config import (
    Config,
    ConfigError,
    Nested,
    Number,
    check_mapping,
    custom,
    draw_range,
    integer,
    listof,
    nested,
    number,
    optional,
    show,
)
from taga_envs.model.group import CHARACTER_RANGES
from taga_envs.model.params import NOMINAL_STRIDE_PERIOD

SEED_LIMIT = 10_000
"""Episode seeds, irregular-ground seeds: drawn from ``[0, SEED_LIMIT)``."""
MAX_COUNT = 1000
"""Most values of one kind a draw may ask for."""
DRAW_SEED_MAX = 2**32 - 1
"""Largest draw seed (``numpy.random.default_rng`` takes any non-negative int; this keeps it typable)."""
STEPS: dict[str, float] = {
    "grade": 0.01,  # slopes, hill grades (rise / run)
    "length": 0.5,  # m: terrain starts, hill climbs
    "wavelength": 0.1,  # m
    "amplitude": 0.005,  # m
    "roughness": 0.001,  # m
    "force": 10.0,  # N
    "phase": 0.01,  # stride fraction (push phases)
    "time": 0.5,  # s: push start
    "push_duration": 0.01,  # s
    "u0_offset": 0.01,
    "leg_scale": 0.001,
    "mass_scale": 0.001,
}
"""The grid each kind of value is drawn on."""
STREAMS = ("biped.seeds", "biped.slopes", "biped.hills", "biped.sines", "biped.composites",
           "biped.irregular", "biped.pushes.forward", "biped.pushes.backward", "biped.pushes.phases",
           "biped.pushes.timing", "pair.seeds", "pair.mismatches", "pair.phase_offsets")
"""One random stream per family: ``default_rng([seed, STREAMS.index(name)])`` (append, never reorder)."""
COMPOSITE_KINDS = (("slope", "sine"), ("slope", "irregular"), ("hill", "irregular"), ("hill", "sine"))
"""The composites drawn in turn: a slope or a hill, with a sinusoid or irregular ground on it."""


# --- checks -----------------------------------------------------------------------------------


def _span_check(low: float, high: float) -> Callable[[Any], tuple[float, float]]:
    def check(value: Any) -> tuple[float, float]:
        lo, hi, _ = draw_range(value, Number(low, high))
        return lo, hi

    return check


def span(low: float, high: float, *, default: tuple[float, float], doc: str = "") -> Any:
    """A field ``[low, high]`` (or one number: that value always) within ``[low, high]``."""
    return custom(_span_check(low, high), default=default,
                  text=f"[low, high] within [{low:g}, {high:g}], or one number", doc=doc)


def grid(bounds: tuple[float, float], step: float) -> np.ndarray:
    """The integers ``k`` with ``k * step`` in ``bounds`` (ends included, to a 1e-9 slack)."""
    lo = math.ceil(bounds[0] / step - 1e-9)
    hi = math.floor(bounds[1] / step + 1e-9)
    return np.arange(lo, hi + 1, dtype=np.int64)


def _value(k: Any, step: float) -> float:
    return round(float(int(k) * step), 6)


def _need(path: str, bounds: tuple[float, float], step: float, count: int = 1,
          count_key: str | None = None) -> None:
    """Refuse a range that holds fewer than ``count`` values of its grid (the error names the
    range and ``count_key``, the key that asks for ``count`` values)."""
    n = len(grid(bounds, step))
    if count > 0 and n < count:
        what = "no value" if n == 0 else f"only {n} values"
        asked = f"{count_key} = {count} distinct asked for" if count_key else f"{count} distinct asked for"
        raise ConfigError(path, f"[{bounds[0]:g}, {bounds[1]:g}] holds {what} on the {step:g} grid; {asked}")


# --- the draw's config ------------------------------------------------------------------------


@dataclass(frozen=True)
class SlopeDraw(Config):
    """``count`` distinct grades from ``grade``, all starting at ``start``."""

    count: int = integer(0, MAX_COUNT, default=7)
    grade: tuple[float, float] = span(-0.5, 0.5, default=(-0.21, 0.21), doc="rise / run")
    start: float = number(0.0, 100.0, default=3.0, doc="m")

    def _check_together(self) -> None:
        _need("grade", self.grade, STEPS["grade"], self.count, "count")


@dataclass(frozen=True)
class HillDraw(Config):
    """``hill:UP,DOWN,UP_LENGTH@START`` terrains."""

    count: int = integer(0, MAX_COUNT, default=2)
    up: tuple[float, float] = span(0.01, 0.5, default=(0.04, 0.13), doc="grade of the climb")
    down: tuple[float, float] = span(-0.5, -0.01, default=(-0.15, -0.04), doc="grade of the descent")
    up_length: tuple[float, float] = span(1.0, 50.0, default=(2.5, 6.0), doc="m")
    start: tuple[float, float] = span(0.0, 100.0, default=(2.0, 5.0), doc="m")

    def _check_together(self) -> None:
        for key in ("up", "down"):
            _need(key, getattr(self, key), STEPS["grade"])
        for key in ("up_length", "start"):
            _need(key, getattr(self, key), STEPS["length"])


@dataclass(frozen=True)
class SineDraw(Config):
    """``sine:WAVELENGTH,AMPLITUDE`` terrains; the amplitude is drawn below
    ``max_grade * wavelength / (2 pi)``, so that no sinusoid is steeper than ``max_grade``."""

    count: int = integer(0, MAX_COUNT, default=4)
    wavelength: tuple[float, float] = span(0.5, 100.0, default=(2.2, 16.0), doc="m")
    amplitude: tuple[float, float] = span(0.0, 2.0, default=(0.025, 0.2), doc="m")
    max_grade: float = number(0.0, 1.0, low_open=True, default=0.13, doc="steepest 2 pi A / wavelength")

    def _check_together(self) -> None:
        _need("wavelength", self.wavelength, STEPS["wavelength"])
        _check_sine("", self.wavelength, self.amplitude, self.max_grade)


def _check_sine(prefix: str, wavelength: tuple[float, float], amplitude: tuple[float, float],
                max_grade: float) -> None:
    """Even the shortest wavelength must take the smallest amplitude within ``max_grade``."""
    cap = max_grade * wavelength[0] / (2.0 * math.pi)
    if len(grid((amplitude[0], min(amplitude[1], cap)), STEPS["amplitude"])) == 0:
        raise ConfigError(f"{prefix}amplitude", f"low end {amplitude[0]:g} m is steeper than "
                          f"{prefix}max_grade = {max_grade:g} allows at the wavelength {wavelength[0]:g} m "
                          f"(at most {cap:.4f} m)")


@dataclass(frozen=True)
class CompositeDraw(Config):
    """Composites, ``COMPOSITE_KINDS`` in turn: a slope (``grade``, either sign) or a hill
    (the ``hills`` ranges) from ``start``, with a sinusoid (``wavelength``, ``amplitude``
    below ``max_grade``) or irregular ground (``roughness``, a drawn seed) on it."""

    count: int = integer(0, MAX_COUNT, default=4)
    grade: tuple[float, float] = span(0.0, 0.5, default=(0.04, 0.17), doc="|rise / run|, sign drawn")
    start: tuple[float, float] = span(0.0, 100.0, default=(1.0, 5.0), doc="m")
    wavelength: tuple[float, float] = span(0.5, 100.0, default=(4.0, 11.0), doc="m")
    amplitude: tuple[float, float] = span(0.0, 2.0, default=(0.03, 0.1), doc="m")
    max_grade: float = number(0.0, 1.0, low_open=True, default=0.08, doc="steepest 2 pi A / wavelength")
    roughness: tuple[float, float] = span(0.0, 1.0, default=(0.015, 0.04), doc="m")

    def _check_together(self) -> None:
        for key, step in (("grade", "grade"), ("start", "length"), ("wavelength", "wavelength"),
                          ("roughness", "roughness")):
            _need(key, getattr(self, key), STEPS[step])
        _check_sine("", self.wavelength, self.amplitude, self.max_grade)


@dataclass(frozen=True)
class IrregularDraw(Config):
    """``count`` distinct irregular-ground seeds, one ``roughness`` for all of them."""

    count: int = integer(0, MAX_COUNT, default=6)
    roughness: tuple[float, float] = span(0.0, 1.0, default=(0.05, 0.06), doc="m")

    def _check_together(self) -> None:
        _need("roughness", self.roughness, STEPS["roughness"])


@dataclass(frozen=True)
class PushDraw(Config):
    """Pushes on flat ground: forward and backward forces x ``phases`` distinct stride
    phases; one ``start`` and one ``duration`` for all of them."""

    forward_count: int = integer(0, MAX_COUNT, default=4)
    forward: tuple[float, float] = span(0.0, 5000.0, default=(190.0, 450.0), doc="N")
    backward_count: int = integer(0, MAX_COUNT, default=4)
    backward: tuple[float, float] = span(-5000.0, 0.0, default=(-360.0, -150.0), doc="N")
    phases: int = integer(0, MAX_COUNT, default=5, doc="how many phases, drawn from [0, 1)")
    start: tuple[float, float] = span(0.0, 600.0, default=(5.0, 9.0), doc="s")
    duration: tuple[float, float] = span(0.01, 5.0, default=(0.2, 0.2), doc="s")

    def _check_together(self) -> None:
        _need("forward", self.forward, STEPS["force"], self.forward_count, "forward_count")
        _need("backward", self.backward, STEPS["force"], self.backward_count, "backward_count")
        _need("phases", (0.0, 1.0 - STEPS["phase"]), STEPS["phase"], self.phases, "phases")
        _need("start", self.start, STEPS["time"])
        _need("duration", self.duration, STEPS["push_duration"])

    @property
    def any(self) -> bool:
        """Whether this draws any push."""
        return self.phases > 0 and self.forward_count + self.backward_count > 0


def _null_or(cls: type) -> Any:
    return custom(lambda v: None if v is None else Nested(cls)(v), default=cls,
                  text=f"a mapping of {cls.__name__} settings or null")


@dataclass(frozen=True)
class BipedDraw(Config):
    """The biped suite's draw (``null`` for a family: none of it)."""

    duration: float = number(0.1, 600.0, default=20.0, doc="s per run")
    seeds: int = integer(1, MAX_COUNT, default=2, doc="how many episode seeds")
    init_noise: float = number(0.0, 0.2, default=0.01, doc="rad")
    slopes: SlopeDraw | None = _null_or(SlopeDraw)
    hills: HillDraw | None = _null_or(HillDraw)
    sines: SineDraw | None = _null_or(SineDraw)
    composites: CompositeDraw | None = _null_or(CompositeDraw)
    irregular: IrregularDraw | None = _null_or(IrregularDraw)
    pushes: PushDraw | None = _null_or(PushDraw)

    def _check_together(self) -> None:
        counts = [getattr(self, k).count for k in ("slopes", "hills", "sines", "composites", "irregular")
                  if getattr(self, k) is not None]
        if not any(counts) and not (self.pushes is not None and self.pushes.any):
            raise ConfigError("", "draws no condition (give a count > 0, or biped: null)")
        if self.composites is not None and self.composites.count and self.hills is None:
            raise ConfigError("composites", "hill composites take the hills ranges: hills may not be null")
        if self.pushes is not None and self.pushes.any:
            last = self.pushes.start[1] + NOMINAL_STRIDE_PERIOD  # the latest push starts before this
            if last >= self.duration:
                raise ConfigError("pushes.start", f"a push may start at up to {last:.3f} s (start "
                                  f"{self.pushes.start[1]:g} s + one stride), not before the "
                                  f"duration = {self.duration:g} s")


def _kind(value: Any) -> dict[str, tuple[float, float]]:
    """A mismatch kind: ``character`` keys -> the range each is drawn from."""
    check_mapping(value)
    if not value:
        raise ConfigError("", f"must name at least one of {', '.join(CHARACTER_RANGES)}")
    out = {}
    for key, bounds in value.items():
        if key not in CHARACTER_RANGES:
            raise ConfigError(str(key), f"unknown character key (allowed: {', '.join(CHARACTER_RANGES)})")
        try:
            out[key] = _span_check(*CHARACTER_RANGES[key])(bounds)
            _need("", out[key], STEPS[key])
        except ConfigError as err:
            raise err.under(key) from None
    return out


FRESH_KINDS = ({"u0_offset": (-0.35, 0.35)}, {"leg_scale": (0.95, 1.06)}, {"mass_scale": (0.90, 1.12)},
               {"leg_scale": (0.97, 1.03), "mass_scale": (0.95, 1.05)})
"""The pair mismatch kinds of ``DEFAULT_DRAW``: u0 alone, leg alone, mass alone, leg with mass."""


@dataclass(frozen=True)
class PhaseDraw(Config):
    """Start phases (``phase_offset``, cycles): the ``fixed`` ones, then ``count`` distinct
    others of |offset| in ``magnitude`` on a grid of ``step``, sign drawn."""

    fixed: tuple[float, ...] = listof(number(-1.0, 1.0), default=(0.5,), doc="anti-phase: 0.5 / -0.5")
    count: int = integer(0, MAX_COUNT, default=3)
    magnitude: tuple[float, float] = span(0.0, 1.0, default=(0.05, 0.45), doc="cycles")
    step: float = number(0.001, 0.5, default=0.05, doc="cycles")

    def _check_together(self) -> None:
        if len(set(self.fixed)) < len(self.fixed):
            raise ConfigError("fixed", f"starts must be distinct, got {list(self.fixed)}")
        if not self.fixed and not self.count:
            raise ConfigError("count", "draws no start phase (give fixed starts or a count > 0)")
        free = len(_phase_grid(self))
        if self.count > free:
            raise ConfigError("count", f"{self.count} distinct starts asked for; |offset| in "
                              f"[{self.magnitude[0]:g}, {self.magnitude[1]:g}] on the {self.step:g} grid "
                              f"holds {free} besides the fixed ones")


def _phase_grid(p: PhaseDraw) -> list[float]:
    """The starts ``p`` may draw: +-|offset| on its grid, the fixed ones left out, ascending."""
    mags = [_value(k, p.step) for k in grid(p.magnitude, p.step)]
    values = sorted({sign * m + 0.0 for m in mags for sign in (1.0, -1.0)})  # + 0.0: no -0.0
    return [v for v in values if v not in p.fixed]


@dataclass(frozen=True)
class PairDraw(Config):
    """The pair suite's draw: ``mismatches`` of biped_1's character, the ``kinds`` in turn,
    x the start phases x ``seeds`` episode seeds."""

    duration: float = number(0.1, 600.0, default=40.0, doc="s per run")
    seeds: int = integer(1, MAX_COUNT, default=1, doc="how many episode seeds")
    tol: float = number(0.0, 1.0, low_open=True, default=0.05, doc="cycles")
    mismatches: int = integer(1, MAX_COUNT, default=14, doc="how many")
    kinds: tuple[dict[str, tuple[float, float]], ...] = listof(_kind, default=FRESH_KINDS, min_len=1)
    phase_offsets: PhaseDraw = nested(PhaseDraw)


@dataclass(frozen=True)
class DrawConfig(Config):
    """A bench config's ``draw:`` block. ``seed`` (null: a fresh one, reported) is the
    draw's; ``biped`` / ``pair``: ``null`` draws no such suite."""

    seed: int | None = optional(integer(0, DRAW_SEED_MAX))
    biped: BipedDraw | None = _null_or(BipedDraw)
    pair: PairDraw | None = _null_or(PairDraw)

    def _check_together(self) -> None:
        if self.biped is None and self.pair is None:
            raise ConfigError("", "biped and pair are both null: nothing to draw")


DEFAULT_DRAW = DrawConfig()
"""The family of the one-off suites: 7 slopes of -21 to +21 %, 2 hills, 4 sinusoids, 4
composites, 6 irregular grounds (5-6 cm), 4 forward (190-450 N) and 4 backward (150-360 N)
pushes at 5 phases, 2 seeds (126 runs); 14 mismatches (u0 +-0.35, leg x 0.95-1.06, mass x
0.90-1.12, leg x 0.97-1.03 with mass x 0.95-1.05, in turn) from anti-phase and 3 other
starts of |offset| 0.05-0.45 (56 runs)."""


# --- drawing ----------------------------------------------------------------------------------


def _rng(seed: int, stream: str) -> np.random.Generator:
    return np.random.default_rng([seed, STREAMS.index(stream)])


def _one(rng: np.random.Generator, bounds: tuple[float, float], step: float) -> float:
    ks = grid(bounds, step)
    return _value(ks[int(rng.integers(len(ks)))], step)


def _distinct(rng: np.random.Generator, bounds: tuple[float, float], step: float, count: int) -> list[float]:
    """``count`` distinct values of the grid, in the order drawn."""
    ks = grid(bounds, step)
    return [_value(k, step) for k in rng.choice(ks, size=count, replace=False)] if count else []


def _seeds(rng: np.random.Generator, count: int) -> list[int]:
    return [int(s) for s in rng.choice(SEED_LIMIT, size=count, replace=False)] if count else []


def _unique(draw_one: Callable[[], str], count: int, what: str) -> list[str]:
    """``count`` distinct terrain specs from ``draw_one`` (a repeat is drawn again)."""
    out: list[str] = []
    for _ in range(100 * count + 100):
        if len(out) == count:
            return out
        spec = draw_one()
        if spec not in out:
            out.append(spec)
    raise ValueError(f"draw: {what}: could not draw {count} distinct terrains (widen the ranges)")


def _num(x: float) -> str:
    """A number in a terrain spec: the shortest text (``4`` for 4.0, ``0.05``)."""
    return f"{x:g}" if float(x).is_integer() else repr(float(x))


def _hill(rng: np.random.Generator, h: HillDraw, start: tuple[float, float]) -> str:
    up, down = _one(rng, h.up, STEPS["grade"]), _one(rng, h.down, STEPS["grade"])
    climb, at = _one(rng, h.up_length, STEPS["length"]), _one(rng, start, STEPS["length"])
    return f"hill:{_num(up)},{_num(down)},{_num(climb)}@{_num(at)}"


def _sine(rng: np.random.Generator, wavelength: tuple[float, float], amplitude: tuple[float, float],
          max_grade: float) -> str:
    lam = _one(rng, wavelength, STEPS["wavelength"])
    cap = max_grade * lam / (2.0 * math.pi)
    amp = _one(rng, (amplitude[0], min(amplitude[1], cap)), STEPS["amplitude"])
    return f"sine:{_num(lam)},{_num(amp)}"


def _composite(rng: np.random.Generator, c: CompositeDraw, h: HillDraw, i: int) -> str:
    """Composite ``i``: kind ``COMPOSITE_KINDS[i % 4]``."""
    base, over = COMPOSITE_KINDS[i % len(COMPOSITE_KINDS)]
    if base == "slope":
        grade = _one(rng, c.grade, STEPS["grade"]) * (1.0 if rng.integers(2) else -1.0) + 0.0
        first = f"slope:{_num(grade)}@{_num(_one(rng, c.start, STEPS['length']))}"
    else:
        first = _hill(rng, h, c.start)
    if over == "sine":
        second = _sine(rng, c.wavelength, c.amplitude, c.max_grade)
    else:
        rough = _one(rng, c.roughness, STEPS["roughness"])
        second = f"irregular:{int(rng.integers(SEED_LIMIT))},{_num(rough)}"
    return f"{first}+{second}"


def draw_biped(d: BipedDraw, seed: int) -> dict[str, Any]:
    """A ``BipedSuite`` mapping drawn from ``d`` with the draw ``seed``."""
    seeds = sorted(_seeds(_rng(seed, "biped.seeds"), d.seeds))
    suite: dict[str, Any] = {"duration": d.duration, "seeds": seeds, "init_noise": d.init_noise}
    s = d.slopes
    grades = _distinct(_rng(seed, "biped.slopes"), s.grade, STEPS["grade"], s.count) if s else []
    suite["slopes"] = sorted(grades)
    suite["slope_start"] = s.start if s else 3.0
    terrains: list[str] = []
    if d.hills is not None and d.hills.count:
        rng = _rng(seed, "biped.hills")
        terrains += _unique(lambda: _hill(rng, d.hills, d.hills.start), d.hills.count, "hills")
    if d.sines is not None and d.sines.count:
        rng, w = _rng(seed, "biped.sines"), d.sines
        terrains += _unique(lambda: _sine(rng, w.wavelength, w.amplitude, w.max_grade), w.count, "sines")
    if d.composites is not None and d.composites.count and d.hills is not None:  # hills: checked
        rng, c, hills = _rng(seed, "biped.composites"), d.composites, d.hills
        kinds = iter(range(10**9))  # the kinds in turn, a repeat drawn as the next kind
        terrains += _unique(lambda: _composite(rng, c, hills, next(kinds)), c.count, "composites")
    suite["terrains"] = terrains
    irr = d.irregular
    rng = _rng(seed, "biped.irregular")
    suite["irregular_seeds"] = sorted(_seeds(rng, irr.count)) if irr else []
    suite["irregular_roughness"] = _one(rng, irr.roughness, STEPS["roughness"]) if irr else 0.05
    p = d.pushes
    if p is None or not p.any:
        suite["pushes"] = None
    else:
        step = STEPS["force"]
        forward = _distinct(_rng(seed, "biped.pushes.forward"), p.forward, step, p.forward_count)
        backward = _distinct(_rng(seed, "biped.pushes.backward"), p.backward, step, p.backward_count)
        phases = _distinct(_rng(seed, "biped.pushes.phases"), (0.0, 1.0 - STEPS["phase"]), STEPS["phase"],
                           p.phases)
        timing = _rng(seed, "biped.pushes.timing")
        suite["pushes"] = {"forces": sorted(backward + forward), "phases": sorted(phases),
                           "start": _one(timing, p.start, STEPS["time"]),
                           "duration": _one(timing, p.duration, STEPS["push_duration"])}
    return suite


def _mismatch(rng: np.random.Generator, kind: Mapping[str, tuple[float, float]]) -> dict[str, float]:
    return {key: _one(rng, bounds, STEPS[key]) for key, bounds in kind.items()}


def draw_pair(d: PairDraw, seed: int) -> dict[str, Any]:
    """A ``PairSuite`` mapping drawn from ``d`` with the draw ``seed``."""
    rng = _rng(seed, "pair.mismatches")
    mismatches: list[dict[str, float]] = []
    for _ in range(100 * d.mismatches + 100):  # a repeat is drawn again
        m = _mismatch(rng, d.kinds[len(mismatches) % len(d.kinds)])
        if m not in mismatches:
            mismatches.append(m)
        if len(mismatches) == d.mismatches:
            break
    else:
        raise ValueError(f"draw: pair.mismatches: could not draw {d.mismatches} distinct mismatches "
                         "(widen the kinds' ranges)")
    p = d.phase_offsets
    free = _phase_grid(p)
    drawn = [free[int(i)] for i in _rng(seed, "pair.phase_offsets").choice(len(free), size=p.count,
                                                                            replace=False)] if p.count else []
    return {"duration": d.duration, "seeds": sorted(_seeds(_rng(seed, "pair.seeds"), d.seeds)), "tol": d.tol,
            "mismatches": mismatches, "phase_offsets": [*p.fixed, *drawn]}


def draw_suite(draw: DrawConfig, seed: int, name: str) -> dict[str, Any]:
    """The bench suite (``name``, ``biped``, ``pair``; plain data) that ``draw`` gives with ``seed``."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed <= DRAW_SEED_MAX:
        raise ValueError(f"draw seed must be an integer in [0, {DRAW_SEED_MAX}], got {show(seed)}")
    seed = int(seed)
    return {"name": name,
            "biped": None if draw.biped is None else draw_biped(draw.biped, seed),
            "pair": None if draw.pair is None else draw_pair(draw.pair, seed)}


def fresh_seed() -> int:
    """A new draw seed (in ``[0, 10**6)``, short to type), from the operating system's entropy."""
    return int(np.random.SeedSequence().entropy % 10**6)


class _SuiteDumper(yaml.SafeDumper):
    """Lists of numbers and the mappings in a list (mismatches) inline, the rest as blocks."""

    def represent_sequence(self, tag: str, sequence: Any, flow_style: Any = None) -> yaml.Node:
        flat = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in sequence)
        return super().represent_sequence(tag, sequence, flow_style=flat)

    def represent_mapping(self, tag: str, mapping: Any, flow_style: Any = None) -> yaml.Node:
        flat = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in mapping.values())
        return super().represent_mapping(tag, mapping, flow_style=flat and bool(mapping))


def suite_yaml(suite: Mapping[str, Any], header: Sequence[str]) -> str:
    """``suite`` as bench YAML under ``header``'s comment lines: block mappings, one terrain
    a line, lists of numbers and each mismatch inline."""
    body = yaml.dump(dict(suite), Dumper=_SuiteDumper, sort_keys=False, width=100, allow_unicode=False)
    return "".join(f"# {line}\n" if line else "#\n" for line in header) + body
