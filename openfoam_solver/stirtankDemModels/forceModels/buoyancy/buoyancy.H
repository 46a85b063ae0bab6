/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::buoyancy

Description
    Archimedes' buoyancy alone, f = -Vp rhoF g, for scenes that want the
    hydrostatic lift without the dynamic pressure gradient. Exclusive with
    pressureGradient, which already contains it. Model A: no reaction (the
    hydrostatic head is removed from p); model B: the fluid takes it back,
    since there the fluid alone carries the pressure.

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (buoyancy);

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef buoyancy_H
#define buoyancy_H

#include "forceModel.H"

namespace Foam
{
namespace forceModels
{

class buoyancy
:
    public forceModel
{
public:

    TypeName("buoyancy");

    buoyancy(const dictionary& coeffs, const couplingFields& fields);

    virtual vector force(const particleSample& s) const
    {
        return -s.volume()*fields_.rhoF()*fields_.g();
    }

    virtual bool reactsOnFluid(const vansForm form) const
    {
        return form == vansForm::B;
    }
};

} // namespace forceModels
} // namespace Foam

#endif
