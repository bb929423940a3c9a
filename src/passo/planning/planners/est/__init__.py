"""Expansive trees: EST and SBL."""
