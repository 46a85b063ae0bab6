/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "DiFelice.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace dragModels
{
    defineTypeNameAndDebug(DiFelice, 0);
    addToRunTimeSelectionTable(dragModel, DiFelice, dictionary);
}
}

Foam::dragModels::DiFelice::DiFelice(const dictionary& coeffs)
:
    dragModel(coeffs)
{}


Foam::scalar Foam::dragModels::DiFelice::betaPerSolid
(
    const scalar eps,
    const scalar magUr,
    const scalar dp,
    const scalar rhoF,
    const scalar muF
) const
{
    const scalar Re = max(eps*rhoF*dp*magUr/muF, VSMALL);
    const scalar chi = 3.7 - 0.65*exp(-sqr(1.5 - log10(Re))/2.0);
    const scalar CdUr = sqr(0.63*sqrt(magUr) + 4.8*sqrt(muF/(eps*rhoF*dp)));
    return 0.75*rhoF*eps/dp*pow(eps, 1.0 - chi)*CdUr;
}
