/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "forceModel.H"

namespace Foam
{
    defineTypeNameAndDebug(forceModel, 0);
    defineRunTimeSelectionTable(forceModel, dictionary);
}

Foam::forceModel::forceModel
(
    const dictionary& coeffs,
    const couplingFields& fields
)
:
    coeffs_(coeffs),
    fields_(fields)
{}
