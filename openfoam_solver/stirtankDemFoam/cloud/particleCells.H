/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::particleCells

Description
    Which local cell holds each bead (by tag), refreshed every coupling
    step, and the counts the stability checks read: beads in the box, those
    with non-finite state, and those no rank holds (lost).

    Every rank sees every bead. A bead is found from its last cell first (it
    moves a small part of a cell per step); one in no rank's cells that is
    within its radius of a wall (pressed into it, a faceted wall, a frozen
    MRF blade its DEM twin has left) goes to the cell of the nearest wall
    face on the rank whose face is nearest, so it is held exactly once.

\*---------------------------------------------------------------------------*/

#ifndef particleCells_H
#define particleCells_H

#include "particleLocator.H"
#include "demExchange.H"

namespace Foam
{

class particleCells
{
    const particleLocator& locator_;
    labelList cells_;
    label nParticles_;
    label nLost_;
    label nNonFinite_;

    //- How many ranks hold each bead in one of their cells (0: none)
    labelList heldAnywhere() const;

    //- Beads no rank found, within their radius of a wall: to the nearest
    //  wall face's cell on one rank. Returns how many were placed
    label placeAtWalls(const demExchange& beads);

    //- Name a few lost beads in the log, for the diagnosis
    void nameLost(const demExchange& beads) const;

public:

    explicit particleCells(const particleLocator& locator);

    //- Find the cell of every bead of beads (as last pulled)
    void locate(const demExchange& beads);

    //- Local cell of the bead with tag i + 1, -1 if another rank holds it
    //  or none does
    label operator[](const label i) const { return cells_[i]; }
    const labelList& cells() const { return cells_; }

    label nParticles() const { return nParticles_; }
    label nLost() const { return nLost_; }
    label nNonFinite() const { return nNonFinite_; }
};

} // namespace Foam

#endif
