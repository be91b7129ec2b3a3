"""Transition blocks of the small example specs in specs/examples/."""
