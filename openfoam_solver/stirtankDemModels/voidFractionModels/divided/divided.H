/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::voidFractionModels::divided

Description
    A particle wholly inside its cell goes to that cell; one that crosses
    faces of it gives the spherical cap beyond each internal face to the
    cell across (exact in convex cells for one face; near an edge two caps
    overlap in a small wedge that both neighbours get and the cell gives up
    twice, so the total stays the particle's volume) and keeps the caps
    beyond walls; one at a cyclic face, or within its radius of a processor
    face, is cut into equal-volume pieces represented by the points of a
    cubic lattice (pointsPerDiameter per diameter, default 3) that lie
    inside the sphere, each piece going to the cell holding its point. Near
    a processor face each point is found by a walk from the centre; one
    beyond that face is handed to the rank across, named by the face. A particle straddling cell faces is then shared between the
    cells, so cells down to about two diameters keep a meaningful void
    fraction.

Usage
    In constant/couplingProperties (the case file writes it):

    voidFractionModel   divided;
    dividedCoeffs
    {
        pointsPerDiameter   3;
    }

    | Property | Description | Required | Default |
    |----------|-------------|----------|---------|
    | pointsPerDiameter | lattice points across a bead | no | 3 |

\*---------------------------------------------------------------------------*/

#ifndef divided_H
#define divided_H

#include "voidFractionModel.H"
#include "vectorList.H"
#include "DynamicList.H"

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

        //- Scratch space for the faces a particle crosses, as the cells
        //  across them (no allocation per particle)
        mutable DynamicList<label> across_;
        mutable DynamicList<scalar> depths_;
        mutable DynamicList<scalar> caps_;

public:

    TypeName("divided");

    divided(const dictionary& coeffs, const particleLocator& locator);

    //- The cell's face block (its planes and the cells across)
    virtual void prefetch(const label cell) const
    {
        locator_.prefetch(cell);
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
