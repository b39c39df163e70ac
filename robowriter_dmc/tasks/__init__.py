"""Composer tasks: writing on a surface, and what they record of the pen tip."""
