"""Experiments: runs of analyses, envs and agents that make the seed paper's figures."""
