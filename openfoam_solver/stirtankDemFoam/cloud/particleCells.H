/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::particleCells

Description
    Which local cell holds each bead this rank sees, refreshed every
    coupling step, and the counts the stability checks read: beads in the
    box, those with non-finite state, and those no rank holds (lost).

    Each rank looks for its own LIGGGHTS atoms in its cells, from the cell
    it last held the bead in (a bead moves a small part of a cell per step).
    One it does not hold goes to the ranks whose bounding box holds it
    (demExchange::handOver); they say which they took. A bead no rank took
    that is within its radius of a wall (pressed into it, a faceted wall, a
    frozen MRF blade its DEM twin has left) goes to the cell of the nearest
    wall face on the rank whose face is nearest, so it is held exactly once.
    Only those few are seen by every rank.

\*---------------------------------------------------------------------------*/

#ifndef particleCells_H
#define particleCells_H

#include "particleLocator.H"
#include "demExchange.H"
#include "Map.H"

namespace Foam
{

class particleCells
{
    const particleLocator& locator_;
    //- Per bead this rank sees (demExchange order): local cell, or -1
    labelList cells_;
    //- The beads held here at the last step: tags (ascending) and cells
    labelList lastTags_;
    labelList lastCells_;
    label nParticles_;
    label nLost_;
    label nNonFinite_;

    //- The cell this rank held the bead in at the last step, or -1
    label lastCell(const label tag) const;

    //- The bead's cell here, from its last cell when it had one here
    label find(const point& x, const label last) const;

    //- Own beads in unclaimed that no rank found, within their radius of a
    //  wall: to the nearest wall face's cell on one rank (a bead of another
    //  rank is appended to beads there). Returns how many were placed (all
    //  ranks); names a few of the rest in the log
    label placeAtWalls(demExchange& beads, const labelList& unclaimed);

public:

    explicit particleCells(const particleLocator& locator);

    //- Find the cell of every bead (as last pulled), handing over those in
    //  another rank's cells
    void locate(demExchange& beads);

    //- Local cell of bead k of beads, -1 if another rank holds it or none
    label operator[](const label k) const { return cells_[k]; }
    const labelList& cells() const { return cells_; }

    label nParticles() const { return nParticles_; }
    label nLost() const { return nLost_; }
    label nNonFinite() const { return nNonFinite_; }
};

} // namespace Foam

#endif
