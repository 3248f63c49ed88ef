"""Terrain profiles y = height(x) for the ground model.

Every terrain compiles to one ``TerrainSpec`` that the kernel evaluates per ankle at
every derivative call:

    height(x) = h0 + s0 x + sum_k ds_k max(0, x - x_k) + table(x)

the first part an exact continuous piecewise-linear profile (flat, slopes, hills), the
table a sampled profile with linear interpolation (sinusoid, irregular), held constant
beyond its ends. Composites add their parts. Heights in m, x in m, grades as fractions
(0.10 = +10 %, uphill in +x).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .layout import N_RAMP

DEFAULT_START = 3.0
"""x (m) where a feature begins unless told otherwise: a few steps of flat run-up."""
TABLE_DX = 0.01
"""Sample spacing (m) of tabulated profiles; linear interpolation error < 2e-6 m on
the seed's 8 m / 16 cm sinusoid."""
DEFAULT_EXTENT = 200.0
"""Length (m) of tabulated profiles past their start."""


@dataclass(frozen=True, eq=False)
class TerrainSpec:
    """Kernel form of a terrain (see module docstring)."""

    h0: float
    s0: float
    ramp_x: tuple[float, ...]
    ramp_ds: tuple[float, ...]
    table_x0: float = 0.0
    table_dx: float = 1.0
    table: np.ndarray | None = None  # read-only heights (m) every table_dx from table_x0

    def table_array(self) -> np.ndarray:
        if self.table is None:
            return np.zeros(2)
        return self.table


def _check_number(cls: str, name: str, value: float, low: float, high: float) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise ValueError(f"{cls}.{name} must be a finite number, got {value!r}")
    if not low <= value <= high:
        raise ValueError(f"{cls}.{name} = {value!r} is outside the allowed range [{low}, {high}]")
    return float(value)


class Terrain:
    """Base class: a terrain knows its kernel spec and evaluates itself in numpy.

    Subclasses are frozen dataclasses implementing ``_build_spec``; ``spec()`` caches
    the result (sampled tables take milliseconds to build)."""

    def _build_spec(self) -> TerrainSpec:
        raise NotImplementedError

    def spec(self) -> TerrainSpec:
        return _cached_spec(self)

    def height(self, x: np.ndarray | float) -> np.ndarray:
        """Terrain height (m) at ``x`` (m), same formula as the kernel."""
        return _evaluate(self.spec(), np.asarray(x, dtype=np.float64))[0]

    def slope(self, x: np.ndarray | float) -> np.ndarray:
        """dy/dx at ``x``."""
        return _evaluate(self.spec(), np.asarray(x, dtype=np.float64))[1]


@functools.lru_cache(maxsize=512)
def _cached_spec(terrain: Terrain) -> TerrainSpec:
    return terrain._build_spec()


def _evaluate(spec: TerrainSpec, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    height = spec.h0 + spec.s0 * x
    slope = np.full_like(x, spec.s0)
    for xk, ds in zip(spec.ramp_x, spec.ramp_ds, strict=True):
        height = height + ds * np.maximum(x - xk, 0.0)
        slope = slope + ds * (x > xk)
    if spec.table is not None:
        table = spec.table_array()
        top = len(table) - 1.0
        raw = (x - spec.table_x0) / spec.table_dx
        s = np.clip(raw, 0.0, top)
        i = np.minimum(np.floor(s), top - 1.0)
        f = s - i
        idx = i.astype(np.int64)
        h0, h1 = table[idx], table[idx + 1]
        height = height + h0 + f * (h1 - h0)
        slope = slope + (h1 - h0) / spec.table_dx * ((raw > 0) & (raw < top))
    return height, slope


@dataclass(frozen=True)
class Flat(Terrain):
    """Level ground at ``height`` (m)."""

    height_m: float = 0.0

    def __post_init__(self) -> None:
        _check_number("Flat", "height_m", self.height_m, -100.0, 100.0)

    def _build_spec(self) -> TerrainSpec:
        return TerrainSpec(self.height_m, 0.0, (), ())


@dataclass(frozen=True)
class Slope(Terrain):
    """Flat up to ``start`` (m), then a constant ``grade`` (0.10 = +10 %)."""

    grade: float
    start: float = DEFAULT_START

    def __post_init__(self) -> None:
        _check_number("Slope", "grade", self.grade, -1.0, 1.0)
        _check_number("Slope", "start", self.start, -1e4, 1e4)

    def _build_spec(self) -> TerrainSpec:
        return TerrainSpec(0.0, 0.0, (self.start,), (self.grade,))


@dataclass(frozen=True)
class Hill(Terrain):
    """Flat, then ``up`` grade over ``up_length`` m, then ``down`` grade (negative)
    until the ground is back at its starting level, then flat (the seed's Fig. 5C)."""

    up: float = 0.09
    down: float = -0.09
    start: float = DEFAULT_START
    up_length: float = 6.0

    def __post_init__(self) -> None:
        _check_number("Hill", "up", self.up, 1e-6, 1.0)
        _check_number("Hill", "down", self.down, -1.0, -1e-6)
        _check_number("Hill", "start", self.start, -1e4, 1e4)
        _check_number("Hill", "up_length", self.up_length, 1e-3, 1e4)

    def _build_spec(self) -> TerrainSpec:
        top = self.start + self.up_length
        down_length = self.up * self.up_length / -self.down
        end = top + down_length
        return TerrainSpec(0.0, 0.0, (self.start, top, end),
                           (self.up, self.down - self.up, -self.down))


def _table_spec(x0: float, values: np.ndarray) -> TerrainSpec:
    table = np.ascontiguousarray(values, dtype=np.float64)
    table.flags.writeable = False
    return TerrainSpec(0.0, 0.0, (), (), x0, TABLE_DX, table)


@dataclass(frozen=True)
class Sinusoid(Terrain):
    """Flat, then ``amplitude`` sin(2 pi (x - start) / ``wavelength``) from ``start``."""

    wavelength: float = 8.0
    amplitude: float = 0.16
    start: float = DEFAULT_START
    extent: float = DEFAULT_EXTENT

    def __post_init__(self) -> None:
        _check_number("Sinusoid", "wavelength", self.wavelength, 0.05, 1e4)
        _check_number("Sinusoid", "amplitude", self.amplitude, 0.0, 5.0)
        _check_number("Sinusoid", "start", self.start, -1e4, 1e4)
        _check_number("Sinusoid", "extent", self.extent, 1.0, 2000.0)

    def _build_spec(self) -> TerrainSpec:
        waves = math.ceil(self.extent / self.wavelength)
        n = int(round(waves * self.wavelength / TABLE_DX)) + 1
        x = np.arange(n) * TABLE_DX
        return _table_spec(self.start, self.amplitude * np.sin(2.0 * np.pi * x / self.wavelength))


@dataclass(frozen=True)
class Irregular(Terrain):
    """Seeded smooth random ground from ``start``: knots every ``correlation_length`` m
    with N(0, ``roughness``^2) heights (the first one 0), joined by smoothstep so the
    ground is C1. The correlation length must exceed a step (about 0.85 m)."""

    seed: int = 0
    roughness: float = 0.05
    correlation_length: float = 2.0
    start: float = DEFAULT_START
    extent: float = DEFAULT_EXTENT

    def __post_init__(self) -> None:
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool) or self.seed < 0:
            raise ValueError(f"Irregular.seed must be a non-negative integer, got {self.seed!r}")
        _check_number("Irregular", "roughness", self.roughness, 0.0, 1.0)
        _check_number("Irregular", "correlation_length", self.correlation_length, 1.0, 100.0)
        _check_number("Irregular", "start", self.start, -1e4, 1e4)
        _check_number("Irregular", "extent", self.extent, 1.0, 2000.0)

    def _build_spec(self) -> TerrainSpec:
        n_knots = int(math.ceil(self.extent / self.correlation_length)) + 1
        rng = np.random.Generator(np.random.PCG64(int(self.seed)))
        knots = rng.normal(0.0, self.roughness, n_knots)
        knots[0] = 0.0
        n = int(round((n_knots - 1) * self.correlation_length / TABLE_DX)) + 1
        x = np.arange(n) * TABLE_DX / self.correlation_length
        i = np.minimum(np.floor(x).astype(np.int64), n_knots - 2)
        s = x - i
        smooth = s * s * (3.0 - 2.0 * s)
        return _table_spec(self.start, knots[i] + (knots[i + 1] - knots[i]) * smooth)


@dataclass(frozen=True)
class Composite(Terrain):
    """Sum of the heights of ``parts`` (at most 4 slope changes in all, tables resampled)."""

    parts: tuple[Terrain, ...]

    def __post_init__(self) -> None:
        if not self.parts or not all(isinstance(p, Terrain) for p in self.parts):
            raise ValueError("Composite.parts must be a non-empty tuple of Terrain")
        n_ramps = sum(len(p.spec().ramp_x) for p in self.parts)
        if n_ramps > N_RAMP:
            raise ValueError(f"Composite.parts has {n_ramps} slope changes; the kernel allows {N_RAMP}")

    def _build_spec(self) -> TerrainSpec:
        specs = [p.spec() for p in self.parts]
        h0 = sum(s.h0 for s in specs)
        s0 = sum(s.s0 for s in specs)
        ramp_x = tuple(x for s in specs for x in s.ramp_x)
        ramp_ds = tuple(d for s in specs for d in s.ramp_ds)
        tabled = [s for s in specs if s.table is not None]
        if not tabled:
            return TerrainSpec(h0, s0, ramp_x, ramp_ds)
        x0 = min(s.table_x0 for s in tabled)
        x1 = max(s.table_x0 + (len(s.table) - 1) * s.table_dx for s in tabled)
        grid = x0 + np.arange(int(round((x1 - x0) / TABLE_DX)) + 1) * TABLE_DX
        total = np.zeros_like(grid)
        for s in tabled:
            only = TerrainSpec(0.0, 0.0, (), (), s.table_x0, s.table_dx, s.table)
            total += _evaluate(only, grid)[0]
        return TerrainSpec(h0, s0, ramp_x, ramp_ds, x0, TABLE_DX, _table_spec(x0, total).table)


def parse_terrain(text: str) -> Terrain:
    """Terrain from the CLI syntax of design.md: ``flat``, ``slope:GRADE[@START]``,
    ``hill:UP,DOWN[@START]``, ``sine:WAVELENGTH,AMPLITUDE[@START]``,
    ``irregular:SEED[,ROUGHNESS]``; several joined by ``+`` make a composite."""
    if "+" in text:
        return Composite(tuple(parse_terrain(part) for part in text.split("+")))
    kind, _, rest = text.strip().partition(":")
    body, _, start_text = rest.partition("@")
    try:
        args = [float(a) for a in body.split(",")] if body else []
        start = float(start_text) if start_text else DEFAULT_START
    except ValueError:
        raise ValueError(f"terrain {text!r}: arguments must be numbers") from None

    def need(count: tuple[int, ...]) -> None:
        if len(args) not in count:
            raise ValueError(f"terrain {text!r}: {kind} takes {' or '.join(map(str, count))} argument(s)")

    if kind == "flat":
        need((0,))
        return Flat()
    if kind == "slope":
        need((1,))
        return Slope(args[0], start)
    if kind == "hill":
        need((2,))
        return Hill(args[0], args[1], start)
    if kind == "sine":
        need((2,))
        return Sinusoid(args[0], args[1], start)
    if kind == "irregular":
        need((1, 2))
        if not args[0].is_integer():
            raise ValueError(f"terrain {text!r}: irregular SEED must be an integer")
        rough = args[1] if len(args) > 1 else Irregular.roughness
        return Irregular(int(args[0]), rough, start=start)
    raise ValueError(f"terrain {text!r}: kind must be one of flat, slope, hill, sine, irregular")
