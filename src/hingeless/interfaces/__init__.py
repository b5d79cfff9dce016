"""What users touch: the command line, plots and the report."""
