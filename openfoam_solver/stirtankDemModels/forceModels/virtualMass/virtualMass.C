/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "virtualMass.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(virtualMass, 0);
    addToRunTimeSelectionTable(forceModel, virtualMass, dictionary);
}
}

Foam::forceModels::virtualMass::virtualMass
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields),
    Cvm_(coeffs.getOrDefault<scalar>("Cvm", -1))
{}


Foam::vector Foam::forceModels::virtualMass::force
(
    const particleSample& s
) const
{
    const vector relAcc = fields_.DUDt()[s.cell] - s.dvdt;
    scalar Cvm = Cvm_;
    if (Cvm < 0)
    {
        const vector Ur = s.Uf - s.v;
        const scalar Ac = magSqr(Ur)/(s.d*mag(relAcc) + VSMALL);
        Cvm = 0.5*(2.1 - 0.132/(0.12 + sqr(Ac)));
    }
    return Cvm*s.volume()*fields_.rhoF()*relAcc;
}
