/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModel

Description
    Run-time selectable fluid-particle force other than drag (thesis
    Table 3): each returns the explicit force on one particle and says
    whether the fluid feels its reaction in the selected VANS form (model A
    carries the pressure gradient in -eps grad p, model B in the sum).

    Drag is not in this family: it is the implicit part (dragModel).

\*---------------------------------------------------------------------------*/

#ifndef forceModel_H
#define forceModel_H

#include "vansForm.H"
#include "dictionary.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"
#include "particleSample.H"
#include "couplingFields.H"

namespace Foam
{

class forceModel
{
protected:

        dictionary coeffs_;
        const couplingFields& fields_;

public:

    TypeName("forceModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        forceModel,
        dictionary,
        (const dictionary& coeffs, const couplingFields& fields),
        (coeffs, fields)
    );

    forceModel(const dictionary& coeffs, const couplingFields& fields);

    //- Select by name, with <name>Coeffs from the coupling dictionary
    static autoPtr<forceModel> New
    (
        const word& name,
        const dictionary& couplingDict,
        const couplingFields& fields
    );

    virtual ~forceModel() = default;

    //- Build the derived fields the model reads (on every rank, before the
    //  particle loop: gradients communicate across processor patches, so
    //  they must not be built lazily by ranks that happen to hold particles)
    virtual void prepare() const
    {}

    //- Collective, once per coupling step before force(): every rank passes
    //  the particles it holds; models with per-particle state (history,
    //  previous values) bring it up to date here for all particles alike
    virtual void update(const UList<particleSample>& held, const label maxTag)
    {}

    //- Explicit force on the particle [N]
    virtual vector force(const particleSample& s) const = 0;

    //- The mass m_a [kg] that moves with the particle and whose force
    //  -m_a dv/dt the exchange treats implicitly (force() leaves it out):
    //  zero for every model but an implicit virtual mass
    virtual scalar addedMass(const particleSample& s) const
    {
        return 0;
    }

    //- Does the model hand the exchange an implicit added mass?
    virtual bool implicitAddedMass() const
    {
        return false;
    }

    //- Does the model read the particle acceleration dv/dt?
    virtual bool needsParticleAcceleration() const
    {
        return false;
    }

    //- Write per-particle state beside the DEM restart (master writes)
    virtual void writeState(const fileName& dir, const word& timeName) const
    {}

    //- Does the fluid take the opposite force in this VANS form?
    virtual bool reactsOnFluid(const vansForm form) const = 0;

    //- Does the model read the particle spin?
    virtual bool needsOmega() const
    {
        return false;
    }
};

} // namespace Foam

#endif
