"""The observation layouts of the envs as data: one spec, read by everything else.

``BIPED_OBSERVATION`` lists the 62 columns of ``TagaBiped-v0`` (and of the vector env),
``PAIR_OBSERVATION`` the 71 of ``taga_pair_v0`` (the biped's 62, then 9 pair columns).
From them come the fast path's column offsets (``envs.fastpath.assemble_observation``),
the observation tables of the ``TagaBipedEnv`` and ``TagaPairEnv`` docstrings, the
pair env's extra columns and the indices equation (5) reads
(``agents.analytic_coupler.DX_INDEX`` / ``DV_INDEX``).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from ..model.fields import LINKS, NEURONS


@dataclass(frozen=True)
class ObsEntry:
    """One block of observation columns: ``name``, first column ``start``, ``size``
    columns, ``unit`` and ``meaning`` (the docstring table's text)."""

    name: str
    start: int
    size: int
    unit: str
    meaning: str

    @property
    def columns(self) -> slice:
        """The block's columns as a slice of an observation."""
        return slice(self.start, self.start + self.size)

    @property
    def index_text(self) -> str:
        """``"7"`` or ``"7-10"``: the columns as the docstring table writes them."""
        last = self.start + self.size - 1
        return str(self.start) if self.size == 1 else f"{self.start}-{last}"


class ObservationSpec:
    """Consecutive ``ObsEntry`` blocks built from ``(name, size, unit, meaning)`` tuples,
    so that every column belongs to exactly one entry."""

    def __init__(self, blocks: Sequence[tuple[str, int, str, str]], first: int = 0) -> None:
        entries, start = [], first
        for name, size, unit, meaning in blocks:
            entries.append(ObsEntry(name, start, size, unit, meaning))
            start += size
        names = [e.name for e in entries]
        if len(set(names)) != len(names):
            raise ValueError(f"observation entry names repeat: {names}")
        self.entries: tuple[ObsEntry, ...] = tuple(entries)
        self.first = first
        self.size = start
        """Columns up to the end of the last entry (the observation length)."""

    def __iter__(self) -> Iterator[ObsEntry]:
        return iter(self.entries)

    def __getitem__(self, name: str) -> ObsEntry:
        for entry in self.entries:
            if entry.name == name:
                return entry
        raise KeyError(name)

    def start(self, name: str) -> int:
        """First column of entry ``name``."""
        return self[name].start

    def table(self, head: Sequence[tuple[str, str, str]] = ()) -> str:
        """The Markdown table of the docstring (``| index | observation | unit |``), with
        ``head`` rows ``(index, observation, unit)`` first (the pair env's "0-61")."""
        lines = ["| index | observation | unit |", "|---|---|---|"]
        lines += [f"| {i} | {m} | {u} |" for i, m, u in head]
        lines += [f"| {e.index_text} | {e.meaning} | {e.unit} |" for e in self.entries]
        return "\n".join(lines)


BIPED_OBSERVATION = ObservationSpec((
    ("hip_height", 1, "m", "hip height above the terrain under it"),
    ("hip_velocity", 2, "m/s", "hip velocity x, y"),
    ("link_angles", 4, "rad", "link angles - pi/2: thigh R, shank R, thigh L, shank L"),
    ("link_rates", 4, "rad/s", "their angular velocities"),
    ("knee_angles", 2, "rad", "knee angle (thigh - shank) R, L; > 0 hyperextended"),
    ("ankle_heights", 2, "m", "ankle height above the terrain R, L"),
    ("contacts", 2, "0/1", "ankle contact R, L"),
    ("neuron_outputs", NEURONS, "-", "neuron outputs y_1..y_12"),
    ("adaptation", NEURONS, "-", "adaptation v_1..v_12"),
    ("u0", 1, "-", "current u0"),
    ("gain_factors", 8, "-", "current gain factors on a1..a8"),
    ("hip_drives", 2, "-", "current hip drives R, L"),
    ("terrain_profile", 10, "m",
     "terrain height 0.3, 0.6, ..., 3.0 m ahead of the hip, relative to under it"),
))
"""The 62 columns of ``TagaBiped-v0``'s observation."""

PAIR_EXTRA = ObservationSpec((
    ("hip_distance", 1, "m", "other's hip x - own hip x"),
    ("hip_speed_difference", 1, "m/s", "other's hip x velocity - own"),
    ("other_right_touchdown_age", 1, "s", "time since the other's last right touchdown"),
    ("other_left_touchdown_age", 1, "s", "time since the other's last left touchdown"),
    ("own_phase", 1, "cycles",
     "own step phase: time since own last right touchdown / own last stride period"),
    ("pulse_right", 1, "-", "pulse input now on own right hip flexor (neuron 1)"),
    ("pulse_left", 1, "-", "pulse input now on own left hip flexor (neuron 3)"),
    ("u0_hip", 1, "-", "own u0_hip"),
    ("interaction_on", 1, "0/1",
     "interaction on: pulses sent and actions applied (from ``interaction_start``)"),
), first=BIPED_OBSERVATION.size)
"""The pair env's columns after the biped's 62 (62-70)."""

PAIR_OBS_SIZE = PAIR_EXTRA.size
"""Length of a ``taga_pair_v0`` observation (71)."""
PAIR_OWN_ROW = (f"0-{BIPED_OBSERVATION.size - 1}",
                f"own biped: the {BIPED_OBSERVATION.size} columns of ``TagaBiped-v0`` "
                "(41: u0, 42-49: gains, 1)",
                "see there")
"""The pair table's first row: the own biped's columns."""

STATE_INPUTS: tuple[str, ...] = ("hip_y", "hip_vx", "hip_vy", *LINKS, *(f"{link}_rate" for link in LINKS),
                                 *(f"u_{k + 1}" for k in range(NEURONS)),
                                 *(f"v_{k + 1}" for k in range(NEURONS)))
"""The state fields the fast path reads, in the order of its ``S_*`` positions."""
PROBE_INPUTS = ("ankle_x_right", "ankle_y_right", "ankle_x_left", "ankle_y_left", "contact_right",
                "contact_left")
"""The probe fields the fast path reads, in the order of its ``P_*`` positions."""
FASTPATH_BLOCKS = ("hip_height", "hip_velocity", "link_angles", "link_rates", "knee_angles", "ankle_heights",
                   "contacts", "neuron_outputs", "adaptation", "u0", "gain_factors", "hip_drives",
                   "terrain_profile")
"""The observation entries in the order of the fast path's ``C_*`` positions."""


def fastpath_columns() -> list[int]:
    """First column of every ``FASTPATH_BLOCKS`` entry (``assemble_observation``'s
    ``columns``)."""
    return [BIPED_OBSERVATION.start(name) for name in FASTPATH_BLOCKS]
