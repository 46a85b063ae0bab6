/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "Gidaspow.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace dragModels
{
    defineTypeNameAndDebug(Gidaspow, 0);
    addToRunTimeSelectionTable(dragModel, Gidaspow, dictionary);
}
}

Foam::dragModels::Gidaspow::Gidaspow(const dictionary& coeffs)
:
    dragModel(coeffs)
{}


Foam::scalar Foam::dragModels::Gidaspow::betaPerSolid
(
    const scalar eps,
    const scalar magUr,
    const scalar dp,
    const scalar rhoF,
    const scalar muF
) const
{
    if (eps < 0.8)
    {
        return 150.0*(1.0 - eps)/eps*muF/sqr(dp) + 1.75*rhoF/dp*magUr;
    }

    const scalar Re = eps*rhoF*dp*magUr/muF;
    const scalar CdUr =
        Re < 1000.0
      ? 24.0*muF/(eps*rhoF*dp)*(1.0 + 0.15*pow(Re, 0.687))
      : 0.44*magUr;
    return 0.75*rhoF*eps/dp*pow(eps, -2.65)*CdUr;
}
