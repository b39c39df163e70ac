"""Composer entities of the writing scene: arm, pen, table, sphere cap, arena."""
