/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "SyamlalOBrien.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace dragModels
{
    defineTypeNameAndDebug(SyamlalOBrien, 0);
    addToRunTimeSelectionTable(dragModel, SyamlalOBrien, dictionary);
}
}

Foam::dragModels::SyamlalOBrien::SyamlalOBrien(const dictionary& coeffs)
:
    dragModel(coeffs)
{}


Foam::scalar Foam::dragModels::SyamlalOBrien::betaPerSolid
(
    const scalar eps,
    const scalar magUr,
    const scalar dp,
    const scalar rhoF,
    const scalar muF
) const
{
    const scalar Re = rhoF*dp*magUr/muF;
    const scalar A = pow(eps, 4.14);
    const scalar B = eps <= 0.85 ? 0.8*pow(eps, 1.28) : pow(eps, 2.65);
    const scalar vrs =
        0.5*(A - 0.06*Re + sqrt(sqr(0.06*Re) + 0.12*Re*(2.0*B - A) + sqr(A)));
    // Cd |u-v| with |u-v|/Re = mu/(rho dp): finite as |u-v| -> 0
    const scalar CdUr =
        sqr(0.63*sqrt(magUr) + 4.8*sqrt(vrs*muF/(rhoF*dp)))/sqr(vrs);
    return 0.75*rhoF*eps/dp*CdUr;
}
