"""What a run costs: the estimate `check` prints before launch, and the measured floor
(the liquid and the beads each alone) a run is judged against."""
