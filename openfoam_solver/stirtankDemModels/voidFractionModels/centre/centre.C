/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "centre.H"
#include "addToRunTimeSelectionTable.H"
#include "couplingTools.H"

namespace Foam
{
namespace voidFractionModels
{
    defineTypeNameAndDebug(centre, 0);
    addToRunTimeSelectionTable(voidFractionModel, centre, dictionary);
}
}

Foam::voidFractionModels::centre::centre
(
    const dictionary& coeffs,
    const particleLocator& locator
)
:
    voidFractionModel(coeffs, locator)
{}


Foam::scalar Foam::voidFractionModels::centre::add
(
    const point&,
    const scalar radius,
    const label cell,
    scalarField& solidVolume,
    DynamicList<beyondPiece>&
) const
{
    if (cell < 0)
    {
        return 0;
    }
    const scalar Vp = sphereVolume(radius);
    solidVolume[cell] += Vp;
    return Vp;
}
