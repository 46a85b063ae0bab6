/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::voidFractionModels::divided

Description
    The particle is cut into equal-volume pieces represented by the points
    of a cubic lattice (pointsPerDiameter per diameter, default 3) that lie
    inside the sphere; each piece goes to the cell holding its point. A
    particle straddling cell faces is then shared between the cells, so
    cells down to about two diameters keep a meaningful void fraction.

\*---------------------------------------------------------------------------*/

#ifndef divided_H
#define divided_H

#include "voidFractionModel.H"
#include "vectorList.H"

namespace Foam
{
namespace voidFractionModels
{

class divided
:
    public voidFractionModel
{
        //- Lattice offsets in units of the radius, inside the unit sphere
        List<vector> offsets_;

public:

    TypeName("divided");

    divided(const dictionary& coeffs, const particleLocator& locator);

    virtual scalar add
    (
        const point& x,
        const scalar radius,
        const label cell,
        scalarField& solidVolume
    ) const;
};

} // namespace voidFractionModels
} // namespace Foam

#endif
