/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::packingLimiter

Description
    Keeps every cell's solid fraction at or below alphaMax by passing the
    excess solid volume on to face neighbours, sweep after sweep, so that
    no cell holds more solid than it can. Why: where cells are smaller than
    a bead (the 2 mm thick blades, baffles and shaft of the thesis tank)
    the void-fraction model puts a bead's volume into cells that cannot
    hold it, and the raw void fraction goes negative; clipping it at the
    fluid's lower bound would throw that volume away. Here it is kept
    (the sum over the mesh is unchanged to round-off) and lands in the
    nearest cells with room, which is where the bead really sits once the
    cells are seen at the bead's own scale.

    Each sweep gives a cell's excess to its face neighbours in proportion
    to their free room (or, when all are full, their volume, so it moves
    on in the next sweep). Coupled faces (processor, cyclic) carry their
    share to the other side, so the result does not depend on the
    decomposition's count of sweeps beyond round-off of the sums.

    A no-op (one global max) on meshes whose cells all hold their beads.

\*---------------------------------------------------------------------------*/

#ifndef packingLimiter_H
#define packingLimiter_H

#include "fvCFD.H"

namespace Foam
{

class packingLimiter
{
    const fvMesh& mesh_;

    //- Largest solid fraction a cell may hold
    const scalar alphaMax_;

    //- Sweeps before giving up (the stability check then sees the rest)
    const label maxSweeps_;

    //- Sweeps used and volume moved by the last call (for the log)
    mutable label lastSweeps_;
    mutable scalar lastMoved_;

    //- One sweep: returns the global volume that was over the cap
    scalar sweep(scalarField& solidVolume) const;

public:

    packingLimiter(const fvMesh& mesh, scalar alphaMax, label maxSweeps = 100);

    //- Cap solidVolume [m^3 per cell] at alphaMax V, excess passed on
    void limit(scalarField& solidVolume) const;

    label lastSweeps() const
    {
        return lastSweeps_;
    }

    scalar lastMoved() const
    {
        return lastMoved_;
    }
};

} // namespace Foam

#endif
