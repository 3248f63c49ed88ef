"""Terrain curricula: ordered levels of terrain (and pushes) with an advance / fall-back rule.

A curriculum is a list of :class:`Level` s, easiest first, and a rule over the success
rate of the last ``window`` episodes played at the current level:

* at least ``min_episodes`` episodes at the level (default ``window``) before any change;
* rate >= ``advance_threshold``: move up one level (unless at the last);
* rate < ``fallback_threshold``: move down one level (unless at the first);
* the window is cleared whenever the level changes;
* with ``review`` r > 0, an episode at level k > 0 is, with probability r, drawn from a
  uniformly chosen earlier level instead (so a learner keeps what the earlier levels
  taught it); review episodes do not count toward the rule.

The environment calls :meth:`Curriculum.sample` at every reset and
:meth:`Curriculum.record` at every episode end. Curricula are YAML files; the shipped
ones (``taga_envs/data/curricula/``: ``beyond``, ``default``, ``flat_only``,
``randomized``, ``slopes``) are reachable by name (``curriculum="slopes"``)::

    window: 20                  # episodes in the success-rate window (at most 10**6)
    advance_threshold: 0.8      # rate >= this: next level
    fallback_threshold: 0.3     # rate < this: previous level
    min_episodes: 20            # optional, default = window (at most 10**9)
    start_level: 0              # optional, default 0
    review: 0.3                 # optional, default 0: share of episodes replaying an earlier level
    description: "..."          # optional
    levels:
      - name: flat
        terrain: flat                          # CLI syntax of parse_terrain ...
      - name: slope up 2-5 %
        terrain: {kind: slope, grade: [0.02, 0.05], start: 3.0}   # ... or a mapping
      - name: rough
        terrain: {kind: irregular, roughness: 0.04}               # seed drawn per episode
        pushes:
          - {force: 280, duration: 0.2, start: [6.0, 9.0]}        # N, s, s of episode time

A numeric field given as ``[low, high]`` is drawn uniformly per episode. Terrain mapping
kinds and their fields (``composite``: ``parts``, a list of such mappings or strings whose
heights add): ``flat`` (height_m), ``slope`` (grade, start), ``hill`` (up, down,
start, up_length), ``sine`` (wavelength, amplitude, start, extent), ``irregular`` (seed,
roughness, correlation_length, start, extent; ``seed`` omitted or null = drawn from the
episode's rng). Push fields: ``force`` (N, + forward), ``duration`` (s), ``start`` (s),
optional ``force_y`` (N, + up).

Every configuration error is a :class:`CurriculumError` (a ``ValueError``) whose message
names the file and the field path, e.g.
``x.yaml: levels[2].terrain.grade: 1.7 is outside the allowed range [-1.0, 1.0]``.
"""

from __future__ import annotations

import copy
import dataclasses
import re
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from taga_envs.config import (
    Anything,
    Config,
    ConfigError,
    InputTypeError,
    Integer,
    ListOf,
    build,
    check_keys,
    check_mapping,
    custom,
    describe,
    draw_range,
    integer,
    join,
    keys,
    number,
    optional,
    required_keys,
    text,
)
from taga_envs.data import resolve
from taga_envs.model import MAX_PUSHES as N_PUSH
from taga_envs.model import MAX_SLOPE_CHANGES as N_RAMP
from taga_envs.model import Composite, Flat, Hill, Irregular, Push, Sinusoid, Slope, Terrain, parse_terrain
from taga_envs.model.terrain import SEED_MAX as TERRAIN_SEED_MAX

__all__ = ["TERRAIN_KINDS", "Curriculum", "CurriculumError", "Level", "load_unique_yaml", "yaml_error_text"]

TERRAIN_KINDS: dict[str, type[Terrain]] = {
    "flat": Flat,
    "slope": Slope,
    "hill": Hill,
    "sine": Sinusoid,
    "irregular": Irregular,
}
"""Terrain mapping ``kind`` -> terrain dataclass (fields = the dataclass fields)."""

_PUSH_FIELDS: dict[str, str] = {
    "force": "force_x", "duration": "duration", "start": "start", "force_y": "force_y",
}
"""YAML push key -> :class:`Push` field."""
_PUSH_REQUIRED = ("force", "duration", "start")
_SEED_MAX = 2**63 - 1
WINDOW_MAX = 10**6
"""Largest ``window`` (episodes; the window is a deque of that many outcomes)."""
EPISODES_MAX = 10**9
"""Largest ``min_episodes``."""
_MODEL_ERROR = re.compile(r"^(?P<cls>\w+)\.(?P<field>\w+)(?: = | )(?P<detail>.*)$", re.DOTALL)


class CurriculumError(ConfigError):
    """Invalid curriculum configuration: ``source: path: detail`` (a ``ValueError``).

    ``path`` is the field path inside the configuration (``levels[2].terrain.grade``),
    ``source`` the file (or ``"<dict>"``) when known.
    """


def _curriculum_error(err: ConfigError) -> CurriculumError:
    """``err`` as a :class:`CurriculumError` (the validator raises plain ``ConfigError`` s)."""
    if isinstance(err, CurriculumError):
        return err
    return CurriculumError(err.path, err.detail, err.source, type_error=err.type_error,
                           value_first=err.value_first)


def _at(path: str, check: Any, value: Any) -> Any:
    """``check(value)``, its error placed at ``path``."""
    try:
        return check(value)
    except ConfigError as err:
        raise _curriculum_error(err).under(path) from None


# ---------------------------------------------------------------------------------------------------------
# Field checks


@dataclass(frozen=True)
class _Draw:
    """One numeric field: fixed (``low == high``, ``ranged`` False) or uniform in ``[low, high]``."""

    low: float
    high: float
    ranged: bool

    @classmethod
    def parse(cls, value: Any, path: str) -> _Draw:
        return cls(*_at(path, draw_range, value))

    def draw(self, rng: np.random.Generator) -> float:
        return float(rng.uniform(self.low, self.high)) if self.ranged else self.low


def _check_endpoints(build: Any, draws: Mapping[str, _Draw], field_of: Mapping[str, str], path: str,
                     fixed: Mapping[str, Any] | None = None) -> None:
    """Build the model object at the low and at the high end of every range.

    ``draws`` are keyed by configuration key, ``field_of`` maps a key to the model's field.
    The model's own checks are per-field boxes, so both corners valid = every draw valid.
    A model ``ValueError`` (``Cls.field = value ...``) becomes ``path.key[end]: value ...``.
    """
    key_of = {f: k for k, f in field_of.items()}
    for end in (0, 1):
        kwargs = {field_of[key]: (d.low if end == 0 else d.high) for key, d in draws.items()}
        try:
            build(**kwargs, **(fixed or {}))
        except ValueError as err:
            text = str(err)
            match = _MODEL_ERROR.match(text)
            if match is None or match["field"] not in key_of:
                raise CurriculumError(path, text) from None
            key = key_of[match["field"]]
            where = join(path, key)
            if key in draws and draws[key].ranged:
                where = join(where, end)
            raise CurriculumError(where, match["detail"]) from None


# ---------------------------------------------------------------------------------------------------------
# Terrain and push plans (parsed, validated specs)


@dataclass(frozen=True)
class _TerrainPlan:
    fixed: Terrain | None = None
    cls: type[Terrain] | None = None
    draws: Mapping[str, _Draw] = field(default_factory=dict)
    seed: int | None = None
    draw_seed: bool = False
    parts: tuple[_TerrainPlan, ...] = ()

    def sample(self, rng: np.random.Generator) -> Terrain:
        if self.fixed is not None:
            return self.fixed
        if self.parts:
            return Composite(tuple(part.sample(rng) for part in self.parts))
        assert self.cls is not None
        kwargs: dict[str, Any] = {}
        for f in dataclasses.fields(self.cls):
            if f.name in self.draws:
                kwargs[f.name] = self.draws[f.name].draw(rng)
            elif f.name == "seed" and self.draw_seed:
                kwargs["seed"] = int(rng.integers(0, _SEED_MAX, dtype=np.int64))
            elif f.name == "seed" and self.seed is not None:
                kwargs["seed"] = self.seed
        return self.cls(**kwargs)


def _terrain_plan(spec: Any, path: str = "terrain") -> _TerrainPlan:
    if isinstance(spec, str):
        try:
            return _TerrainPlan(fixed=parse_terrain(spec))
        except ValueError as err:
            raise CurriculumError(path, str(err)) from None
    data = _at(path, check_mapping, spec)
    if "kind" not in data:
        raise CurriculumError(join(path, "kind"),
                              f"missing required key (one of {', '.join(TERRAIN_KINDS)}, composite)")
    kind = data["kind"]
    if kind == "composite":
        return _composite_plan(data, path)
    if not isinstance(kind, str) or kind not in TERRAIN_KINDS:
        raise CurriculumError(join(path, "kind"), f"{kind!r} is not one of {', '.join(TERRAIN_KINDS)}")
    cls = TERRAIN_KINDS[kind]
    names = [f.name for f in dataclasses.fields(cls)]
    _at(path, lambda d: check_keys(d, ["kind", *names], ["kind"]), data)
    draws: dict[str, _Draw] = {}
    seed: int | None = None
    for name in names:
        if name not in data:
            continue
        if name == "seed":
            if data["seed"] is not None:
                seed = _at(join(path, "seed"), Integer(0, TERRAIN_SEED_MAX), data["seed"])
            continue
        draws[name] = _Draw.parse(data[name], join(path, name))
    for f in dataclasses.fields(cls):
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        if required and f.name not in data:
            raise CurriculumError(join(path, f.name), f"missing required key for kind {kind!r}")
    draw_seed = "seed" in names and seed is None
    fixed = {"seed": seed if seed is not None else 0} if "seed" in names else None
    _check_endpoints(cls, draws, {n: n for n in names}, path, fixed)
    return _TerrainPlan(cls=cls, draws=draws, seed=seed, draw_seed=draw_seed)


def _composite_plan(data: Mapping[str, Any], path: str) -> _TerrainPlan:
    """``{kind: composite, parts: [terrain, ...]}``: the heights of the parts added, each
    part drawn as a terrain of its own (ranges and seeds per episode)."""
    _at(path, lambda d: check_keys(d, ["kind", "parts"], ["kind", "parts"]), data)
    where = join(path, "parts")
    parts = _at(where, ListOf(Anything(), min_len=1), data["parts"])
    plans = tuple(_terrain_plan(part, join(where, i)) for i, part in enumerate(parts))
    if any(plan.parts for plan in plans):
        raise CurriculumError(where, "a composite part cannot itself be a composite")
    n_ramps = sum(len(plan.sample(np.random.default_rng(0)).spec().ramp_x) for plan in plans)
    if n_ramps > N_RAMP:
        raise CurriculumError(where, f"{n_ramps} slope changes; the kernel allows {N_RAMP}")
    return _TerrainPlan(parts=plans)


@dataclass(frozen=True)
class _PushPlan:
    draws: Mapping[str, _Draw]

    def sample(self, rng: np.random.Generator) -> Push:
        return Push(**{_PUSH_FIELDS[key]: self.draws[key].draw(rng)
                       for key in _PUSH_FIELDS if key in self.draws})


def _push_plan(spec: Any, path: str) -> _PushPlan:
    data = _at(path, lambda d: check_keys(d, list(_PUSH_FIELDS), _PUSH_REQUIRED), spec)
    draws = {key: _Draw.parse(data[key], join(path, key)) for key in _PUSH_FIELDS if key in data}
    _check_endpoints(Push, draws, _PUSH_FIELDS, path)
    return _PushPlan(draws)


# ---------------------------------------------------------------------------------------------------------
# Level


def _terrain_spec(value: Any) -> str | dict[str, Any]:
    if not isinstance(value, (str, Mapping)):
        raise ConfigError("", f"must be a string or a mapping, got {describe(value)}", type_error=True)
    return value if isinstance(value, str) else copy.deepcopy(dict(value))


def _push_specs(value: Any) -> list[dict[str, Any]]:
    pushes = ListOf(Anything())([] if value is None else value)  # a null ``pushes`` = none
    if len(pushes) > N_PUSH:  # the kernel holds N_PUSH windows: refuse at load, not at a reset
        raise ConfigError("", f"{len(pushes)} pushes; at most {N_PUSH} per episode")
    return copy.deepcopy(list(pushes))


@dataclass(frozen=True)
class Level(Config):
    """One curriculum level: a terrain spec and push specs, sampled afresh per episode.

    ``terrain``: a :func:`~taga_envs.model.parse_terrain` string (``"slope:0.05@3"``) or a
    mapping ``{kind: ..., <field>: value | [low, high], ...}``; ``pushes``: mappings
    ``{force, duration, start[, force_y]}`` with values or ``[low, high]`` ranges. Raises
    :class:`CurriculumError` (a ``ValueError``) naming the bad field.
    """

    name: str = text(nonempty=True)
    terrain: str | dict[str, Any] = custom(_terrain_spec, text="a terrain string or mapping")
    pushes: list[dict[str, Any]] = custom(_push_specs, default=[], text=f"at most {N_PUSH} push mappings")
    _terrain_plan: _TerrainPlan = field(init=False, repr=False, compare=False)
    _push_plans: tuple[_PushPlan, ...] = field(init=False, repr=False, compare=False)

    def _check_together(self) -> None:
        object.__setattr__(self, "_terrain_plan", _terrain_plan(self.terrain))
        object.__setattr__(self, "_push_plans",
                           tuple(_push_plan(p, f"pushes[{i}]") for i, p in enumerate(self.pushes)))

    def _argument_error(self, err: ConfigError) -> Exception:
        return _curriculum_error(err)

    @classmethod
    def from_dict(cls, data: Any) -> Level:
        """Level from a YAML mapping ``{name, terrain[, pushes]}`` (a null ``pushes`` = none)."""
        try:
            return build(cls, data)
        except ConfigError as err:
            raise _curriculum_error(err) from None

    def sample(self, rng: np.random.Generator) -> tuple[Terrain, list[Push]]:
        """A terrain and the pushes (times in s of episode time) for one episode.

        Draws, in a fixed order, the ranged terrain fields (and the irregular seed when not
        given), then each push's ranged fields, so a given ``rng`` state gives one result.
        """
        terrain = self._terrain_plan.sample(rng)
        return terrain, [plan.sample(rng) for plan in self._push_plans]


# ---------------------------------------------------------------------------------------------------------
# Curriculum


class _DuplicateKeyLoader(yaml.SafeLoader):
    """Safe loader that refuses duplicate mapping keys (PyYAML keeps the last silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def yaml_error_text(err: yaml.YAMLError) -> str:
    """A YAML error in one line: ``duplicate key 'name' at line 2, column 1`` (PyYAML's own
    text spans lines and quotes the source)."""
    problem = getattr(err, "problem", None)
    mark = getattr(err, "problem_mark", None)
    if problem is None or mark is None:
        return " ".join(str(err).split())
    context = getattr(err, "context", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}"
    return f"{context}: {problem} at {where}" if context else f"{problem} at {where}"


def load_unique_yaml(text: str) -> Any:
    """``yaml.safe_load(text)``, but a duplicate mapping key raises ``yaml.YAMLError``
    (PyYAML keeps the last value silently; the train and bench configs read theirs here)."""
    return yaml.load(text, Loader=_DuplicateKeyLoader)


@dataclass(frozen=True)
class CurriculumRule(Config):
    """The advance / fall-back rule of a curriculum file (its keys beside ``levels``)."""

    window: int = integer(1, WINDOW_MAX, doc="episodes in the success-rate window")
    advance_threshold: float = number(0.0, 1.0, doc="success rate at or above which the level goes up")
    fallback_threshold: float = number(0.0, 1.0, doc="success rate below which the level goes down")
    min_episodes: int | None = optional(integer(1, EPISODES_MAX),
                                        doc="episodes at a level before a change (null: window)")
    start_level: int = integer(0, default=0, doc="at most the last level's index")
    description: str = text("")
    review: float = number(0.0, 1.0, default=0.0, doc="share of episodes replaying an earlier level")

    def _check_together(self) -> None:
        if not self.fallback_threshold < self.advance_threshold:
            raise CurriculumError("fallback_threshold", f"{self.fallback_threshold!r} must be < "
                                  f"advance_threshold ({self.advance_threshold!r})")
        if self.review >= 1.0:
            raise CurriculumError("review", f"{self.review!r} must be < 1 (some episodes at the level)")

    def _argument_error(self, err: ConfigError) -> Exception:
        return _curriculum_error(err)


_STATE_KEYS = ("level_index", "history", "episodes_at_level", "episodes", "level_names")


class Curriculum:
    """Ordered levels plus the advance / fall-back rule (see the module docstring).

    One instance holds one learner's progress; use :meth:`copy` for per-environment
    curricula in a vector env.
    """

    def __init__(self, levels: Sequence[Level], window: int, advance_threshold: float,
                 fallback_threshold: float, min_episodes: int | None = None, start_level: int = 0,
                 description: str = "", source: str = "<curriculum>", review: float = 0.0) -> None:
        try:
            if not isinstance(levels, (list, tuple)) or not levels:
                raise CurriculumError("levels", "expected a non-empty list of levels")
            names: set[str] = set()
            for i, level in enumerate(levels):
                if not isinstance(level, Level):
                    raise CurriculumError(f"levels[{i}]", f"expected a Level, got {describe(level)}")
                if level.name in names:
                    raise CurriculumError(f"levels[{i}].name", f"duplicate level name {level.name!r}")
                names.add(level.name)
            rule = CurriculumRule(window, advance_threshold, fallback_threshold, min_episodes, start_level,
                                  description, review)
            self._start_level = _at("start_level", Integer(0, len(levels) - 1), rule.start_level)
        except CurriculumError as err:
            raise err.in_source(source) from None
        self._window = rule.window
        self._advance = rule.advance_threshold
        self._fallback = rule.fallback_threshold
        self._min_episodes = self._window if rule.min_episodes is None else rule.min_episodes
        self._review = rule.review
        self._levels: tuple[Level, ...] = tuple(levels)
        self.description = rule.description
        self.source = source
        self._index = self._start_level
        self._history: deque[bool] = deque(maxlen=self._window)
        self._episodes_at_level = 0
        self._episodes = 0
        self._reviewing = False

    # -- construction ---------------------------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Any, source: str = "<dict>") -> Curriculum:
        """Curriculum from a parsed YAML mapping; errors name ``source`` and the field path."""
        try:
            if not isinstance(data, Mapping):
                raise CurriculumError("(top level)", f"expected a mapping, got {describe(data)}")
            _at("", lambda d: check_keys(d, [*keys(CurriculumRule), "levels"],
                                         [*required_keys(CurriculumRule), "levels"]), data)
            raw_levels = _at("levels", ListOf(Anything(), min_len=1), data["levels"])
            levels = []
            for i, raw in enumerate(raw_levels):
                try:
                    levels.append(Level.from_dict(raw))
                except CurriculumError as err:
                    raise err.under(f"levels[{i}]") from None
        except CurriculumError as err:
            raise err.in_source(source) from None
        return cls(levels, data["window"], data["advance_threshold"], data["fallback_threshold"],
                   min_episodes=data.get("min_episodes"), start_level=data.get("start_level", 0),
                   description=data.get("description", ""), source=source,
                   review=data.get("review", 0.0))

    @classmethod
    def from_yaml(cls, path: str | Path) -> Curriculum:
        """Curriculum from a YAML file; malformed YAML and bad fields raise ``ValueError``
        naming the file."""
        source = str(path)
        try:
            with open(path, encoding="utf-8") as stream:  # marks in errors then name the file
                data = yaml.load(stream, Loader=_DuplicateKeyLoader)
        except yaml.YAMLError as err:
            raise CurriculumError("", f"malformed YAML: {yaml_error_text(err)}", source) from None
        except UnicodeDecodeError as err:
            raise CurriculumError("", f"not UTF-8 text: {err}", source) from None
        except ValueError as err:  # e.g. an integer of more digits than Python converts
            raise CurriculumError("", f"unreadable value: {err}", source) from None
        except OSError as err:  # missing, a folder, unreadable: a ValueError naming the file
            detail = f"cannot read the curriculum file: {err.strerror or err}"
            raise CurriculumError("", detail, source) from None
        if data is None:
            raise CurriculumError("", "empty file, expected a mapping with levels", source)
        return cls.from_dict(data, source=source)

    # -- state ----------------------------------------------------------------------------------------

    @property
    def levels(self) -> tuple[Level, ...]:
        """All levels, easiest first."""
        return self._levels

    @property
    def n_levels(self) -> int:
        """Number of levels."""
        return len(self._levels)

    @property
    def level_index(self) -> int:
        """Index of the current level (0 = easiest)."""
        return self._index

    @property
    def level(self) -> Level:
        """The current level."""
        return self._levels[self._index]

    @property
    def window(self) -> int:
        """Episodes in the success-rate window."""
        return self._window

    @property
    def advance_threshold(self) -> float:
        """Success rate at or above which the curriculum moves up."""
        return self._advance

    @property
    def fallback_threshold(self) -> float:
        """Success rate below which the curriculum moves down."""
        return self._fallback

    @property
    def min_episodes(self) -> int:
        """Episodes at a level before any change."""
        return self._min_episodes

    @property
    def episodes_at_level(self) -> int:
        """Episodes recorded since the current level was entered."""
        return self._episodes_at_level

    @property
    def episodes(self) -> int:
        """Episodes recorded in all."""
        return self._episodes

    @property
    def success_rate(self) -> float | None:
        """Success rate over the current window, ``None`` before the first episode at this level."""
        return sum(self._history) / len(self._history) if self._history else None

    @property
    def review(self) -> float:
        """Probability that an episode replays an earlier level."""
        return self._review

    def sample(self, rng: np.random.Generator) -> tuple[Terrain, list[Push]]:
        """Terrain and pushes for the next episode: the current level, or with probability
        ``review`` an earlier one (no rng draw for the choice when ``review`` is 0)."""
        self._reviewing = self._review > 0.0 and self._index > 0 and rng.random() < self._review
        if self._reviewing:
            return self._levels[int(rng.integers(self._index))].sample(rng)
        return self.level.sample(rng)

    def record(self, success: bool) -> int:
        """Record one finished episode (the one last sampled); returns the (new) level index.
        A review episode is counted in ``episodes`` but not in the window."""
        if self._reviewing:
            self._reviewing = False
            self._episodes += 1
            return self._index
        self._history.append(bool(success))
        self._episodes_at_level += 1
        self._episodes += 1
        if self._episodes_at_level < self._min_episodes:
            return self._index
        rate = sum(self._history) / len(self._history)
        if rate >= self._advance and self._index < self.n_levels - 1:
            self._set_index(self._index + 1)
        elif rate < self._fallback and self._index > 0:
            self._set_index(self._index - 1)
        return self._index

    def set_level(self, index: int) -> None:
        """Jump to level ``index`` (clears the window)."""
        self._set_index(_at("index", Integer(0, self.n_levels - 1), index))

    def reset(self) -> None:
        """Back to ``start_level`` with no history."""
        self._set_index(self._start_level)
        self._episodes = 0

    def _set_index(self, index: int) -> None:
        self._index = index
        self._history.clear()
        self._episodes_at_level = 0

    def copy(self) -> Curriculum:
        """An independent copy (levels shared: they are immutable; progress copied)."""
        other = copy.copy(self)
        other._history = deque(self._history, maxlen=self._window)
        return other

    def state_dict(self) -> dict[str, Any]:
        """Progress as plain Python data (picklable, JSON-able)."""
        return {
            "level_index": self._index,
            "history": list(self._history),
            "episodes_at_level": self._episodes_at_level,
            "episodes": self._episodes,
            "level_names": [level.name for level in self._levels],
            "reviewing": self._reviewing,
        }

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore progress saved by :meth:`state_dict` of a curriculum with the same levels."""
        try:
            _at("state", lambda d: check_keys(d, [*_STATE_KEYS, "reviewing"], _STATE_KEYS), state)
            names = [level.name for level in self._levels]
            if list(state["level_names"]) != names:
                raise CurriculumError("state.level_names", f"{state['level_names']!r} do not match "
                                      f"this curriculum's levels {names!r}")
            index = _at("state.level_index", Integer(0, self.n_levels - 1), state["level_index"])
            history = state["history"]
            if not isinstance(history, (list, tuple)) or not all(isinstance(h, bool) for h in history):
                raise CurriculumError("state.history", "expected a list of bools")
            if len(history) > self._window:
                raise CurriculumError("state.history",
                                      f"{len(history)} outcomes exceed window {self._window}")
            at_level = _at("state.episodes_at_level", Integer(len(history)), state["episodes_at_level"])
            episodes = _at("state.episodes", Integer(at_level), state["episodes"])
        except CurriculumError as err:
            raise err.in_source(self.source) from None
        self._index = index
        self._history = deque(history, maxlen=self._window)
        self._episodes_at_level = at_level
        self._episodes = episodes
        self._reviewing = bool(state.get("reviewing", False))

    def __repr__(self) -> str:
        return (f"Curriculum({self.source!r}, level {self._index}/{self.n_levels - 1} "
                f"{self.level.name!r}, window={self._window}, advance>={self._advance}, "
                f"fallback<{self._fallback})")


def load_curriculum(curriculum: Curriculum | str | Path | None) -> Curriculum | None:
    """A ``Curriculum`` from a Curriculum, a YAML path, a shipped curriculum's name
    (``"slopes"``: ``taga_envs.data.names("curricula")``), or None (the envs' ``curriculum``
    kwarg). A string that is neither a file nor a shipped name raises a ``ValueError``
    naming ``curriculum`` and the shipped names."""
    if curriculum is None or isinstance(curriculum, Curriculum):
        return curriculum
    if isinstance(curriculum, (str, Path)) and str(curriculum).strip():
        return Curriculum.from_yaml(resolve("curricula", curriculum, "curriculum"))
    raise InputTypeError(f"curriculum must be a Curriculum, a YAML path or a shipped name, "
                         f"got {describe(curriculum)}")
