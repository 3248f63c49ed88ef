"""Mechanical energy of a biped from its generalized coordinates (docs/model.md)."""

from __future__ import annotations

import numpy as np

from .params import BipedParams


def mechanical_energy(state: np.ndarray, params: BipedParams) -> dict[str, np.ndarray]:
    """Kinetic, gravitational and knee-stop spring energy (J) of states ``(T, 36)``.

    Kinetic energy is 1/2 qd^T M(q) qd with the appendix's mass matrix; potential
    energy is measured from y = 0; the knee stop stores 1/2 kk (x5 - x11)^2 while the
    knee is hyperextended. Returns a dict with ``kinetic``, ``potential``,
    ``knee_stop`` and ``total``, each ``(T,)``.
    """
    s = np.atleast_2d(np.asarray(state, dtype=np.float64))
    b = params.body
    m1, m2, l1, l2, g = b.thigh_mass, b.shank_mass, b.thigh_length, b.shank_length, b.gravity
    MT = b.total_mass
    KA, KB = l1 * (0.5 * m1 + m2), 0.5 * m2 * l2
    JA, JB, KC = m1 * l1 * l1 / 3 + m2 * l1 * l1, m2 * l2 * l2 / 3, 0.5 * m2 * l1 * l2
    Vx, Vy = s[:, 6], s[:, 7]
    kinetic = 0.5 * MT * (Vx * Vx + Vy * Vy)
    potential = MT * g * s[:, 1]
    knee_stop = np.zeros(len(s))
    for a_col, b_col in ((2, 3), (4, 5)):
        a, bb = s[:, a_col], s[:, b_col]
        ad, bd = s[:, a_col + 6], s[:, b_col + 6]
        # G columns: KA u'(a), KB u'(b) with u'(t) = (-sin t, -cos t).
        kinetic += Vx * (-KA * np.sin(a) * ad - KB * np.sin(bb) * bd)
        kinetic += Vy * (-KA * np.cos(a) * ad - KB * np.cos(bb) * bd)
        kinetic += 0.5 * (JA * ad * ad + 2 * KC * np.cos(a - bb) * ad * bd + JB * bd * bd)
        potential -= g * (KA * np.sin(a) + KB * np.sin(bb))
        ext = np.maximum(a - bb, 0.0)
        knee_stop += 0.5 * params.joints.knee_stop_stiffness * ext * ext
    return {"kinetic": kinetic, "potential": potential, "knee_stop": knee_stop,
            "total": kinetic + potential + knee_stop}
