"""Experiments: the runs behind the seed paper's figures (the layer above ``agents``).

* ``reproduce``: ``reproduce(figure, out_dir, ...)`` runs the analyses of a figure, writes
  ``<figure>.png`` (drawn by ``taga_envs.render``) and ``<figure>.json`` (its numbers).
* ``fig8``: the two-biped runs of Fig. 8 in ``taga_pair_v0``, with the analytic coupler
  of ``agents.analytic_coupler``.
* ``report``: the documents' result tables generated from ``results/*.json`` (``taga-envs report``).
* ``numbers``: the figures' numbers as JSON (one atomic writer).
"""
