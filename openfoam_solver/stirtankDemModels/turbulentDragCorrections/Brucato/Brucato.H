/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::turbulentDragCorrections::Brucato

Description
    Brucato, Grisafi and Montante (1998), Chem. Eng. Sci. 53, 3295:
        C_D/C_D0 = 1 + K (dp/lambda)^3,   lambda = (nu^3/epsilon)^(1/4)
    lambda the Kolmogorov length. Brucato et al. fitted K = 8.76e-4 on
    particles settling in a Taylor-Couette flow; for solid suspension in
    stirred tanks Khopkar et al. (2006), Ind. Eng. Chem. Res. 45, 4416, use
    a tenth of it, 8.76e-5.

Usage
    | Property | Description                          | Required | Default |
    |----------|--------------------------------------|----------|---------|
    | K        | coefficient of (dp/lambda)^3         | yes      | none    |

    The solver has no default: the case names the value. The case file's
    models.brucato_k writes it, by source ("Khopkar2006", 8.76e-5, the
    case file's default; "Brucato1998", 8.76e-4) or as a number:

    turbulentDrag   Brucato;
    BrucatoCoeffs
    {
        K       8.76e-5;
    }

\*---------------------------------------------------------------------------*/

#ifndef Brucato_H
#define Brucato_H

#include "turbulentDragCorrection.H"

namespace Foam
{
namespace turbulentDragCorrections
{

class Brucato
:
    public turbulentDragCorrection
{
        //- The coefficient K of (dp/lambda)^3
        const scalar K_;

public:

    TypeName("Brucato");

    explicit Brucato(const dictionary& coeffs);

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
