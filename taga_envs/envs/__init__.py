"""Gymnasium / PettingZoo environments over the Taga biped kernel."""
