"""The toolchain doctor: what OpenFOAM, LIGGGHTS, MPI, Slurm and rendering this machine
has, each with the fix when missing."""
