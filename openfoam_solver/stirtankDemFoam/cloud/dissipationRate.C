/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "dissipationRate.H"

const Foam::volScalarField& Foam::dissipationRate::field()
{
    const word name("epsilon");
    if (!frozen_ && mesh_.foundObject<volScalarField>(name))
    {
        return mesh_.lookupObject<volScalarField>(name);
    }
    if (!frozen_)
    {
        frozen_.reset
        (
            new volScalarField
            (
                IOobject
                (
                    name,
                    mesh_.time().timeName(mesh_.time().startTime().value()),
                    mesh_,
                    IOobject::MUST_READ,
                    IOobject::NO_WRITE,
                    false
                ),
                mesh_
            )
        );
        Info<< "turbulentDrag: no turbulence model solves epsilon; the one"
            << " of the start time is held fixed" << endl;
    }
    return *frozen_;
}
