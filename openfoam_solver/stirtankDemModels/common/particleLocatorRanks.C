/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    particleLocator's answers across ranks: which ranks' boxes hold a
    point, whether a bead reaches into this rank from beyond a processor
    face, and a processor face's rank and index on either side.

\*---------------------------------------------------------------------------*/

#include "particleLocator.H"
#include "processorPolyPatch.H"
#include "processorCyclicPolyPatch.H"
#include "Pstream.H"

// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::particleLocator::ranksHolding
(
    const point& x,
    DynamicList<label>& ranks
) const
{
    ranks.clear();
    const point p(wrap(x));
    forAll(rankBounds_, proci)
    {
        if (proci != Pstream::myProcNo() && rankBounds_[proci].contains(p))
        {
            ranks.append(proci);
        }
    }
}


bool Foam::particleLocator::reachesFromOutside
(
    const point& x,
    const scalar r,
    const label cell
) const
{
    if (!processorFaces_.valid())
    {
        return false;
    }
    const point p(wrap(x));
    if (!bounds_.overlaps(p, sqr(r)))
    {
        return false;
    }
    // No processor face is nearer p than the cell centre's nearest less
    // |p - centre| (the triangle inequality); SMALL [m] covers round-off
    if
    (
        cell >= 0
     && processorDistance_[cell] - mag(p - mesh_.cellCentres()[cell]) > r + SMALL
    )
    {
        return false;
    }
    return processorFaces_->findNearest(p, sqr(r)).hit();
}


bool Foam::particleLocator::acrossRanks
(
    const label facei,
    label& proci,
    label& index
) const
{
    if (facei < mesh_.nInternalFaces() || !coupledFace_[facei])
    {
        return false;
    }
    const polyPatch& pp =
        mesh_.boundaryMesh()[mesh_.boundaryMesh().whichPatch(facei)];
    if (!isA<processorPolyPatch>(pp) || isA<processorCyclicPolyPatch>(pp))
    {
        return false;
    }
    proci = refCast<const processorPolyPatch>(pp).neighbProcNo();
    index = facei - pp.start();
    return true;
}


Foam::label Foam::particleLocator::faceFrom
(
    const label proci,
    const label index
) const
{
    const label patchi = patchTo_[proci];
    if (patchi < 0 || index < 0 || index >= mesh_.boundaryMesh()[patchi].size())
    {
        return -1;
    }
    return mesh_.boundaryMesh()[patchi].start() + index;
}


// ************************************************************************* //
