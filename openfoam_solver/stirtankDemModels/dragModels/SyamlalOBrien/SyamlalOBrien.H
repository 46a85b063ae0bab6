/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::dragModels::SyamlalOBrien

Description
    Syamlal-O'Brien (1989), thesis Eq. 19:
        beta = 3/4 rho (1-eps) eps/dp Cd |u-v|
        Cd   = (0.63 + 4.8 sqrt(vrs/Re))^2 / vrs^2,  Re = rho dp |u-v|/mu
        vrs  = (A - 0.06 Re + sqrt((0.06 Re)^2 + 0.12 Re (2B - A) + A^2))/2
        A = eps^4.14,  B = 0.8 eps^1.28 (eps <= 0.85), eps^2.65 above

Usage
    In constant/couplingProperties (the case file writes it):

    dragModel           SyamlalOBrien;

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef SyamlalOBrien_H
#define SyamlalOBrien_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class SyamlalOBrien
:
    public dragModel
{
public:

    TypeName("SyamlalOBrien");

    explicit SyamlalOBrien(const dictionary& coeffs);

    virtual scalar betaPerSolid
    (
        const scalar eps,
        const scalar magUr,
        const scalar dp,
        const scalar rhoF,
        const scalar muF
    ) const;
};

} // namespace dragModels
} // namespace Foam

#endif
