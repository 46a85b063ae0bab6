"""``python -m stirtank_orchestrator.bench`` (what ``make bench`` runs)."""

import sys

from stirtank_orchestrator.bench.suite import main

sys.exit(main())
