"""Post-run reports: HTML with plots, Table 9 comparison and error against run time."""
