"""One case from files to results: the liquid flow, the coupled run, resume; and the
commands (init, check, mesh, run) that drive it."""
