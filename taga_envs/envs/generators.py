"""The vector env's per-env generators, made in bulk and only when first drawn from.

Env i's generator is Gymnasium's ``seeding.np_random(seed + i)[0]``: ``Generator(PCG64(
SeedSequence(seed + i)))``. Made one by one, the seed sequence's hashing (numpy calls on
one-word arrays) makes that most of a seeded reset of envs that draw (init noise, a
callable terrain, a curriculum). ``seeded_generators`` hashes all seeds at once with the
same uint32 arithmetic as ``numpy.random.SeedSequence`` and hands each ``PCG64`` its four
state words ready-made: the generators' states, and so every draw, are bit for bit
Gymnasium's. Best of 3 on the 2-core machine beside other work:

| making 65,536 seeded generators | seconds |
|---|---|
| ``seeding.np_random(s)`` one by one | 1.67 |
| ``seeded_generators(seeds)`` | 0.52 |
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.utils import seeding
from numpy.random.bit_generator import ISpawnableSeedSequence

# numpy.random.SeedSequence's constants (pool of 4 uint32 words, 16-bit xor shifts).
_POOL = 4
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_MULT_L, _MIX_MULT_R = 0xCA01F9DD, 0x4973F715
_MASK32 = 0xFFFFFFFF
_BULK_SEED_MAX = 2**128 - 1
"""Seeds up to this (at most 4 entropy words) hash in bulk; larger ones one by one."""


def _hash_constants(count: int, init: int, mult: int) -> list[int]:
    """The successive hash constants ``init * mult**t`` (mod 2**32), t = 1..count: they
    do not depend on the data, so every seed of a batch uses the same ones."""
    out, value = [], init
    for _ in range(count):
        value = (value * mult) & _MASK32
        out.append(value)
    return out


_CONST_A = _hash_constants(_POOL + _POOL * (_POOL - 1), _INIT_A, _MULT_A)
_CONST_B = _hash_constants(2 * _POOL, _INIT_B, _MULT_B)
_PREV_A = [_INIT_A, *_CONST_A[:-1]]  # the constant each hashmix xors in before multiplying
_PREV_B = [_INIT_B, *_CONST_B[:-1]]


def _hashmix(value: np.ndarray, step: int) -> np.ndarray:
    value = (value ^ np.uint32(_PREV_A[step])) * np.uint32(_CONST_A[step])
    return value ^ (value >> np.uint32(16))


def _mix(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    result = np.uint32(_MIX_MULT_L) * x - np.uint32(_MIX_MULT_R) * y
    return result ^ (result >> np.uint32(16))


def _pcg64_words(seeds: np.ndarray) -> np.ndarray:
    """``SeedSequence(s).generate_state(4, np.uint64)`` of every seed in ``seeds (k, 4)``
    (each seed's little-endian uint32 entropy words, zero-padded): ``(k, 4)`` uint64."""
    with np.errstate(over="ignore"):
        pool = [_hashmix(seeds[:, i], i) for i in range(_POOL)]
        step = _POOL
        for src in range(_POOL):
            for dst in range(_POOL):
                if src != dst:
                    pool[dst] = _mix(pool[dst], _hashmix(pool[src], step))
                    step += 1
        state = np.empty((len(seeds), 2 * _POOL), dtype=np.uint32)
        for i in range(2 * _POOL):
            value = (pool[i % _POOL] ^ np.uint32(_PREV_B[i])) * np.uint32(_CONST_B[i])
            state[:, i] = value ^ (value >> np.uint32(16))
    return state.astype("<u4").view("<u8").astype(np.uint64)


class _HashedSeedSequence(ISpawnableSeedSequence):
    """``SeedSequence(seed)`` whose state words for ``PCG64`` are already hashed; anything
    else (another ``generate_state``, ``spawn``) goes to a real ``SeedSequence(seed)``."""

    __slots__ = ("entropy", "_words", "_real")

    def __init__(self, entropy: int, words: np.ndarray) -> None:
        self.entropy = entropy
        self._words = words
        self._real: np.random.SeedSequence | None = None

    def _sequence(self) -> np.random.SeedSequence:
        if self._real is None:
            self._real = np.random.SeedSequence(self.entropy)
        return self._real

    def generate_state(self, n_words: int, dtype: Any = np.uint32) -> np.ndarray:
        if n_words == 4 and np.dtype(dtype) == np.uint64 and self._real is None:
            return self._words
        return self._sequence().generate_state(n_words, dtype)

    def spawn(self, n_children: int) -> list[np.random.SeedSequence]:
        return self._sequence().spawn(n_children)

    def __reduce__(self) -> tuple[Any, ...]:
        return (_HashedSeedSequence, (self.entropy, self._words))


def seeded_generators(seeds: Sequence[int]) -> list[np.random.Generator]:
    """``[seeding.np_random(s)[0] for s in seeds]`` bit for bit (seeds: ints >= 0), the
    seed hashing done for all at once."""
    bulk = [j for j, s in enumerate(seeds) if s <= _BULK_SEED_MAX]
    entropy = np.zeros((len(bulk), _POOL), dtype=np.uint32)
    values = [int(seeds[j]) for j in bulk]
    for word in range(_POOL):
        entropy[:, word] = [(v >> (32 * word)) & _MASK32 for v in values]
    words = _pcg64_words(entropy)
    out: list[np.random.Generator | None] = [None] * len(seeds)
    for row, j in enumerate(bulk):
        out[j] = np.random.Generator(np.random.PCG64(_HashedSeedSequence(values[row], words[row].copy())))
    for j, s in enumerate(seeds):
        if out[j] is None:
            out[j] = seeding.np_random(int(s))[0]
    return out  # type: ignore[return-value]


class EnvGenerators:
    """The envs' generators, each made when first drawn from: an env whose reset draws
    nothing (no noise, a fixed terrain, no curriculum) never needs one. An entry is a
    ``Generator``, or the seed it will be made from (None: fresh entropy); made later it
    is the same generator. ``make`` makes those of many envs at once."""

    def __init__(self, n: int) -> None:
        self._items: list[np.random.Generator | int | None] = [None] * n

    def __len__(self) -> int:
        return len(self._items)

    def __getitem__(self, i: int) -> np.random.Generator:
        item = self._items[i]
        if not isinstance(item, np.random.Generator):
            item = self._items[i] = seeding.np_random(item)[0]
        return item

    def __setitem__(self, i: int, generator: np.random.Generator) -> None:
        self._items[i] = generator

    def __iter__(self) -> Any:
        return (self[i] for i in range(len(self._items)))

    def seed(self, envs: list[int], seeds: list[int | None]) -> None:
        """Env ``envs[j]``'s generator becomes ``seeding.np_random(seeds[j])`` (made when
        first used); a None seed leaves that env's generator going on."""
        items = self._items
        for i, seed in zip(envs, seeds, strict=True):
            if seed is not None:
                items[i] = seed

    def make(self, envs: list[int]) -> None:
        """Make the generators of ``envs`` not made yet, the seeded ones in bulk."""
        items = self._items
        seeded = [i for i in envs if isinstance(items[i], int)]
        for i, generator in zip(seeded, seeded_generators([items[i] for i in seeded]), strict=True):
            items[i] = generator
