/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "packingLimiter.H"
#include "syncTools.H"

Foam::packingLimiter::packingLimiter
(
    const fvMesh& mesh,
    const scalar alphaMax,
    const label maxSweeps
)
:
    mesh_(mesh),
    alphaMax_(alphaMax),
    maxSweeps_(maxSweeps),
    lastSweeps_(0),
    lastMoved_(0)
{
    if (alphaMax_ <= 0 || alphaMax_ >= 1)
    {
        FatalErrorInFunction
            << "packing limit " << alphaMax_ << " outside (0, 1)"
            << exit(FatalError);
    }
}


Foam::scalar Foam::packingLimiter::sweep(scalarField& solid) const
{
    const scalarField& V = mesh_.V();
    const labelUList& own = mesh_.owner();
    const labelUList& nei = mesh_.neighbour();
    const label nInternal = mesh_.nInternalFaces();
    const polyBoundaryMesh& patches = mesh_.boundaryMesh();

    scalarField excess(solid.size(), Zero);
    scalarField room(solid.size(), Zero);
    scalar over = 0;
    forAll(solid, celli)
    {
        const scalar cap = alphaMax_*V[celli];
        // Round-off above the cap is no excess (else sweeps chase 1e-25 m^3)
        excess[celli] = solid[celli] > cap*(1 + 1e-12) ? solid[celli] - cap : 0;
        room[celli] = max(cap - solid[celli], scalar(0));
        over += excess[celli];
    }
    reduce(over, sumOp<scalar>());
    if (over <= 0)
    {
        return 0;
    }

    // The other side of each coupled boundary face: its cell's room, volume
    scalarList nbrRoom, nbrV;
    syncTools::swapBoundaryCellList(mesh_, room, nbrRoom);
    syncTools::swapBoundaryCellList(mesh_, V, nbrV);
    boolList coupledFace(mesh_.nBoundaryFaces(), false);
    forAll(patches, patchi)
    {
        if (patches[patchi].coupled())
        {
            const polyPatch& pp = patches[patchi];
            SubList<bool>(coupledFace, pp.size(), pp.start() - nInternal) = true;
        }
    }

    // Each cell's total neighbour room and volume (the shares' denominators)
    scalarField sumRoom(solid.size(), Zero), sumV(solid.size(), Zero);
    for (label f = 0; f < nInternal; ++f)
    {
        sumRoom[own[f]] += room[nei[f]];
        sumV[own[f]] += V[nei[f]];
        sumRoom[nei[f]] += room[own[f]];
        sumV[nei[f]] += V[own[f]];
    }
    forAll(coupledFace, bf)
    {
        if (coupledFace[bf])
        {
            const label c = own[nInternal + bf];
            sumRoom[c] += nbrRoom[bf];
            sumV[c] += nbrV[bf];
        }
    }

    // The share of cell a's excess that goes to neighbour b
    auto share = [&](label a, scalar roomB, scalar VB)
    {
        if (excess[a] <= 0)
        {
            return scalar(0);
        }
        return sumRoom[a] > 0
            ? excess[a]*roomB/sumRoom[a]
            : excess[a]*VB/sumV[a];
    };

    scalarField next(solid - excess);
    for (label f = 0; f < nInternal; ++f)
    {
        const label a = own[f], b = nei[f];
        next[b] += share(a, room[b], V[b]);
        next[a] += share(b, room[a], V[a]);
    }
    scalarList sent(mesh_.nBoundaryFaces(), Zero);
    forAll(coupledFace, bf)
    {
        if (coupledFace[bf])
        {
            sent[bf] = share(own[nInternal + bf], nbrRoom[bf], nbrV[bf]);
        }
    }
    syncTools::swapBoundaryFaceList(mesh_, sent);
    forAll(coupledFace, bf)
    {
        if (coupledFace[bf])
        {
            next[own[nInternal + bf]] += sent[bf];
        }
    }
    // A cell with no neighbour at all (a one-cell mesh) keeps its excess
    forAll(next, celli)
    {
        if (excess[celli] > 0 && sumV[celli] <= 0)
        {
            next[celli] += excess[celli];
        }
    }
    solid.transfer(next);
    return over;
}


void Foam::packingLimiter::limit(scalarField& solidVolume) const
{
    lastSweeps_ = 0;
    lastMoved_ = 0;
    for (label s = 0; s < maxSweeps_; ++s)
    {
        const scalar over = sweep(solidVolume);
        if (over <= 0)
        {
            break;
        }
        ++lastSweeps_;
        if (s == 0)
        {
            lastMoved_ = over;
        }
    }
}
