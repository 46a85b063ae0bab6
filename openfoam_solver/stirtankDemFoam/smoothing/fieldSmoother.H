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

#include "fvCFD.H"

namespace Foam
{

class fieldSmoother
{
    const fvMesh& mesh_;
    dimensionedScalar L2_;
    dictionary solverDict_;

public:

    fieldSmoother(const fvMesh& mesh, const dictionary& dict, const scalar dRef)
    :
        mesh_(mesh),
        L2_("L2", dimArea, 0.0),
        solverDict_()
    {
        const dictionary& sd = dict.subOrEmptyDict("smoothing");
        const scalar lengthInD = sd.getOrDefault<scalar>("length", 0);
        if (lengthInD < 0)
        {
            FatalIOErrorInFunction(sd)
                << "smoothing length " << lengthInD
                << " must be >= 0 (particle diameters)" << exit(FatalIOError);
        }
        L2_.value() = sqr(lengthInD*dRef);
        solverDict_.add("solver", word("PCG"));
        solverDict_.add("preconditioner", word("DIC"));
        solverDict_.add("tolerance", sd.getOrDefault<scalar>("tolerance", 1e-12));
        solverDict_.add("relTol", scalar(0));
        if (active())
        {
            Info<< "    smoothing over " << lengthInD << " diameters ("
                << Foam::sqrt(L2_.value()) << " m)" << endl;
        }
    }

    bool active() const
    {
        return L2_.value() > 0;
    }

    template<class Type>
    void smooth(GeometricField<Type, fvPatchField, volMesh>& f) const
    {
        if (!active())
        {
            return;
        }
        const GeometricField<Type, fvPatchField, volMesh> f0("f0", f);
        fvMatrix<Type> eqn
        (
            fvm::Sp(dimensionedScalar("one", dimless, 1), f)
          - fvm::laplacian(L2_, f, "laplacian(smoothing)")
         ==
            f0
        );
        eqn.solve(solverDict_);
    }
};

} // namespace Foam

#endif
