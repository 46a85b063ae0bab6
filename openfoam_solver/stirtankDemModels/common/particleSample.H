/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Description
    What a force model may know of one particle at one coupling step: its
    own state from the DEM and the fluid state sampled in its cell.

\*---------------------------------------------------------------------------*/

#ifndef particleSample_H
#define particleSample_H

#include "point.H"
#include "label.H"
#include "mathematicalConstants.H"

namespace Foam
{

struct particleSample
{
    label index;        //!< tag - 1
    label cell;         //!< local cell holding the centre
    point x;            //!< position [m]
    vector v;           //!< velocity [m/s]
    vector omega;       //!< angular velocity [1/s] (zero unless pulled)
    vector dvdt;        //!< acceleration over the last coupling step [m/s2]
                        //   (zero unless a model asks, and on first sight)
    scalar d;           //!< diameter [m]
    scalar eps;         //!< fluid volume fraction in the cell
    vector Uf;          //!< fluid (interstitial) velocity in the cell [m/s]

    scalar volume() const
    {
        return constant::mathematical::pi*d*d*d/6.0;
    }
};

} // namespace Foam

#endif
