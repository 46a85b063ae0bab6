/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::fieldSmoother

Description
    Spreads particle-derived cell fields over a physical length so that cells
    of about one particle diameter still see a smooth solid fraction and
    exchange field: solves the implicit diffusion (screened Poisson) problem
        f - L^2 lap(f) = f0
    with zero-gradient walls. The volume integral of f is kept (to solver
    tolerance), so no particle volume or momentum is lost.

    couplingProperties:
        smoothing { length 3; }   // L in particle diameters; 0 or absent: off

\*---------------------------------------------------------------------------*/

#ifndef fieldSmoother_H
#define fieldSmoother_H

#include "volFields.H"

namespace Foam
{

class fieldSmoother
{
    const fvMesh& mesh_;
    dimensionedScalar L2_;
    dictionary solverDict_;

public:

    //- Smoothing length from dict's smoothing { length; } in diameters of
    //  dRef [m]
    fieldSmoother(const fvMesh& mesh, const dictionary& dict, const scalar dRef);

    bool active() const
    {
        return L2_.value() > 0;
    }

    //- Smooth f in place (nothing when off); kept for scalar and vector
    //  fields, the only ones the coupling smooths
    template<class Type>
    void smooth(GeometricField<Type, fvPatchField, volMesh>& f) const;
};

} // namespace Foam

#endif
