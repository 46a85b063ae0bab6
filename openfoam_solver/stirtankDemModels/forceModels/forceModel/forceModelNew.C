/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "forceModel.H"

Foam::autoPtr<Foam::forceModel> Foam::forceModel::New
(
    const word& name,
    const dictionary& dict,
    const couplingFields& fields
)
{
    Info<< "Selecting force model " << name << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown force model " << name << nl << nl
            << "Valid force models :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return autoPtr<forceModel>
    (
        cstrIter()(dict.subOrEmptyDict(name + "Coeffs"), fields)
    );
}
