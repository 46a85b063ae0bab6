/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "Saffman.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(Saffman, 0);
    addToRunTimeSelectionTable(forceModel, Saffman, dictionary);
}
}

Foam::forceModels::Saffman::Saffman
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields),
    sqrtMuRho_(sqrt(fields.muF()*fields.rhoF()))
{}


Foam::vector Foam::forceModels::Saffman::force(const particleSample& s) const
{
    const vector& wc = fields_.vorticity()[s.cell];
    const scalar magW = mag(wc);
    if (magW < VSMALL)
    {
        return Zero;
    }
    return 1.61*sqr(s.d)*sqrtMuRho_/sqrt(magW)
       *((s.Uf - s.v) ^ wc);
}
