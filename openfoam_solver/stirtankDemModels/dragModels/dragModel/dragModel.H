/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::dragModel

Description
    Run-time selectable fluid-particle drag law (thesis Table 2, Eq. 16).

    A law gives beta, the momentum exchange coefficient per unit mixture
    volume [kg/m3/s], through betaPerSolid = beta/(1 - eps), which stays
    finite for a lone particle (eps -> 1). The drag on one particle of
    volume Vp is then f_d = K (u - v) with K = Vp*betaPerSolid [kg/s]:
    one implicit coefficient, so the solver can treat drag implicitly on
    both sides and no law knows about the momentum equation.

    Reynolds numbers follow each law's own definition (Di Felice and
    Gidaspow with eps, Syamlal-O'Brien without).

\*---------------------------------------------------------------------------*/

#ifndef dragModel_H
#define dragModel_H

#include "dictionary.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"
#include "mathematicalConstants.H"

namespace Foam
{

class dragModel
{
protected:

        //- The model's own coefficients (<name>Coeffs, may be empty)
        dictionary coeffs_;

public:

    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& coeffs),
        (coeffs)
    );

    explicit dragModel(const dictionary& coeffs);

    //- Select by name; coupling dictionary gives the name and <name>Coeffs
    static autoPtr<dragModel> New(const dictionary& couplingDict);

    virtual ~dragModel() = default;

    //- beta/(1 - eps) [kg/m3/s]
    virtual scalar betaPerSolid
    (
        const scalar eps,
        const scalar magUr,
        const scalar dp,
        const scalar rhoF,
        const scalar muF
    ) const = 0;

    //- Per-particle implicit coefficient K [kg/s]: f_d = K (u - v)
    scalar K
    (
        const scalar eps,
        const scalar magUr,
        const scalar dp,
        const scalar rhoF,
        const scalar muF
    ) const
    {
        const scalar Vp = constant::mathematical::pi*dp*dp*dp/6.0;
        return Vp*betaPerSolid(eps, magUr, dp, rhoF, muF);
    }
};

} // namespace Foam

#endif
