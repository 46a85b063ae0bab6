/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::dragModels::Gidaspow

Description
    Gidaspow (1994), thesis Eq. 18: Ergun for eps < 0.8,
    Wen-Yu above:
        beta = 150 (1-eps)^2/eps mu/dp^2 + 1.75 (1-eps) rho/dp |u-v|
        beta = 3/4 rho (1-eps) eps/dp eps^-2.65 Cd |u-v|
        Cd   = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 above,
        Re   = eps rho dp |u-v|/mu

Usage
    In constant/couplingProperties (the case file writes it):

    dragModel           Gidaspow;

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef Gidaspow_H
#define Gidaspow_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class Gidaspow
:
    public dragModel
{
public:

    TypeName("Gidaspow");

    explicit Gidaspow(const dictionary& coeffs);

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
