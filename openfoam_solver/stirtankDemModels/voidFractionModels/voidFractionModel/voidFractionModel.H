/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::voidFractionModel

Description
    Run-time selectable answer to "how much room does a particle take in
    which cell": adds each particle's volume to the local cells it covers
    and reports how much of it landed on this rank, so that volume falling
    outside the mesh can be given back to the centre cell.

\*---------------------------------------------------------------------------*/

#ifndef voidFractionModel_H
#define voidFractionModel_H

#include "dictionary.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"
#include "scalarField.H"
#include "particleLocator.H"
#include "DynamicList.H"

namespace Foam
{

class voidFractionModel
{
protected:

        dictionary coeffs_;
        const particleLocator& locator_;

public:

    TypeName("voidFractionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFractionModel,
        dictionary,
        (const dictionary& coeffs, const particleLocator& locator),
        (coeffs, locator)
    );

    voidFractionModel
    (
        const dictionary& coeffs,
        const particleLocator& locator
    );

    static autoPtr<voidFractionModel> New
    (
        const dictionary& couplingDict,
        const particleLocator& locator
    );

    virtual ~voidFractionModel() = default;

    //- Can part of a particle land outside the cell holding its centre
    //  (possibly outside the mesh, or on another rank)?
    virtual bool spillsFromCentreCell() const
    {
        return true;
    }

    //- A part of a particle that lies beyond one of this rank's processor
    //  faces: rank proci adds it to its cell holding position, walking there
    //  from the face it calls index (particleLocator::acrossRanks)
    struct beyondPiece
    {
        label proci;
        label index;
        point position;
        scalar volume;
    };

    //- Ask for what add reads of the mesh around cell, ahead of its use
    //  (a cache hint, couplingTools.H: no result depends on it)
    virtual void prefetch(const label cell) const
    {}

    //- Add the particle's volume to solidVolume [m3 per cell]; the centre is
    //  in local cell. The parts beyond a processor face go to beyond instead
    //  (the rank across adds them there). Returns the volume added here.
    virtual scalar add
    (
        const point& x,
        const scalar radius,
        const label cell,
        scalarField& solidVolume,
        DynamicList<beyondPiece>& beyond
    ) const = 0;
};

} // namespace Foam

#endif
