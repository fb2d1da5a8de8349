"""FAT-style HTML reports, plots and run comparison, made from run records and logs only."""
