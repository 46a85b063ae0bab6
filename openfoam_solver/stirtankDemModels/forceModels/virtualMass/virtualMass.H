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
    implicit true: the force is Cvm Vp rhoF DU/Dt and the added mass
    Cvm Vp rhoF goes to the exchange (addedMass), which moves the bead with
    m + m_a and gives the fluid the reaction of its dU/dt implicitly; the
    explicit form (default, the thesis's) lags dv/dt and DU/Dt by one
    coupling step, which a stiff drag (turbulent correction, dense cells)
    turns into a growing alternation.

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (virtualMass);
    virtualMassCoeffs
    {
        Cvm                 -1;
        implicit            false;
    }

    | Property | Description | Required | Default |
    |----------|-------------|----------|---------|
    | Cvm | coefficient; < 0: Odar & Hamilton's from the flow | no | -1 |
    | implicit | move each bead with its added mass | no | false |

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
    //- Hand the -m_a dv/dt part to the exchange
    const bool implicit_;

    //- The coefficient for this particle: fixed or Odar and Hamilton's
    scalar Cvm(const particleSample& s) const;

public:

    TypeName("virtualMass");

    virtualMass(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        fields_.DUDt();
    }

    virtual vector force(const particleSample& s) const;

    virtual scalar addedMass(const particleSample& s) const;

    virtual bool implicitAddedMass() const
    {
        return implicit_;
    }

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
