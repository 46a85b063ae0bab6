/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::dragModels::DiFelice

Description
    Di Felice (1994), thesis Eq. 17:
        beta = 3/4 rho (1-eps) eps/dp eps^(1-chi) Cd |u-v|
        Cd   = (0.63 + 4.8/sqrt(Re))^2,  Re = eps rho dp |u-v|/mu
        chi  = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2)
    Cd|u-v| is formed as (0.63 sqrt|u-v| + 4.8 sqrt(mu/(eps rho dp)))^2 so a
    particle at rest relative to the fluid gives the Stokes limit, not 0*inf.

Usage
    In constant/couplingProperties (the case file writes it):

    dragModel           DiFelice;

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef DiFelice_H
#define DiFelice_H

#include "dragModel.H"

namespace Foam
{
namespace dragModels
{

class DiFelice
:
    public dragModel
{
public:

    TypeName("DiFelice");

    explicit DiFelice(const dictionary& coeffs);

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
