/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "divided.H"
#include "addToRunTimeSelectionTable.H"
#include "couplingTools.H"
#include "DynamicList.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace voidFractionModels
{
    defineTypeNameAndDebug(divided, 0);
    addToRunTimeSelectionTable(voidFractionModel, divided, dictionary);
}
}

Foam::voidFractionModels::divided::divided
(
    const dictionary& coeffs,
    const particleLocator& locator
)
:
    voidFractionModel(coeffs, locator)
{
    const label n = coeffs.getOrDefault<label>("pointsPerDiameter", 3);
    if (n < 2 || n > 10)
    {
        FatalIOErrorInFunction(coeffs)
            << "pointsPerDiameter " << n << " outside [2, 10]"
            << exit(FatalIOError);
    }
    DynamicList<vector> pts;
    const scalar h = 2.0/n;   // lattice spacing in radii
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j)
        {
            for (label k = 0; k < n; ++k)
            {
                const vector p
                (
                    -1 + h*(i + 0.5), -1 + h*(j + 0.5), -1 + h*(k + 0.5)
                );
                if (magSqr(p) <= 1.0)
                {
                    pts.append(p);
                }
            }
        }
    }
    offsets_.transfer(pts);
    Info<< "    divided void fraction: " << offsets_.size()
        << " points per particle" << endl;
}


Foam::scalar Foam::voidFractionModels::divided::add
(
    const point& x,
    const scalar radius,
    const label cell,
    scalarField& solidVolume,
    DynamicList<beyondPiece>& beyond
) const
{
    if (cell < 0)
    {
        return 0;
    }
    const scalar Vp = sphereVolume(radius);
    // Most particles lie wholly inside their cell (cells are several
    // diameters) or cross a few of its faces: the part beyond a face is a
    // spherical cap of height h = r - depth, given to the cell across it
    // (kept in the cell at a wall: a bead pressed into a wall holds its
    // volume there). Near an edge two caps overlap in a small wedge that
    // belongs to a third cell: both neighbours get it and the cell gives it
    // up twice, so the total stays Vp. The lattice (a few points per
    // particle) is left for particles at a cyclic face and for those within
    // their radius of any of this rank's processor faces: such a sphere can
    // reach another rank's cells past a neighbour cell's processor face,
    // which no cap of its own cell sees. Each of their points is found by a
    // walk from the centre; one that crosses a processor face is handed to
    // the rank across, named by that face
    const bool nearRanks = locator_.reachesFromOutside(x, radius, cell);
    if
    (
        !nearRanks
     && locator_.crossedFaces(x, radius, cell, across_, depths_)
    )
    {
        // the cap beyond each crossed internal face (0 for a wall face)
        caps_.setSize(across_.size());
        scalar given = 0;
        forAll(across_, i)
        {
            const scalar h = min(max(radius - depths_[i], scalar(0)), 2*radius);
            caps_[i] =
                across_[i] >= 0
              ? constant::mathematical::pi*sqr(h)*(3*radius - h)/3
              : 0;
            given += caps_[i];
        }
        // caps summing past Vp: a cell far smaller than the particle,
        // left to the points
        if (given <= Vp)
        {
            forAll(across_, i)
            {
                if (caps_[i] > 0)
                {
                    solidVolume[across_[i]] += caps_[i];
                }
            }
            solidVolume[cell] += Vp - given;
            return Vp;
        }
    }
    const scalar dV = Vp/offsets_.size();
    scalar added = 0;
    label proci = -1;
    label index = -1;
    for (const vector& o : offsets_)
    {
        const point p(x + radius*o);
        label c = -1;
        if (nearRanks)
        {
            label exitFace = -1;
            c = locator_.walk(x, cell, p, exitFace);
            if (c < 0 && exitFace >= 0 && locator_.acrossRanks(exitFace, proci, index))
            {
                beyond.append(beyondPiece{proci, index, p, dV});
                continue;
            }
            // A walk that did not end, or left by a cyclic face (the point
            // wraps): the general search. Beyond a wall: nothing here
            if (c < 0 && (exitFace < 0 || locator_.coupled(exitFace)))
            {
                c = locator_.findNear(p, cell);
            }
        }
        else
        {
            c = locator_.findNear(p, cell);
        }
        if (c >= 0)
        {
            solidVolume[c] += dV;
            added += dV;
        }
    }
    return added;
}
