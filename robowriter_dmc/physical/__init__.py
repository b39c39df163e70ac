"""The physical pen and surface: brush, sprung nib and force control, a surface that moved, and finding the sheet."""
