/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "buoyancy.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace forceModels
{
    defineTypeNameAndDebug(buoyancy, 0);
    addToRunTimeSelectionTable(forceModel, buoyancy, dictionary);
}
}

Foam::forceModels::buoyancy::buoyancy
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    forceModel(coeffs, fields)
{}
