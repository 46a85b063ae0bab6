/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::turbulentDragCorrections::Pinelli

Description
    Pinelli, Nocentini and Magelli (2001), fitted on settling velocities of
    particles in slurry vessels stirred by multiple impellers:
        C_D/C_D0 = (0.4 tanh(16 lambda/dp - 1) + 0.6)^-2
    lambda = (nu^3/epsilon)^(1/4) the Kolmogorov length. Bounded: at most
    (0.6 - 0.4 tanh 1)^-2 = 11.5 however fine the eddies, where Brucato's
    cubic grows without limit; about 1 for dp ~ lambda.

Usage
    In constant/couplingProperties (the case file writes it):

    turbulentDrag       Pinelli;

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef Pinelli_H
#define Pinelli_H

#include "turbulentDragCorrection.H"

namespace Foam
{
namespace turbulentDragCorrections
{

class Pinelli
:
    public turbulentDragCorrection
{
public:

    TypeName("Pinelli");

    explicit Pinelli(const dictionary& coeffs);

    virtual scalar factor
    (
        const scalar dp,
        const scalar nu,
        const scalar epsilon
    ) const;
};

} // namespace turbulentDragCorrections
} // namespace Foam

#endif
