"""Transition blocks of the shipped agents."""
