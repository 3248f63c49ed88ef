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

import math
import re
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from ..validation import InputTypeError, integer, real, show
from .layout import N_RAMP

DEFAULT_START = 3.0
"""x (m) where a feature begins unless told otherwise: a few steps of flat run-up."""
TABLE_DX = 0.01
"""Sample spacing (m) of tabulated profiles; linear interpolation error < 2e-6 m on
the seed's 8 m / 16 cm sinusoid."""
DEFAULT_EXTENT = 200.0
"""Length (m) of tabulated profiles past their start."""
SEED_MAX = 2**64 - 1
"""Largest ``Irregular`` seed (the generator takes 64-bit seeds here)."""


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


def _check_number(terrain: Terrain, name: str, low: float, high: float) -> None:
    """Check field ``name`` and store it as a float (numpy scalars accepted, bools refused)."""
    value = real(f"{type(terrain).__name__}.{name}", getattr(terrain, name), low, high)
    object.__setattr__(terrain, name, value)


def _number_text(value: float) -> str:
    """The shortest text that parses back to the same float, without a ``+`` (which joins
    the parts of a composite spec)."""
    return repr(float(value)).replace("e+", "e")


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

    def spec_string(self) -> str:
        """The terrain as a ``parse_terrain`` spec (``"slope:0.1@3.0"``) that parses back
        to an equal terrain; a terrain kind outside this module gives its ``repr``."""
        return repr(self)

    def __str__(self) -> str:
        return self.spec_string()


SPEC_CACHE_BYTES = 16 << 20
"""Memory (bytes) the cache of built terrain specs may hold. The cache bounds its tables'
bytes, not its entries: an irregular terrain's table is 160 kB, so 512 entries (the old
bound) of random rough ground per episode grew the process by 80 MB."""


class _SpecCache:
    """Least-recently-used cache of ``Terrain -> TerrainSpec`` bounded in table bytes."""

    def __init__(self, max_bytes: int) -> None:
        self.max_bytes = max_bytes
        self._specs: OrderedDict[Terrain, tuple[TerrainSpec, int]] = OrderedDict()
        self.nbytes = 0

    def __call__(self, terrain: Terrain) -> TerrainSpec:
        hit = self._specs.get(terrain)
        if hit is not None:
            self._specs.move_to_end(terrain)
            return hit[0]
        spec = terrain._build_spec()
        size = 256 + (spec.table.nbytes if spec.table is not None else 0)
        self._specs[terrain] = (spec, size)
        self.nbytes += size
        while self.nbytes > self.max_bytes and len(self._specs) > 1:
            _, (_, dropped) = self._specs.popitem(last=False)
            self.nbytes -= dropped
        return spec

    def __len__(self) -> int:
        return len(self._specs)


_cached_spec = _SpecCache(SPEC_CACHE_BYTES)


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
        _check_number(self, "height_m", -100.0, 100.0)

    def _build_spec(self) -> TerrainSpec:
        return TerrainSpec(self.height_m, 0.0, (), ())

    def spec_string(self) -> str:
        return "flat" if self.height_m == 0.0 else f"flat:{_number_text(self.height_m)}"


@dataclass(frozen=True)
class Slope(Terrain):
    """Flat up to ``start`` (m), then a constant ``grade`` (0.10 = +10 %)."""

    grade: float
    start: float = DEFAULT_START

    def __post_init__(self) -> None:
        _check_number(self, "grade", -1.0, 1.0)
        _check_number(self, "start", -1e4, 1e4)

    def _build_spec(self) -> TerrainSpec:
        return TerrainSpec(0.0, 0.0, (self.start,), (self.grade,))

    def spec_string(self) -> str:
        return f"slope:{_number_text(self.grade)}@{_number_text(self.start)}"


@dataclass(frozen=True)
class Hill(Terrain):
    """Flat, then ``up`` grade over ``up_length`` m, then ``down`` grade (negative)
    until the ground is back at its starting level, then flat (the seed's Fig. 5C)."""

    up: float = 0.09
    down: float = -0.09
    start: float = DEFAULT_START
    up_length: float = 6.0

    def __post_init__(self) -> None:
        _check_number(self, "up", 1e-6, 1.0)
        _check_number(self, "down", -1.0, -1e-6)
        _check_number(self, "start", -1e4, 1e4)
        _check_number(self, "up_length", 1e-3, 1e4)

    def _build_spec(self) -> TerrainSpec:
        top = self.start + self.up_length
        down_length = self.up * self.up_length / -self.down
        end = top + down_length
        return TerrainSpec(0.0, 0.0, (self.start, top, end),
                           (self.up, self.down - self.up, -self.down))

    def spec_string(self) -> str:
        args = [self.up, self.down] + ([self.up_length] if self.up_length != 6.0 else [])
        return f"hill:{','.join(map(_number_text, args))}@{_number_text(self.start)}"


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
        _check_number(self, "wavelength", 0.05, 1e4)
        _check_number(self, "amplitude", 0.0, 5.0)
        _check_number(self, "start", -1e4, 1e4)
        _check_number(self, "extent", 1.0, 2000.0)

    def _build_spec(self) -> TerrainSpec:
        waves = math.ceil(self.extent / self.wavelength)
        n = int(round(waves * self.wavelength / TABLE_DX)) + 1
        x = np.arange(n) * TABLE_DX
        return _table_spec(self.start, self.amplitude * np.sin(2.0 * np.pi * x / self.wavelength))

    def spec_string(self) -> str:
        args = [self.wavelength, self.amplitude] + ([self.extent] if self.extent != DEFAULT_EXTENT else [])
        return f"sine:{','.join(map(_number_text, args))}@{_number_text(self.start)}"


@dataclass(frozen=True)
class Irregular(Terrain):
    """Seeded smooth random ground from ``start``: knots every ``correlation_length`` m
    with N(0, ``roughness**2``) heights (the first one 0), joined by smoothstep so the
    ground is C1. The correlation length must exceed a step (about 0.85 m)."""

    seed: int = 0
    roughness: float = 0.05
    correlation_length: float = 2.0
    start: float = DEFAULT_START
    extent: float = DEFAULT_EXTENT

    def __post_init__(self) -> None:
        object.__setattr__(self, "seed", integer("Irregular.seed", self.seed, 0, SEED_MAX))
        _check_number(self, "roughness", 0.0, 1.0)
        _check_number(self, "correlation_length", 1.0, 100.0)
        _check_number(self, "start", -1e4, 1e4)
        _check_number(self, "extent", 1.0, 2000.0)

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

    def spec_string(self) -> str:
        args = [self.roughness]
        if self.correlation_length != 2.0 or self.extent != DEFAULT_EXTENT:
            args.append(self.correlation_length)
        if self.extent != DEFAULT_EXTENT:
            args.append(self.extent)
        return f"irregular:{self.seed},{','.join(map(_number_text, args))}@{_number_text(self.start)}"


@dataclass(frozen=True)
class Composite(Terrain):
    """Sum of the heights of ``parts`` (at most 4 slope changes in all, tables resampled)."""

    parts: tuple[Terrain, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.parts, (tuple, list)) or not self.parts \
                or not all(isinstance(p, Terrain) for p in self.parts):
            raise ValueError("Composite.parts must be a non-empty tuple of Terrain")
        object.__setattr__(self, "parts", tuple(self.parts))  # hashable: specs are cached by terrain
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

    def spec_string(self) -> str:
        return "+".join(part.spec_string() for part in self.parts)


_PLUS = re.compile(r"(?<![0-9.][eE])\+")
"""``+`` joins composite parts, except inside an exponent (``1e+2``)."""
TERRAIN_KINDS = ("flat", "slope", "hill", "sine", "irregular")


def parse_terrain(text: str) -> Terrain:
    """Terrain from the CLI syntax of design.md: ``flat[:HEIGHT]``,
    ``slope:GRADE[@START]``, ``hill:UP,DOWN[,UP_LENGTH][@START]``,
    ``sine:WAVELENGTH,AMPLITUDE[,EXTENT][@START]``,
    ``irregular:SEED[,ROUGHNESS[,CORRELATION_LENGTH[,EXTENT]]][@START]``; several joined
    by ``+`` make a composite. Numbers must be finite; ``Terrain.spec_string`` writes
    this syntax back. Raises ``ValueError`` quoting the spec (``InputTypeError`` for a
    non-string)."""
    if not isinstance(text, str):
        raise InputTypeError(f"terrain must be a spec string such as 'slope:0.1@3', got {show(text)}")
    parts = _PLUS.split(text)
    if len(parts) > 1:
        if any(not part.strip() for part in parts):
            raise ValueError(f"terrain {show(text)}: an empty part around '+'")
        return Composite(tuple(_parse_part(part, text) for part in parts))
    return _parse_part(text, text)


def _spec_number(item: str, text: str) -> float:
    try:
        value = float(item)
    except ValueError:
        raise ValueError(f"terrain {show(text)}: arguments must be numbers, got {show(item)}") from None
    if not math.isfinite(value):
        raise ValueError(f"terrain {show(text)}: {show(item)} is not a finite number")
    return value


def _spec_seed(item: str, text: str) -> int:
    try:
        return int(item)
    except ValueError:
        value = _spec_number(item, text)
        if not value.is_integer():
            raise ValueError(f"terrain {show(text)}: irregular SEED must be an integer, "
                             f"got {show(item)}") from None
        return int(value)


def _parse_part(part: str, text: str) -> Terrain:
    """One terrain of a spec (no ``+``); ``text`` is the whole spec, for messages."""
    kind, _, rest = part.strip().partition(":")
    kind = kind.strip()
    body, at, start_text = rest.partition("@")
    if kind not in TERRAIN_KINDS:
        raise ValueError(f"terrain {show(text)}: kind must be one of {', '.join(TERRAIN_KINDS)}, "
                         f"got {show(kind)}")
    items = [item.strip() for item in body.split(",")] if body.strip() else []
    if at and not start_text.strip():
        raise ValueError(f"terrain {show(text)}: nothing after '@' (give START in m, or leave out the '@')")
    if at and kind == "flat":
        raise ValueError(f"terrain {show(text)}: flat takes no @START")
    start = _spec_number(start_text, text) if at else DEFAULT_START
    counts = {"flat": (0, 1), "slope": (1,), "hill": (2, 3), "sine": (2, 3), "irregular": (1, 2, 3, 4)}[kind]
    if len(items) not in counts:
        raise ValueError(f"terrain {show(text)}: {kind} takes {' or '.join(map(str, counts))} argument(s), "
                         f"got {len(items)}")
    if kind == "irregular":
        seed = _spec_seed(items[0], text)
        rest_args = [_spec_number(item, text) for item in items[1:]]
        names = ("roughness", "correlation_length", "extent")
        return Irregular(seed, start=start, **dict(zip(names, rest_args, strict=False)))
    args = [_spec_number(item, text) for item in items]
    if kind == "flat":
        return Flat(*args)
    if kind == "slope":
        return Slope(args[0], start)
    if kind == "hill":
        return Hill(args[0], args[1], start, *args[2:])
    return Sinusoid(args[0], args[1], start, *args[2:])
