/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.
\*---------------------------------------------------------------------------*/

#include "voidFractionModel.H"

namespace Foam
{
    defineTypeNameAndDebug(voidFractionModel, 0);
    defineRunTimeSelectionTable(voidFractionModel, dictionary);
}

Foam::voidFractionModel::voidFractionModel
(
    const dictionary& coeffs,
    const particleLocator& locator
)
:
    coeffs_(coeffs),
    locator_(locator)
{}


Foam::autoPtr<Foam::voidFractionModel> Foam::voidFractionModel::New
(
    const dictionary& dict,
    const particleLocator& locator
)
{
    const word name(dict.getOrDefault<word>("voidFractionModel", "centre"));

    Info<< "Selecting void fraction model " << name << endl;

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(name);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown voidFractionModel " << name << nl << nl
            << "Valid voidFractionModels :" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return autoPtr<voidFractionModel>
    (
        cstrIter()(dict.subOrEmptyDict(name + "Coeffs"), locator)
    );
}
