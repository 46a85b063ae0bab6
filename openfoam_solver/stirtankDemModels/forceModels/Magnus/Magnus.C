/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "Magnus.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(Magnus, 0);
    addToRunTimeSelectionTable(forceModel, Magnus, dictionary);
}
}

bool Foam::forceModels::Magnus::readForm(const dictionary& coeffs)
{
    const word form(coeffs.getOrDefault<word>("form", "thesis"));
    if (form != "thesis" && form != "ownSpin")
    {
        FatalIOErrorInFunction(coeffs)
            << "MagnusCoeffs form " << form << " is not thesis or ownSpin"
            << " (thesis: Eq. 24 on 0.5 curl U - omega; ownSpin: Rubinow-Keller)"
            << exit(FatalIOError);
    }
    return form == "thesis";
}


Foam::forceModels::Magnus::Magnus
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields),
    thesisForm_(readForm(coeffs))
{}


Foam::vector Foam::forceModels::Magnus::force(const particleSample& s) const
{
    const scalar rho = fields_.rhoF();
    const vector Ur = s.Uf - s.v;
    const scalar c = constant::mathematical::pi/8*pow3(s.d)*rho;
    if (!thesisForm_)
    {
        return -c*(s.omega ^ Ur);
    }
    const vector W = 0.5*fields_.vorticity()[s.cell] - s.omega;
    const scalar magW = mag(W);
    const scalar magUr = mag(Ur);
    if (magW < VSMALL || magUr < VSMALL)
    {
        return Zero;
    }
    const scalar mu = fields_.muF();
    const scalar Re = rho*magUr*s.d/mu;
    const scalar ReW = rho*magW*sqr(s.d)/mu;
    const scalar ratio = Re/ReW;
    const scalar CL =
        0.45 + (ratio - 0.45)*Foam::exp(-0.05684*Foam::pow(Re, 0.3)*Foam::pow(ReW, 0.4));
    return c*ratio*CL*(W ^ Ur);
}
