"""The liquid flow before the beads: spin-up, steady start, reuse by other cases, the
impeller numbers it gives, and its time average."""
