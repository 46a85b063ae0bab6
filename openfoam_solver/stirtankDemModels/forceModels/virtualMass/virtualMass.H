/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::virtualMass

Description
    Virtual (added) mass, thesis Eq. 21 (Odar and Hamilton's coefficient):
        f = pi/12 [2.1 - 0.132/(0.12 + Ac^2)] dp^3 rhoF (DU/Dt - dv/dt)
        Ac = |u - v|^2 / (dp |d(u - v)/dt|)
    i.e. Cvm Vp rhoF (DU/Dt - dv/dt) with Cvm from 0.5 (Ac = 0) to 1.05.
    DU/Dt is the fluid's material derivative in the particle's cell
    (couplingFields::DUDt), dv/dt the particle's change of velocity over
    the last coupling step; both are backward differences over one step.
    The fluid takes the reaction in both VANS forms.

    Coeffs (optional): Cvm <value> fixes the coefficient instead.

\*---------------------------------------------------------------------------*/

#ifndef virtualMass_H
#define virtualMass_H

#include "forceModel.H"

namespace Foam
{
namespace forceModels
{

class virtualMass
:
    public forceModel
{
    //- Fixed coefficient; negative: from the acceleration number
    const scalar Cvm_;

public:

    TypeName("virtualMass");

    virtualMass(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        fields_.DUDt();
    }

    virtual vector force(const particleSample& s) const;

    virtual bool reactsOnFluid(const vansForm) const
    {
        return true;
    }

    virtual bool needsParticleAcceleration() const
    {
        return true;
    }
};

} // namespace forceModels
} // namespace Foam

#endif
