/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::pressureGradient

Description
    Pressure-gradient force (thesis Eq. 20) from the whole pressure field:
        f = -Vp grad(p_total) = -Vp rhoF (grad p + g)
    where p is the solver's kinematic dynamic pressure (p_total/rho - g.x).
    The g part is Archimedes' buoyancy, the grad p part the fluid's
    acceleration and the suspension's weight carried by the fluid: buoyancy
    is counted here and nowhere else (do not select "buoyancy" with it).

    Model A: the fluid carries the pressure as -eps grad p, so no reaction.
    Model B: the reaction enters the fluid through the particle sum (Eq. 14).

\*---------------------------------------------------------------------------*/

#ifndef pressureGradient_H
#define pressureGradient_H

#include "forceModel.H"

namespace Foam
{
namespace forceModels
{

class pressureGradient
:
    public forceModel
{
public:

    TypeName("pressureGradient");

    pressureGradient(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        fields_.gradP();
    }

    virtual vector force(const particleSample& s) const;

    virtual bool reactsOnFluid(const word& modelType) const
    {
        return modelType == "B";
    }
};

} // namespace forceModels
} // namespace Foam

#endif
