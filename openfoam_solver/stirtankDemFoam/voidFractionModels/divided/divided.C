/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "divided.H"
#include "addToRunTimeSelectionTable.H"
#include "couplingTools.H"
#include "DynamicList.H"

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
    scalarField& solidVolume
) const
{
    const scalar Vp = sphereVolume(radius);
    // Most particles lie wholly inside their cell (cells are several
    // diameters): every lattice point would land there, so skip the searches
    if (cell >= 0 && locator_.sphereInCell(x, radius, cell))
    {
        solidVolume[cell] += Vp;
        return Vp;
    }
    // A particle held by another rank (or by none) reaches this rank's cells
    // only across a processor face: the others have nothing here
    if (cell < 0 && !locator_.reachesFromOutside(x, radius))
    {
        return 0;
    }
    const scalar dV = Vp/offsets_.size();
    scalar added = 0;
    for (const vector& o : offsets_)
    {
        const label c = locator_.findNear(x + radius*o, cell);
        if (c >= 0)
        {
            solidVolume[c] += dV;
            added += dV;
        }
    }
    return added;
}
