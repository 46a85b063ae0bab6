/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::dissipationRate

Description
    The turbulent dissipation rate the turbulent drag correction reads: the
    turbulence model's epsilon, or, in a laminar case, an epsilon field read
    once from the start time and held fixed (a prescribed dissipation, for
    verification).

\*---------------------------------------------------------------------------*/

#ifndef dissipationRate_H
#define dissipationRate_H

#include "volFields.H"

namespace Foam
{

class dissipationRate
{
    const fvMesh& mesh_;
    //- epsilon read from the start time when no turbulence model solves it
    autoPtr<volScalarField> frozen_;

public:

    explicit dissipationRate(const fvMesh& mesh)
    :
        mesh_(mesh)
    {}

    //- This step's field (the model's is looked up anew each call)
    const volScalarField& field();
};

} // namespace Foam

#endif
