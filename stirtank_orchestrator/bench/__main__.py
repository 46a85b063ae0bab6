"""``python -m stirtank_orchestrator.bench`` (what ``make bench`` runs)."""

from stirtank_orchestrator.bench.suite import main

main()
