/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::voidFractionModels::centre

Description
    The whole particle volume goes to the cell holding its centre. Cheapest;
    needs cells several diameters wide (thesis Eq. 25) or smoothing.

Usage
    In constant/couplingProperties (the case file writes it):

    voidFractionModel   centre;

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef centre_H
#define centre_H

#include "voidFractionModel.H"

namespace Foam
{
namespace voidFractionModels
{

class centre
:
    public voidFractionModel
{
public:

    TypeName("centre");

    centre(const dictionary& coeffs, const particleLocator& locator);

    virtual bool spillsFromCentreCell() const
    {
        return false;
    }

    virtual scalar add
    (
        const point& x,
        const scalar radius,
        const label cell,
        scalarField& solidVolume,
        DynamicList<beyondPiece>& beyond
    ) const;
};

} // namespace voidFractionModels
} // namespace Foam

#endif
