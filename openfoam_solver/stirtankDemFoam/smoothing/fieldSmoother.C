/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "fieldSmoother.H"
#include "fvm.H"
#include "fvMatrices.H"

Foam::fieldSmoother::fieldSmoother
(
    const fvMesh& mesh,
    const dictionary& dict,
    const scalar dRef
)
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
    if (lengthInD > 0 && dRef <= 0)
    {
        FatalIOErrorInFunction(dict)
            << "smoothing needs referenceDiameter > 0 [m]" << exit(FatalIOError);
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


template<class Type>
void Foam::fieldSmoother::smooth
(
    GeometricField<Type, fvPatchField, volMesh>& f
) const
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


template void Foam::fieldSmoother::smooth(volScalarField&) const;
template void Foam::fieldSmoother::smooth(volVectorField&) const;
