"""Shared test settings: tolerances live with the scenes; this only fixes the import path."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
