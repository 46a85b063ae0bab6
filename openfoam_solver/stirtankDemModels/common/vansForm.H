/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    The volume-averaged Navier-Stokes form (thesis Eq. 10-14), couplingProperties'
    modelType: A carries the pressure on both phases (-eps grad p in the fluid's
    momentum, the particles feel the rest through the exchange), B on the fluid
    alone (-grad p; the fluid then takes the reaction of the pressure-gradient
    and buoyancy forces too). An Enum, read once, so a misspelt form is refused
    with the allowed names and no comparison of words is left to go wrong.

\*---------------------------------------------------------------------------*/

#ifndef vansForm_H
#define vansForm_H

#include "Enum.H"

namespace Foam
{

enum class vansForm { A, B };

//- The names couplingProperties' modelType accepts
inline const Enum<vansForm>& vansFormNames()
{
    static const Enum<vansForm> names
    ({
        { vansForm::A, "A" },
        { vansForm::B, "B" },
    });
    return names;
}

} // namespace Foam

#endif
