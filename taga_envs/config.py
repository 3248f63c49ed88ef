"""The one validator: checks of single values and config dataclasses built from mappings.

The lowest layer of the package (it imports nothing from ``taga_envs``). Two uses:

* **Arguments.** ``taga_envs.validation.real`` / ``integer`` / ``flag`` / ``choice`` (what
  the model and the env constructors call) are these checks, with errors that start with
  the argument's name: ``control_dt = 0.5 is outside the allowed range (0.0, 0.2]``.
* **Config files.** A frozen dataclass deriving from :class:`Config` declares each field
  with a field constructor (:func:`number`, :func:`integer`, :func:`flag`, :func:`choice`,
  :func:`text`, :func:`nested`, :func:`listof`, :func:`optional`, :func:`anything`,
  :func:`custom`); ``Cls.from_mapping(data, source=...)`` builds it from a YAML mapping,
  recursively, refusing unknown and missing keys. Every error is a :class:`ConfigError`
  (a ``ValueError``) naming the file and the dotted key:
  ``configs/train/x.yaml: ppo.learning_rate: -1 is outside the allowed range [1e-08, 1.0]``.
  Constructing the dataclass directly runs the same checks (errors then read
  ``Cls.field = value ...``).

The rules, the same everywhere: bools are not numbers (``True`` is refused as a speed);
numpy scalars are (``np.float32(0.02)``, ``np.int64(500)``); numbers are finite; a range
is compared exactly (an int beyond 2**53 is not rounded into it); integers beyond the
float range give a ``ValueError``, never an ``OverflowError``.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

__all__ = [
    "REAL_TYPES", "Config", "ConfigError", "InputTypeError", "anything", "build", "check_choice",
    "check_flag", "check_integer", "check_keys", "check_mapping", "check_number", "choice", "custom",
    "describe", "draw_range", "flag", "integer", "is_bool", "join", "keys", "listof", "nested", "number",
    "optional", "plain", "required_keys", "show", "text",
]

REAL_TYPES = (int, float, np.integer, np.floating)
"""Python and numpy real scalars (``bool`` and ``np.bool_`` are refused separately)."""
_SHOW_CHARS = 80
_EXPONENT = re.compile(r"[-+]?\d+(\.\d*)?[eE][-+]?\d+")
T = TypeVar("T")


class InputTypeError(TypeError, ValueError):
    """An input of the wrong type. Both a ``TypeError`` and a ``ValueError``."""


def show(value: Any) -> str:
    """A short ``repr`` for error messages (huge ints and long reprs are abbreviated)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"an integer of {value.bit_length()} bits"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a broken __repr__ must not hide the real error
        text = f"<{type(value).__name__}>"
    return text if len(text) <= _SHOW_CHARS else text[:_SHOW_CHARS - 3] + "..."


def describe(value: Any) -> str:
    """``show(value)`` and its type: ``'high' (str)``."""
    return f"{show(value)} ({type(value).__name__})"


def join(path: str, key: str | int) -> str:
    """``path.key`` or ``path[key]`` (an int key)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


class ConfigError(ValueError):
    """A bad value: ``source: path: detail``.

    ``path`` is the dotted key inside the configuration (``ppo.policy_kwargs.net_arch[1]``),
    ``source`` the file (or ``"<dict>"``) when known, ``detail`` what is wrong. ``type_error``
    marks a value of the wrong type; ``value_first`` a detail that starts with the value
    (``-1 is outside ...``), so that an argument error reads ``name = -1 is outside ...``.
    """

    def __init__(self, path: str, detail: str, source: str | None = None, *, type_error: bool = False,
                 value_first: bool = False) -> None:
        self.path = path
        self.detail = detail
        self.source = source
        self.type_error = type_error
        self.value_first = value_first
        super().__init__(": ".join([*(p for p in (source, path) if p), detail]))

    def _copy(self, path: str, source: str | None) -> ConfigError:
        return type(self)(path, self.detail, source, type_error=self.type_error, value_first=self.value_first)

    def under(self, prefix: str) -> ConfigError:
        """The same error with ``prefix`` prepended to its path (``[2]`` joins without a dot)."""
        if not self.path:
            path = prefix
        elif self.path.startswith("[") or not prefix:
            path = prefix + self.path
        else:
            path = f"{prefix}.{self.path}"
        return self._copy(path, self.source)

    def in_source(self, source: str | None) -> ConfigError:
        """The same error attributed to ``source``."""
        return self._copy(self.path, source)

    def for_argument(self, name: str) -> ValueError:
        """The error as a function argument's: ``name.path = value ...`` (``InputTypeError``
        for a wrong type, else ``ValueError``)."""
        where = self.under(name).path if name else self.path
        text = f"{where} = {self.detail}" if self.value_first else f"{where} {self.detail}"
        return (InputTypeError if self.type_error else ValueError)(text)


def is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def _bound(low: Any, high: Any, low_open: bool, high_open: bool) -> str:
    """The allowed values in words: ``the allowed range (0, 1]``, ``>= 0`` or ``<= 5``."""
    has_low = low is not None and low != -math.inf
    has_high = high is not None and high != math.inf
    if has_low and has_high:
        return f"the allowed range {'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}"
    if has_low:
        return f"{'>' if low_open else '>='} {low}"
    return f"{'<' if high_open else '<='} {high}"


def _outside(value: Any, low: Any, high: Any, low_open: bool = False, high_open: bool = False) -> ConfigError:
    has_low = low is not None and low != -math.inf
    has_high = high is not None and high != math.inf
    verb = "is outside" if has_low and has_high else "must be"
    return ConfigError("", f"{show(value)} {verb} {_bound(low, high, low_open, high_open)}", value_first=True)


def check_number(value: Any, low: float = -math.inf, high: float = math.inf, *, low_open: bool = False,
                 high_open: bool = False) -> float:
    """``value`` as a finite float within the range, else a path-less :class:`ConfigError`."""
    if is_bool(value) or not isinstance(value, REAL_TYPES):
        hint = ""
        if isinstance(value, str) and _EXPONENT.fullmatch(value.strip()):
            hint = " (YAML reads 1e-3 as a string: write 1.0e-3)"
        raise ConfigError("", f"must be a real number, got {describe(value)}{hint}", type_error=True)
    try:
        number = float(value)
    except OverflowError:
        raise ConfigError("", f"{show(value)} is beyond the float range", value_first=True) from None
    if not math.isfinite(number):
        raise ConfigError("", f"must be a finite number, got {show(value)}")
    exact = int(value) if isinstance(value, (int, np.integer)) else number  # ints compare exactly
    below = exact <= low if low_open else exact < low
    above = exact >= high if high_open else exact > high
    if below or above:
        raise _outside(value, low, high, low_open, high_open)
    return number


def check_integer(value: Any, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int within ``[low, high]`` (floats and bools refused)."""
    if is_bool(value) or not isinstance(value, (int, np.integer)):
        raise ConfigError("", f"must be an integer, got {describe(value)}", type_error=True)
    number = int(value)
    if (low is not None and number < low) or (high is not None and number > high):
        raise _outside(number, low, high)
    return number


def check_flag(value: Any) -> bool:
    """``value`` as a bool; only ``True``/``False`` (and numpy bools) are flags."""
    if not is_bool(value):
        raise ConfigError("", f"must be a bool (true or false), got {describe(value)}", type_error=True)
    return bool(value)


def check_choice(value: Any, options: Sequence[Any]) -> Any:
    """The option equal to ``value`` (compared by type and equality)."""
    for option in options:
        if isinstance(value, type(option)) and not is_bool(value) and value == option:
            return option
    raise ConfigError("", f"must be one of {tuple(options)}, got {show(value)}")


# ---------------------------------------------------------------------------------------------------------
# Checks: callables ``check(value) -> value`` that raise a path-less ConfigError


@dataclass(frozen=True)
class Number:
    """A finite real in a range (ends closed unless told)."""

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False

    def __call__(self, value: Any) -> float:
        return check_number(value, self.low, self.high, low_open=self.low_open, high_open=self.high_open)


@dataclass(frozen=True)
class Integer:
    """An int in ``[low, high]``."""

    low: int | None = None
    high: int | None = None

    def __call__(self, value: Any) -> int:
        return check_integer(value, self.low, self.high)


@dataclass(frozen=True)
class Flag:
    def __call__(self, value: Any) -> bool:
        return check_flag(value)


@dataclass(frozen=True)
class Choice:
    options: tuple[Any, ...]

    def __call__(self, value: Any) -> Any:
        return check_choice(value, self.options)


@dataclass(frozen=True)
class Text:
    """A string; ``nonempty`` refuses blank ones, ``forbid`` lists refused characters."""

    nonempty: bool = False
    forbid: str = ""

    def __call__(self, value: Any) -> str:
        if not isinstance(value, str):
            raise ConfigError("", f"must be a string, got {describe(value)}", type_error=True)
        if self.nonempty and not value.strip():
            raise ConfigError("", f"must be a non-empty string, got {show(value)}")
        bad = [c for c in self.forbid if c in value]
        if bad:
            raise ConfigError("", f"must not contain {bad[0]!r}, got {show(value)}")
        return value


@dataclass(frozen=True)
class Nested:
    """A config dataclass (or any dataclass), given as itself or as a mapping of its fields."""

    cls: type

    def __call__(self, value: Any) -> Any:
        if isinstance(value, self.cls):
            return value
        return build(self.cls, value)


@dataclass(frozen=True)
class ListOf:
    """A list (stored as a tuple) of items that pass ``item``, ``min_len`` to ``max_len`` of them."""

    item: Callable[[Any], Any]
    min_len: int = 0
    max_len: int | None = None

    def __call__(self, value: Any) -> tuple[Any, ...]:
        if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, (list, tuple)):
            kind = "a non-empty list" if self.min_len == 1 else "a list"
            raise ConfigError("", f"must be {kind}, got {describe(value)}", type_error=True)
        if len(value) < self.min_len:
            raise ConfigError("", f"must be a non-empty list, got {show(value)}" if self.min_len == 1
                              else f"must have at least {self.min_len} items, got {len(value)}")
        if self.max_len is not None and len(value) > self.max_len:
            raise ConfigError("", f"{len(value)} items; at most {self.max_len} allowed")
        out = []
        for i, item in enumerate(value):
            try:
                out.append(self.item(item))
            except ConfigError as err:
                raise err.under(f"[{i}]") from None
        return tuple(out)


@dataclass(frozen=True)
class Optional:
    """``None`` or a value that passes ``inner``."""

    inner: Callable[[Any], Any]

    def __call__(self, value: Any) -> Any:
        return None if value is None else self.inner(value)


@dataclass(frozen=True)
class Anything:
    """Any value: its consumer checks it (an env constructor, a terrain parser)."""

    def __call__(self, value: Any) -> Any:
        return value


@dataclass(frozen=True)
class Custom:
    """A hand-written check: ``func(value) -> value``, raising a path-less :class:`ConfigError`."""

    func: Callable[[Any], Any]
    text: str = ""

    def __call__(self, value: Any) -> Any:
        return self.func(value)


def draw_range(value: Any, check: Callable[[Any], float] = check_number) -> tuple[float, float, bool]:
    """A curriculum draw: a number ``x`` -> ``(x, x, False)``, ``[low, high]`` -> ``(low, high, True)``."""
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise ConfigError("", f"a range must be [low, high], got {show(value)}")
        ends = []
        for i, end in enumerate(value):
            try:
                ends.append(check(end))
            except ConfigError as err:
                raise err.under(f"[{i}]") from None
        if ends[0] > ends[1]:
            raise ConfigError("", f"range [{ends[0]}, {ends[1]}] has low > high")
        return ends[0], ends[1], True
    number = check(value)
    return number, number, False


# ---------------------------------------------------------------------------------------------------------
# Field constructors: a dataclass field whose metadata carries its check


def _field(check: Callable[[Any], Any], default: Any, doc: str, **meta: Any) -> Any:
    metadata = {"check": check, "doc": doc, **meta}
    if isinstance(default, (list, dict, set)):
        value = default
        return dataclasses.field(default_factory=lambda: _copy_plain(value), metadata=metadata)
    if isinstance(default, type) and dataclasses.is_dataclass(default):
        return dataclasses.field(default_factory=default, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def _copy_plain(value: Any) -> Any:
    import copy

    return copy.deepcopy(value)


MISSING: Any = dataclasses.MISSING
"""The default of a required field."""


def number(low: float = -math.inf, high: float = math.inf, *, default: Any = MISSING, low_open: bool = False,
           high_open: bool = False, doc: str = "") -> Any:
    """A float field in a range (numpy scalars accepted, bools refused)."""
    return _field(Number(low, high, low_open, high_open), default, doc)


def integer(low: int | None = None, high: int | None = None, *, default: Any = MISSING, doc: str = "") -> Any:
    """An int field in ``[low, high]``."""
    return _field(Integer(low, high), default, doc)


def flag(default: Any = MISSING, *, doc: str = "") -> Any:
    """A bool field."""
    return _field(Flag(), default, doc)


def choice(*options: Any, default: Any = MISSING, doc: str = "") -> Any:
    """A field whose value is one of ``options``."""
    return _field(Choice(tuple(options)), default, doc)


def text(default: Any = MISSING, *, nonempty: bool = False, forbid: str = "", doc: str = "") -> Any:
    """A string field."""
    return _field(Text(nonempty, forbid), default, doc)


def nested(cls: type, *, doc: str = "") -> Any:
    """A field holding a (config) dataclass, defaulting to ``cls()``; a mapping builds one."""
    return _field(Nested(cls), cls, doc)


def listof(item: Any, *, default: Any = MISSING, min_len: int = 0, max_len: int | None = None,
           doc: str = "") -> Any:
    """A list field (stored as a tuple); ``item`` is a check or another field constructor's field."""
    return _field(ListOf(_check_of(item), min_len, max_len), default, doc)


def optional(inner: Any, *, default: Any = None, omit_none: bool = False, doc: str = "") -> Any:
    """A field that may be null. ``omit_none``: :meth:`Config.to_dict` leaves it out while it
    is ``None`` (a key the user did not give, so that its consumer's own default applies)."""
    return _field(Optional(_check_of(inner)), default, doc, omit_none=omit_none)


def anything(default: Any = MISSING, *, doc: str = "", **meta: Any) -> Any:
    """A field of any value (checked by its consumer)."""
    return _field(Anything(), default, doc, **meta)


def custom(func: Callable[[Any], Any], *, default: Any = MISSING, text: str = "", doc: str = "") -> Any:
    """A field with a hand-written check ``func(value) -> value``."""
    return _field(Custom(func, text), default, doc)


def _check_of(spec: Any) -> Callable[[Any], Any]:
    if isinstance(spec, dataclasses.Field):
        return spec.metadata["check"]
    return spec


# ---------------------------------------------------------------------------------------------------------
# Config dataclasses


def keys(cls: type) -> tuple[str, ...]:
    """The keys a mapping for dataclass ``cls`` may hold (its ``init`` fields)."""
    return tuple(f.name for f in dataclasses.fields(cls) if f.init)


def _required(f: dataclasses.Field) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def required_keys(cls: type) -> tuple[str, ...]:
    """The keys a mapping for dataclass ``cls`` must hold (fields without a default)."""
    return tuple(f.name for f in dataclasses.fields(cls) if f.init and _required(f))


def check_mapping(value: Any) -> Mapping[str, Any]:
    """``value`` if it is a mapping."""
    if not isinstance(value, Mapping):
        raise ConfigError("", f"must be a mapping, got {describe(value)}", type_error=True)
    return value


def check_keys(data: Any, allowed: Sequence[str], required: Sequence[str] = ()) -> Mapping[str, Any]:
    """``data`` if it is a mapping with no key outside ``allowed`` and every ``required`` one."""
    check_mapping(data)
    for key in data:
        if key not in allowed:
            raise ConfigError(join("", str(key)), f"unknown key (allowed: {', '.join(allowed)})")
    for key in required:
        if key not in data:
            raise ConfigError(key, "missing required key")
    return data


def _check_keys(cls: type, data: Any) -> None:
    check_keys(data, keys(cls), required_keys(cls))


def build(cls: type[T], data: Any, source: str | None = None) -> T:
    """Dataclass ``cls`` from a mapping of its fields, recursively: unknown and missing keys
    and bad values raise :class:`ConfigError` naming ``source`` and the dotted key.

    A :class:`Config` is checked field by field; another dataclass (``RewardWeights``) is
    constructed, its ``ValueError`` reported under the key path."""
    try:
        _check_keys(cls, data)
        if issubclass(cls, Config):
            obj = cls.__new__(cls)
            for f in dataclasses.fields(cls):
                if f.name in data:
                    value = data[f.name]
                elif f.default_factory is not dataclasses.MISSING:
                    value = f.default_factory()
                else:
                    value = f.default
                object.__setattr__(obj, f.name, value)
            obj._validate()
            return obj
        try:
            return cls(**data)
        except (TypeError, ValueError) as err:
            raise ConfigError("", str(err), type_error=isinstance(err, TypeError)) from None
    except ConfigError as err:
        raise err.in_source(source) if source is not None else err from None


class Config:
    """Base of config dataclasses (decorate the subclass with ``@dataclass(frozen=True)``).

    Fields declared with this module's field constructors are checked (and converted: a
    numpy float becomes a float, a list a tuple) on construction and by :meth:`from_mapping`;
    ``_check_together`` is the hook for rules between fields (raise ``ConfigError(path, detail)``).
    """

    def __post_init__(self) -> None:
        try:
            self._validate()
        except ConfigError as err:
            raise self._argument_error(err) from None

    def _validate(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            check = f.metadata.get("check")
            if check is None:
                continue
            try:
                value = check(getattr(self, f.name))
            except ConfigError as err:
                raise err.under(f.name) from None
            object.__setattr__(self, f.name, value)
        self._check_together()

    def _check_together(self) -> None:
        """Rules between fields; the default has none."""

    def _argument_error(self, err: ConfigError) -> Exception:
        """The error direct construction raises: ``Cls.field = value ...``."""
        return err.for_argument(type(self).__name__)

    @classmethod
    def from_mapping(cls: type[T], data: Any, source: str | None = "<dict>") -> T:
        """The config from a mapping (parsed YAML); errors name ``source`` and the dotted key."""
        return build(cls, data, source)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (dicts, lists, floats) that :meth:`from_mapping` reads back; ``omit_none``
        fields still ``None`` are left out."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            if value is None and f.metadata.get("omit_none"):
                continue
            out[f.name] = plain(value)
        return out


def plain(value: Any) -> Any:
    """``value`` as YAML-safe plain data: configs and dataclasses as dicts, tuples as lists."""
    if isinstance(value, Config):
        return value.to_dict()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, Mapping):
        return {k: plain(v) for k, v in value.items()}
    return value
