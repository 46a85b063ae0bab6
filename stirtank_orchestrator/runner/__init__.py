"""Running OpenFOAM tools and the coupled solver as local processes, checkpoints, progress
lines and the case lock (Slurm arrays of whole cases: ``stirtank_orchestrator.sweep``)."""
