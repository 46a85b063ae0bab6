"""Results written where users open them: ParaView/VTK series of the beads and the liquid."""
