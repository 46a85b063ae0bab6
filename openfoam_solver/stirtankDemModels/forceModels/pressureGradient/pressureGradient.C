/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "pressureGradient.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(pressureGradient, 0);
    addToRunTimeSelectionTable(forceModel, pressureGradient, dictionary);
}
}

Foam::forceModels::pressureGradient::pressureGradient
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields)
{}


Foam::vector Foam::forceModels::pressureGradient::force
(
    const particleSample& s
) const
{
    const vector& gradP = fields_.gradP()[s.cell];
    return -s.volume()*fields_.rhoF()*(gradP + fields_.g());
}
