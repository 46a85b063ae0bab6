/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::Saffman

Description
    Saffman shear lift, thesis Eq. 23:
        f = 1.61 dp^2 (muF rhoF)^0.5 |wc|^-0.5 (u - v) x wc,  wc = curl U
    with the vorticity of the particle's cell; zero where wc = 0. The fluid
    takes the reaction in both VANS forms.

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (Saffman);

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef Saffman_H
#define Saffman_H

#include "forceModel.H"

namespace Foam
{
namespace forceModels
{

class Saffman
:
    public forceModel
{
    //- (muF rhoF)^0.5, a constant
    const scalar sqrtMuRho_;

public:

    TypeName("Saffman");

    Saffman(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        fields_.vorticity();
    }

    virtual vector force(const particleSample& s) const;

    virtual bool reactsOnFluid(const vansForm) const
    {
        return true;
    }
};

} // namespace forceModels
} // namespace Foam

#endif
