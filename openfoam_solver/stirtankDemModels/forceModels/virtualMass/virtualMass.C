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
    Cvm_(coeffs.getOrDefault<scalar>("Cvm", -1)),
    implicit_(coeffs.getOrDefault<bool>("implicit", false))
{}


Foam::scalar Foam::forceModels::virtualMass::Cvm(const particleSample& s) const
{
    if (Cvm_ >= 0)
    {
        return Cvm_;
    }
    const vector relAcc = fields_.DUDt()[s.cell] - s.dvdt;
    const vector Ur = s.Uf - s.v;
    const scalar Ac = magSqr(Ur)/(s.d*mag(relAcc) + VSMALL);
    return 0.5*(2.1 - 0.132/(0.12 + sqr(Ac)));
}


Foam::scalar Foam::forceModels::virtualMass::addedMass
(
    const particleSample& s
) const
{
    return implicit_ ? Cvm(s)*s.volume()*fields_.rhoF() : 0;
}


Foam::vector Foam::forceModels::virtualMass::force
(
    const particleSample& s
) const
{
    const vector& DUDt = fields_.DUDt()[s.cell];
    const vector acc = implicit_ ? DUDt : DUDt - s.dvdt;
    return Cvm(s)*s.volume()*fields_.rhoF()*acc;
}
