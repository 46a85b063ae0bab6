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

    Eq. 20 writes it as -Vp rhoF (g + u du/dx): for the undisturbed fluid
    -grad p_total = rhoF (Du/Dt - g), so the two agree; the solved pressure
    is used here, which also holds the viscous and particle parts.

    Model A (Eq. 10-12): the fluid carries the pressure as -eps grad p, so
    the fluid takes no reaction (it would count the pressure twice).
    Model B (Eq. 13-14): the fluid carries the whole -grad p, and the
    particles' share comes back through the particle sum: the reaction is
    in fReaction (checked in the momentum-balance scene).

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (pressureGradient);

    No coefficients.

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

    virtual bool reactsOnFluid(const vansForm form) const
    {
        return form == vansForm::B;
    }
};

} // namespace forceModels
} // namespace Foam

#endif
