"""stirtank-orchestrator: open CFD-DEM (OpenFOAM + LIGGGHTS) for solid-liquid stirred tanks."""

__version__ = "0.1.0"
