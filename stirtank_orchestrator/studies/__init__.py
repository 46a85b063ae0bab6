"""The thesis tank's numerical studies: mesh independence, the coupling interval, and
the time-averaged liquid flow on each mesh level."""
