"""Launching OpenFOAM tools and the coupled solver (local processes; Slurm later)."""
