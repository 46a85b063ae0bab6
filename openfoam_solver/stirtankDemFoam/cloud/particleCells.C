/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "particleCells.H"
#include "Pstream.H"

Foam::particleCells::particleCells(const particleLocator& locator)
:
    locator_(locator),
    cells_(),
    nParticles_(0),
    nLost_(0),
    nNonFinite_(0)
{}


Foam::labelList Foam::particleCells::heldAnywhere() const
{
    labelList held(cells_.size(), Zero);
    forAll(cells_, i)
    {
        held[i] = cells_[i] >= 0 ? 1 : 0;
    }
    Pstream::listCombineGather(held, plusEqOp<label>());
    Pstream::listCombineScatter(held);
    return held;
}


void Foam::particleCells::locate(const demExchange& beads)
{
    const label n = beads.size();
    cells_.setSize(n, -1);  // a new tag has no last cell
    label found = 0;
    nParticles_ = 0;
    nNonFinite_ = 0;
    for (label i = 0; i < n; ++i)
    {
        if (!beads.present(i))
        {
            cells_[i] = -1;
            continue;
        }
        ++nParticles_;
        if (!beads.finite(i))
        {
            ++nNonFinite_;
            cells_[i] = -1;
            continue;
        }
        // A particle moves a small part of a cell per coupling step: its last
        // cell, or one next to it, holds it
        const point p(beads.x(i));
        const label last = cells_[i];
        cells_[i] = locator_.findNear(p, last);
        // findNear gives up on a point beyond a wall face of the last cell: a
        // bead at a blade tip (2.5 m/s, a blade cell per step) can be past the
        // thin blade in a fluid cell on its other side, so search in full
        if (cells_[i] < 0 && last >= 0)
        {
            cells_[i] = locator_.find(p, last);
        }
        if (cells_[i] >= 0)
        {
            ++found;
        }
    }
    reduce(found, sumOp<label>());
    nLost_ = max(label(0), nParticles_ - nNonFinite_ - found);
    if (nLost_ == 0)
    {
        return;
    }
    nLost_ = max(label(0), nLost_ - placeAtWalls(beads));
    if (nLost_ > 0)
    {
        nameLost(beads);
    }
}


Foam::label Foam::particleCells::placeAtWalls(const demExchange& beads)
{
    // Only beads no rank found are tried, so none is counted twice; of the
    // ranks whose wall is within reach the nearest takes it (ties: the
    // lowest rank)
    const labelList foundAnywhere(heldAnywhere());
    const label n = cells_.size();
    scalarList nearest(n, GREAT);
    for (label i = 0; i < n; ++i)
    {
        if (foundAnywhere[i] || !beads.present(i) || !beads.finite(i))
        {
            continue;
        }
        cells_[i] = locator_.findNearWall(beads.x(i), beads.radius(i), nearest[i]);
    }
    scalarList nearestAll(nearest);
    Pstream::listCombineGather(nearestAll, minEqOp<scalar>());
    Pstream::listCombineScatter(nearestAll);
    labelList rank(n, Pstream::nProcs());
    for (label i = 0; i < n; ++i)
    {
        if (!foundAnywhere[i] && cells_[i] >= 0 && nearest[i] == nearestAll[i])
        {
            rank[i] = Pstream::myProcNo();
        }
    }
    Pstream::listCombineGather(rank, minEqOp<label>());
    Pstream::listCombineScatter(rank);
    label placed = 0;
    for (label i = 0; i < n; ++i)
    {
        if (foundAnywhere[i] || cells_[i] < 0)
        {
            continue;
        }
        if (rank[i] == Pstream::myProcNo())
        {
            ++placed;
        }
        else
        {
            cells_[i] = -1;
        }
    }
    reduce(placed, sumOp<label>());
    return placed;
}


void Foam::particleCells::nameLost(const demExchange& beads) const
{
    const labelList claimed(heldAnywhere());
    label named = 0;
    forAll(cells_, i)
    {
        if (named >= 5)
        {
            break;
        }
        if (!claimed[i] && beads.present(i) && beads.finitePosition(i))
        {
            const point x(beads.x(i));
            const vector v(beads.v(i));
            Info<< "    lost particle tag " << i + 1 << " at (" << x.x() << ' '
                << x.y() << ' ' << x.z() << "), velocity (" << v.x() << ' '
                << v.y() << ' ' << v.z() << ")" << endl;
            ++named;
        }
    }
}
