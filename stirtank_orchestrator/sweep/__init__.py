"""Parameter sweeps: sweep files, member expansion, local and Slurm backends, resume."""
