"""Declared snapshot formats: the pieces that say, field by field, what ``get_state``
writes and what ``set_state`` accepts.

A format is a ``Record`` of named fields, each a ``Spec`` that declares the field's type,
shape, dtype, range and finiteness. A shape may name a dimension (``"k"``: the bipeds a
snapshot holds) that the owner binds or the first field showing it fixes; a bound or a
dimension may be a function of the owner (the object restoring the snapshot).
``Setting`` fields must equal the owner's own value (a snapshot restores state, not
settings), ``When`` fields belong to some configurations only (None in the others),
``Part`` fields are nested snapshots their own object checks, and a record's ``rules``
check what derives from other fields. A record with a ``kind`` also carries ``format``
(``FORMAT``) and ``kind``, checked first.

``Record.check`` raises a ``SnapshotError`` (a ``ValueError``; ``SnapshotTypeError``, also
a ``TypeError``, for a value of the wrong type) whose message names the field path and
whose ``path`` holds it as keys and indices: ``set_state: sim.last_touchdown[1, 0] is
nan; must be finite``, ``set_state: config is missing``, ``set_state: unknown field
'foo'``. ``Record.write`` builds the dict ``get_state`` returns, in declared order,
reading the settings from the owner: adding a field is one line in its record.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, is_dataclass, replace
from typing import Any

import numpy as np

from ..config import (
    ConfigError,
    InputTypeError,
    check_choice,
    check_flag,
    check_integer,
    check_number,
    describe,
    is_bool,
    show,
)

FORMAT = 1
"""The snapshot format every ``get_state`` writes and the only one ``set_state`` reads."""
MAX_COUNT = 2**62
"""Largest counter (steps, chunks, episodes) a snapshot may hold: far beyond any run,
and inside int64 with room for the sums the envs form."""

Path = tuple[Any, ...]
"""A field path: str keys, int list items, tuples of ints for array elements."""


def render(path: Path) -> str:
    """``("sim", "events", 1, 0)`` -> ``sim.events[1][0]``; an element ``(1, 0)`` -> ``[1, 0]``."""
    out = ""
    for part in path:
        if isinstance(part, tuple):
            out += "[" + ", ".join(str(int(i)) for i in part) + "]"
        elif isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        else:
            out = f"{out}.{part}" if out else str(part)
    return out


class SnapshotError(ValueError):
    """A refused snapshot; ``path`` is the field it names (empty: the whole snapshot)."""

    def __init__(self, path: Path, text: str) -> None:
        self.path = tuple(path)
        super().__init__(f"set_state: {text}")


class SnapshotTypeError(SnapshotError, InputTypeError):
    """A snapshot field of the wrong type (also a ``TypeError``)."""


def refuse(path: Path, problem: str, *, type_error: bool = False) -> SnapshotError:
    """The refusal of field ``path``: ``set_state: <path> <problem>``."""
    where = render(path) if path else "the snapshot"
    return (SnapshotTypeError if type_error else SnapshotError)(path, f"{where} {problem}")


def shown(value: Any) -> str:
    """``show`` of a value, numpy scalars as the Python numbers they hold."""
    return show(value.item() if isinstance(value, np.generic) else value)


def refuse_where(bad: Any, path: Path, problem: Callable[[tuple[int, ...]], str]) -> None:
    """Refuse the first element of array field ``path`` where ``bad`` holds (an array of
    its shape): ``problem(index)`` says what is wrong there."""
    if np.any(bad):
        at = tuple(int(i) for i in np.argwhere(bad)[0])
        raise refuse((*path, at), problem(at))


def _config_refusal(path: Path, err: ConfigError) -> SnapshotError:
    return refuse(path, f"= {err.detail}" if err.value_first else err.detail, type_error=err.type_error)


@dataclass
class Context:
    """What a check reads besides the value: ``owner`` (the object restoring the
    snapshot: settings, bounds and dimensions are its), ``noun`` (``"env"``: a setting
    differs from "this env's"), named dimensions ``dims``, ``parts`` (a nested
    snapshot's kind -> its checker ``(value, path, context)``, whose results land in
    ``results``) and ``record``, the mapping whose fields are being checked."""

    owner: Any = None
    noun: str = "env"
    dims: dict[str, int] = field(default_factory=dict)
    parts: Mapping[str, Callable[[Any, Path, Context], Any]] = field(default_factory=dict)
    results: dict[str, Any] = field(default_factory=dict)
    record: Mapping[str, Any] = field(default_factory=dict)


def _resolve(value: Any, ctx: Context) -> Any:
    return value(ctx.owner) if callable(value) else value


def same(a: Any, b: Any) -> bool:
    """Equal in type and value: arrays by dtype, shape and contents, bools never equal to
    numbers, lists never equal to tuples, mappings key by key."""
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.dtype == b.dtype
                and a.shape == b.shape and bool(np.array_equal(a, b)))
    if is_bool(a) != is_bool(b):
        return False
    if isinstance(a, Mapping) or isinstance(b, Mapping):
        return (isinstance(a, Mapping) and isinstance(b, Mapping) and list(a) == list(b)
                and all(same(a[k], b[k]) for k in a))
    if isinstance(a, (list, tuple)) or isinstance(b, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001 - a value that cannot compare is not the same
        return False


class Spec:
    """One field's declaration: ``check`` refuses a bad value with a ``SnapshotError``;
    ``read`` gives the value ``get_state`` writes where the owner holds it (settings)."""

    readable = False

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        raise NotImplementedError

    def read(self, owner: Any) -> Any:
        raise TypeError(f"{type(self).__name__} fields are written by get_state, not read from the owner")


@dataclass(frozen=True)
class Int(Spec):
    """An int (numpy ints too, bools not) in ``[low, high]``."""

    low: Any = None
    high: Any = None

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        try:
            check_integer(value, _resolve(self.low, ctx), _resolve(self.high, ctx))
        except ConfigError as err:
            raise _config_refusal(path, err) from None


@dataclass(frozen=True)
class Real(Spec):
    """A finite real number (ints too, bools not) in ``[low, high]``."""

    low: Any = -np.inf
    high: Any = np.inf

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        try:
            check_number(value, _resolve(self.low, ctx), _resolve(self.high, ctx))
        except ConfigError as err:
            raise _config_refusal(path, err) from None


@dataclass(frozen=True)
class Flag(Spec):
    """``True`` or ``False`` (numpy bools too)."""

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        try:
            check_flag(value)
        except ConfigError as err:
            raise _config_refusal(path, err) from None


@dataclass(frozen=True)
class Text(Spec):
    """A non-empty string."""

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if not isinstance(value, str):
            raise refuse(path, f"must be a string, got {describe(value)}", type_error=True)
        if not value.strip():
            raise refuse(path, f"must be a non-empty string, got {show(value)}")


@dataclass(frozen=True)
class OneOf(Spec):
    """One of ``options`` (or of ``options(owner)``), compared by type and equality."""

    options: Any

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        try:
            check_choice(value, tuple(_resolve(self.options, ctx)))
        except ConfigError as err:
            raise _config_refusal(path, err) from None


@dataclass(frozen=True)
class Instance(Spec):
    """An instance of ``cls``; a dataclass is built anew from its fields (``revalidate``),
    so that its own checks run on what an unpickled or edited object holds."""

    cls: type
    revalidate: bool = True

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        name = self.cls.__name__
        if not isinstance(value, self.cls):
            raise refuse(path, f"must be a {name}, got {describe(value)}", type_error=True)
        if self.revalidate and is_dataclass(value):
            try:
                replace(value)
            except (TypeError, ValueError) as err:
                raise refuse(path, f"is not a valid {name}: {err}") from None


def _bind(name: Any, actual: int, ctx: Context) -> int | None:
    """The size a dimension ``name`` must have (binding a named one on first sight), or
    None for any size."""
    if name is None:
        return None
    if isinstance(name, str):
        return ctx.dims.setdefault(name, actual)
    return int(_resolve(name, ctx))


@dataclass(frozen=True, eq=False)
class Array(Spec):
    """A numpy array of ``dtype`` and ``shape`` (ints; names of dimensions; None: any
    size; functions of the owner). Float arrays are ``finite``; values lie in ``[low,
    high]`` (scalars or one per column of the last axis) and, where ``whole`` (a bool or
    one per column), are whole numbers."""

    dtype: str
    shape: tuple[Any, ...]
    low: Any = None
    high: Any = None
    finite: bool = True
    whole: Any = False

    def _shape_text(self, ctx: Context) -> str:
        sizes = []
        for name in self.shape:
            if name is None:
                sizes.append("any")
            elif isinstance(name, str):
                sizes.append(str(ctx.dims.get(name, name)))
            else:
                sizes.append(str(int(_resolve(name, ctx))))
        return "(" + ", ".join(sizes) + ("," if len(sizes) == 1 else "") + ")"

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if not isinstance(value, np.ndarray):
            raise refuse(path, f"must be a {self.dtype} array of shape {self._shape_text(ctx)}, "
                         f"got {describe(value)}", type_error=True)
        if value.dtype != np.dtype(self.dtype):
            raise refuse(path, f"has dtype {value.dtype}; must be {self.dtype}", type_error=True)
        want = [None] * len(self.shape)
        if value.ndim == len(self.shape):
            want = [_bind(name, size, ctx) for name, size in zip(self.shape, value.shape, strict=True)]
        if value.ndim != len(self.shape) or any(w is not None and w != s
                                                for w, s in zip(want, value.shape, strict=True)):
            raise refuse(path, f"has shape {value.shape}; must have shape {self._shape_text(ctx)}")
        if value.size == 0 or value.dtype.kind == "b":
            return
        # Whole-array tests first (the usual, valid snapshot pays one reduction each);
        # the first bad element is looked for only when there is one.
        if self.finite and value.dtype.kind == "f" and not np.isfinite(value).all():
            refuse_where(~np.isfinite(value), path, lambda at: f"is {value[at].item()}; must be finite")
        for bound, outside, word in ((self.low, np.less, ">="), (self.high, np.greater, "<=")):
            if bound is None:
                continue
            limit = _resolve(bound, ctx)
            bad = outside(value, limit)
            if bad.any():
                at = tuple(int(i) for i in np.argwhere(bad)[0])
                edge = np.broadcast_to(np.asarray(limit), value.shape)[at].item()
                raise refuse((*path, at), f"= {value[at].item()!r} must be {word} {edge!r}")
        if value.dtype.kind == "f" and np.any(self.whole):
            bad = (value != np.floor(value)) & np.asarray(self.whole, bool) & np.isfinite(value)
            refuse_where(bad, path, lambda at: f"= {value[at].item()!r} must be a whole number")


@dataclass(frozen=True)
class Seq(Spec):
    """A list or tuple of ``item``: ``length`` entries (an int, a dimension's name, a
    function of the owner; None: any), at most ``max_length``."""

    item: Spec
    length: Any = None
    max_length: Any = None

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
            raise refuse(path, f"must be a list, got {describe(value)}", type_error=True)
        want = _bind(self.length, len(value), ctx)
        if want is not None and len(value) != want:
            raise refuse(path, f"has {len(value)} entries; must have {want}")
        most = _resolve(self.max_length, ctx)
        if most is not None and len(value) > most:
            raise refuse(path, f"has {len(value)} entries; at most {most} allowed")
        for j, item in enumerate(value):
            self.item.check(item, (*path, j), ctx)


@dataclass(frozen=True)
class Optional(Spec):
    """None or a value ``spec`` accepts."""

    spec: Spec

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if value is not None:
            self.spec.check(value, path, ctx)


@dataclass(frozen=True)
class When(Spec):
    """``spec`` where ``applies(context)`` holds (the owner's configuration, or the
    record's other fields: ``context.record``), else None: ``absent`` says why."""

    applies: Callable[[Context], bool]
    spec: Spec
    absent: str

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if self.applies(ctx):
            self.spec.check(value, path, ctx)
        elif value is not None:
            raise refuse(path, f"must be None ({self.absent}), got {show(value)}")


@dataclass(frozen=True)
class Setting(Spec):
    """A setting: ``get(owner)`` is the owner's own value, which the field must equal
    (after ``spec``, if given, accepts its type): a snapshot restores state, not settings."""

    get: Callable[[Any], Any]
    spec: Spec | None = None
    readable = True

    def read(self, owner: Any) -> Any:
        value = self.get(owner)
        return value.copy() if isinstance(value, (np.ndarray, dict, list)) else value

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if self.spec is not None:
            self.spec.check(value, path, ctx)
        mine = self.get(ctx.owner)
        if not same(value, mine):
            raise refuse(path, f"= {show(value)} differs from this {ctx.noun}'s {show(mine)} "
                         "(a snapshot restores state, not settings)")


@dataclass(frozen=True)
class Part(Spec):
    """A nested snapshot of kind ``kind``, checked by the checker the owner puts in
    ``context.parts[kind]`` (its result goes to ``context.results[kind]``)."""

    kind: str

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        ctx.results[self.kind] = ctx.parts[self.kind](value, path, ctx)


@dataclass(frozen=True)
class Owned(Spec):
    """``record`` with another owner: ``get(owner)`` (a curriculum of an env)."""

    get: Callable[[Any], Any]
    record: Record
    noun: str

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        self.record.check(value, path, Context(owner=self.get(ctx.owner), noun=self.noun))


Rule = Callable[[Mapping[str, Any], Path, Context], None]
"""A check of what derives from a record's fields, run after all of them passed:
``rule(record, path, context)`` raises a ``SnapshotError`` naming the field."""


class Record(Spec):
    """A dict of declared ``fields``; with a ``kind`` also ``format`` and ``kind``.
    Unknown and missing keys are refused, then each field in order, then ``rules``."""

    def __init__(self, fields: Mapping[str, Spec], *, kind: str | None = None,
                 rules: Sequence[Rule] = ()) -> None:
        self.kind = kind
        self.fields = dict(fields)
        self.rules = tuple(rules)
        self.keys = (("format", "kind") if kind else ()) + tuple(self.fields)
        self.readable = kind is None and all(spec.readable for spec in self.fields.values())

    def with_kind(self, kind: str) -> Record:
        """The same record for another kind (a subclass with the same state)."""
        return Record(self.fields, kind=kind, rules=self.rules)

    def read(self, owner: Any) -> dict[str, Any]:
        return {name: spec.read(owner) for name, spec in self.fields.items()}

    def write(self, owner: Any, **values: Any) -> dict[str, Any]:
        """The snapshot dict: ``format`` and ``kind``, then every field in declared order,
        from ``values`` or (settings) read from ``owner``."""
        out: dict[str, Any] = {"format": FORMAT, "kind": self.kind} if self.kind else {}
        for name, spec in self.fields.items():
            if name not in values and not spec.readable:
                raise TypeError(f"{self.kind or 'record'} snapshot: get_state gave no value for {name!r}")
            out[name] = values.pop(name) if name in values else spec.read(owner)
        if values:
            raise TypeError(f"{self.kind or 'record'} snapshot has no field(s) {sorted(values)}")
        return out

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        if not isinstance(value, Mapping):
            what = "must be a dict" + ("" if path else " from get_state()")
            raise refuse(path, f"{what}, got {describe(value)}", type_error=True)
        if self.kind is not None:
            self._check_header(value, path)
        for key in value:
            if not (isinstance(key, str) and key in self.keys):
                where = (*path, key)
                raise SnapshotError(where, f"unknown field {render(where)!r}")
        for key in self.keys:
            if key not in value:
                raise refuse((*path, key), "is missing")
        outer, ctx.record = ctx.record, value
        try:
            for name, spec in self.fields.items():
                spec.check(value[name], (*path, name), ctx)
            for rule in self.rules:
                rule(value, path, ctx)
        finally:
            ctx.record = outer

    def _check_header(self, value: Mapping[str, Any], path: Path) -> None:
        if "kind" not in value:
            raise refuse((*path, "kind"), f"is missing (a {self.kind!r} snapshot from get_state() has one)")
        kind = value["kind"]
        if not (isinstance(kind, str) and kind == self.kind):
            raise refuse((*path, "kind"), f"is {show(kind)}; this needs a {self.kind!r} one")
        if "format" not in value:
            raise refuse((*path, "format"), "is missing")
        version = value["format"]
        if is_bool(version) or not isinstance(version, (int, np.integer)) or version != FORMAT:
            raise refuse((*path, "format"), f"= {show(version)}: this version reads snapshot format "
                         f"{FORMAT} only")


# --- RNG states ------------------------------------------------------------------------------
def _odd_increment(record: Mapping[str, Any], path: Path, ctx: Context) -> None:
    if record["inc"] % 2 == 0:
        raise refuse((*path, "inc"), f"= {show(record['inc'])} must be odd (PCG64 increments are)")


_PCG64_STATE = Record({
    "bit_generator": OneOf(("PCG64",)),
    "state": Record({"state": Int(0, 2**128 - 1), "inc": Int(1, 2**128 - 1)}, rules=(_odd_increment,)),
    "has_uint32": Int(0, 1),
    "uinteger": Int(0, 2**32 - 1),
})
"""A PCG64 state as ``BitGenerator.state`` writes it (128-bit state and odd increment,
a buffered 32-bit half flag and value)."""


def _no_bools(value: Any, path: Path) -> None:
    if is_bool(value):
        raise refuse(path, f"must be an integer, got {describe(value)}", type_error=True)
    if isinstance(value, Mapping):
        for key, item in value.items():
            _no_bools(item, (*path, key))


@dataclass(frozen=True)
class RngState(Spec):
    """A numpy generator state (``Generator.bit_generator.state``) of the kind of
    ``get(owner)``'s bit generator (None: PCG64, what the envs make). It goes through
    numpy's own setter on a scratch bit generator, whose errors become one refusal
    naming the field, and must read back unchanged (numpy coerces some values silently)."""

    get: Callable[[Any], np.random.Generator] | None = None

    def check(self, value: Any, path: Path, ctx: Context) -> None:
        kind = np.random.PCG64 if self.get is None else type(self.get(ctx.owner).bit_generator)
        check_rng_state(value, path, kind, ctx)


def check_rng_state(value: Any, path: Path, kind: type = np.random.PCG64, ctx: Context | None = None) -> None:
    """Refuse (``SnapshotError`` naming ``path``) anything but a state of bit generator
    ``kind``; changes nothing."""
    ctx = Context() if ctx is None else ctx
    name = kind.__name__
    if kind is np.random.PCG64:
        _PCG64_STATE.check(value, path, ctx)
    else:
        if not isinstance(value, Mapping):
            raise refuse(path, f"must be a {name} state dict, got {describe(value)}", type_error=True)
        if value.get("bit_generator") != name:
            got = show(value.get("bit_generator"))
            raise refuse((*path, "bit_generator"), f"must be {name!r}, got {got}")
        _no_bools(value, path)
    scratch = kind()
    try:
        scratch.state = dict(value)
    except (TypeError, ValueError, LookupError, OverflowError) as err:  # numpy's errors name no field
        raise refuse(path, f"is not a valid {name} state ({type(err).__name__}: {err})") from None
    if not _same_state(scratch.state, value):
        raise refuse(path, f"is not a {name} state numpy keeps as given (it reads back "
                     f"{show(scratch.state)})")


def _same_state(a: Any, b: Any) -> bool:
    """``same`` for RNG states, whose numpy ints equal the Python ints written."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return set(a) == set(b) and all(_same_state(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return same(a, b)
    return is_bool(a) == is_bool(b) and not isinstance(b, (float, np.floating)) and a == b


__all__ = ["FORMAT", "MAX_COUNT", "Array", "Context", "Flag", "Instance", "Int", "OneOf", "Optional",
           "Owned", "Part", "Path", "Real", "Record", "RngState", "Rule", "Seq", "Setting",
           "SnapshotError", "SnapshotTypeError", "Spec", "Text", "When", "check_rng_state", "refuse",
           "refuse_where", "render", "same", "shown"]
